// libhush_mpi.so: Cluster over MPI (cluster.h). Loaded by ConnectMpi with
// dlopen, so only this module links libmpi.
#include <mpi.h>

#include <climits>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "cluster/cluster.h"

namespace hush {
namespace {

class MpiCluster final : public Cluster {
 public:
  MpiCluster() {
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiCluster() override { MPI_Finalize(); }

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void Send(int to, int tag, std::string_view bytes) override {
    if (bytes.size() > static_cast<std::size_t>(INT_MAX)) {
      throw std::length_error("MPI message over 2 GiB");
    }
    // MPI_Send does not write the buffer; older bindings take it non-const.
    Check(MPI_Send(const_cast<char*>(bytes.data()), static_cast<int>(bytes.size()), MPI_BYTE, to,
                   tag, MPI_COMM_WORLD),
          "MPI_Send");
  }

  std::optional<ClusterMessage> TryReceive(int tag) override {
    // A matched probe: the message found is the one received, whatever the
    // other threads do meanwhile.
    int found = 0;
    MPI_Message message;
    MPI_Status status;
    Check(MPI_Improbe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &found, &message, &status),
          "MPI_Improbe");
    if (!found) return std::nullopt;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    ClusterMessage received{status.MPI_SOURCE, std::string(static_cast<std::size_t>(count), '\0')};
    Check(MPI_Mrecv(received.bytes.data(), count, MPI_BYTE, &message, MPI_STATUS_IGNORE),
          "MPI_Mrecv");
    return received;
  }

  std::string Description() const override {
    return "MPI, " + std::to_string(size_) + (size_ == 1 ? " rank" : " ranks");
  }

 private:
  static void Check(int code, const char* call) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw std::runtime_error(std::string(call) + ": " + std::string(text, length));
  }

  int rank_ = 0;
  int size_ = 1;
};

}  // namespace
}  // namespace hush

extern "C" hush::Cluster* hush_connect_mpi(int* argc, char*** argv, char* error,
                                           std::size_t error_size) {
  int provided = MPI_THREAD_SINGLE;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided) != MPI_SUCCESS) {
    std::snprintf(error, error_size, "MPI_Init_thread failed");
    return nullptr;
  }
  if (provided < MPI_THREAD_MULTIPLE) {
    MPI_Finalize();
    std::snprintf(error, error_size,
                  "this MPI library does not provide MPI_THREAD_MULTIPLE (hush's ranks "
                  "send from several threads)");
    return nullptr;
  }
  return new hush::MpiCluster();
}
