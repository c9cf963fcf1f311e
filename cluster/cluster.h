// The ranks of a job that may span processes and machines, and the messages
// between them. hush's own scheduling (work_queue.h) needs nothing but this:
// point-to-point messages of bytes with a tag, sent and polled from any
// thread.
//
// Two implementations: in-process ranks (InProcessCluster: `hush sweep` on
// one machine with no MPI, and tests that play several ranks with threads),
// and MPI ranks (ConnectMpi: Open MPI's `mpirun -n N hush ...`). The MPI one
// lives in a module, libhush_mpi.so, loaded only when hush was started by an
// MPI launcher, so the hush binary itself does not link MPI and runs on
// machines without it.
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hush {

struct ClusterMessage {
  int from = 0;  // the sender's rank
  std::string bytes;
};

class Cluster {
 public:
  virtual ~Cluster() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Sends `bytes` to rank `to` under `tag` (>= 0). Thread-safe. Messages of
  // one sender to one receiver under one tag arrive in the order sent.
  virtual void Send(int to, int tag, std::string_view bytes) = 0;
  // A message under `tag` from any rank when one has arrived. Thread-safe:
  // each message is received once.
  virtual std::optional<ClusterMessage> TryReceive(int tag) = 0;
  // What the ranks are, for logs: "MPI, 4 ranks" or "1 process".
  virtual std::string Description() const = 0;
};

// Waits for a message under `tag`, polling with a backoff of at most
// `max_sleep` (so that a waiting thread does not busy-spin a core).
ClusterMessage Receive(Cluster& cluster, int tag,
                       std::chrono::microseconds max_sleep = std::chrono::microseconds(2000));

// Rank 0's `bytes` on every rank: rank 0 sends them to the others under
// `tag`, which wait for them (with Receive). Call it on every rank.
std::string Broadcast(Cluster& cluster, int tag, std::string bytes);

// Runs `prepare` on rank 0 only, then lets every rank go on: true on every
// rank when it returned. When it threw, rank 0 rethrows and the others
// return false (rank 0 reports why), so no rank waits for a rank 0 that
// gave up. Call it on every rank.
bool PrepareOnRoot(Cluster& cluster, int tag, const std::function<void()>& prepare);

// `size` ranks in this process that message each other through shared
// mailboxes; element r is rank r.
std::vector<std::unique_ptr<Cluster>> InProcessCluster(int size);

// Whether an MPI launcher (Open MPI's mpirun, MPICH's hydra, PMIx) started
// this process, by its environment.
bool LaunchedByMpi();

// The MPI ranks of this launch (MPI_Init_thread with MPI_THREAD_MULTIPLE),
// from libhush_mpi.so: $HUSH_MPI_MODULE when set, else the module beside
// the executable (the build tree) or in ../<libdir>/hush/ (installed). Throws std::runtime_error
// saying what is missing. Destroying it finalizes MPI. Call once, from the main thread.
std::unique_ptr<Cluster> ConnectMpi(int* argc, char*** argv);

// The entry point libhush_mpi.so exports (C linkage, resolved by dlsym).
// Returns nullptr and writes the reason into `error` on failure.
using ConnectMpiFunction = Cluster* (*)(int* argc, char*** argv, char* error,
                                        std::size_t error_size);
inline constexpr char kConnectMpiSymbol[] = "hush_connect_mpi";
inline constexpr char kMpiModuleName[] = "libhush_mpi.so";

}  // namespace hush
