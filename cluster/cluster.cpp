#include "cluster/cluster.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

namespace hush {
namespace {

// The mailboxes of in-process ranks: per receiving rank, per tag, the
// messages in arrival order.
struct Mailboxes {
  std::mutex mutex;
  std::vector<std::map<int, std::deque<ClusterMessage>>> boxes;
};

class InProcessRank final : public Cluster {
 public:
  InProcessRank(std::shared_ptr<Mailboxes> mail, int rank, int size)
      : mail_(std::move(mail)), rank_(rank), size_(size) {}

  int rank() const override { return rank_; }
  int size() const override { return size_; }

  void Send(int to, int tag, std::string_view bytes) override {
    if (to < 0 || to >= size_) throw std::out_of_range("no rank " + std::to_string(to));
    std::lock_guard lock(mail_->mutex);
    mail_->boxes[static_cast<std::size_t>(to)][tag].push_back({rank_, std::string(bytes)});
  }

  std::optional<ClusterMessage> TryReceive(int tag) override {
    std::lock_guard lock(mail_->mutex);
    auto& box = mail_->boxes[static_cast<std::size_t>(rank_)];
    const auto it = box.find(tag);
    if (it == box.end() || it->second.empty()) return std::nullopt;
    ClusterMessage message = std::move(it->second.front());
    it->second.pop_front();
    return message;
  }

  std::string Description() const override {
    return size_ == 1 ? "1 process" : std::to_string(size_) + " in-process ranks";
  }

 private:
  std::shared_ptr<Mailboxes> mail_;
  int rank_;
  int size_;
};

// Where libhush_mpi.so may be, in the order tried.
std::vector<std::filesystem::path> ModuleCandidates() {
  if (const char* given = std::getenv("HUSH_MPI_MODULE"); given && *given) return {given};
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return {kMpiModuleName};  // the loader's search path
  const std::filesystem::path dir = exe.parent_path();
  return {dir / kMpiModuleName, dir.parent_path() / HUSH_MPI_MODULE_DIR / kMpiModuleName};
}

}  // namespace

ClusterMessage Receive(Cluster& cluster, int tag, std::chrono::microseconds max_sleep) {
  std::chrono::microseconds sleep(20);
  for (;;) {
    if (std::optional<ClusterMessage> message = cluster.TryReceive(tag)) return *message;
    std::this_thread::sleep_for(sleep);
    sleep = std::min(max_sleep, sleep * 2);
  }
}

std::string Broadcast(Cluster& cluster, int tag, std::string bytes) {
  if (cluster.rank() != 0) return Receive(cluster, tag).bytes;
  for (int r = 1; r < cluster.size(); ++r) cluster.Send(r, tag, bytes);
  return bytes;
}

bool PrepareOnRoot(Cluster& cluster, int tag, const std::function<void()>& prepare) {
  if (cluster.rank() != 0) return Broadcast(cluster, tag, "") == "go";
  try {
    prepare();
  } catch (...) {
    Broadcast(cluster, tag, "stop");
    throw;
  }
  Broadcast(cluster, tag, "go");
  return true;
}

std::vector<std::unique_ptr<Cluster>> InProcessCluster(int size) {
  if (size < 1) throw std::invalid_argument("a cluster needs at least one rank");
  auto mail = std::make_shared<Mailboxes>();
  mail->boxes.resize(static_cast<std::size_t>(size));
  std::vector<std::unique_ptr<Cluster>> ranks;
  for (int r = 0; r < size; ++r) ranks.push_back(std::make_unique<InProcessRank>(mail, r, size));
  return ranks;
}

bool LaunchedByMpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

std::unique_ptr<Cluster> ConnectMpi(int* argc, char*** argv) {
  std::string tried;
  for (const std::filesystem::path& candidate : ModuleCandidates()) {
    // RTLD_DEEPBIND: the module's MPI calls bind to its own libmpi, not to
    // the MPI stubs of sequential MUMPS (MPI_Comm_rank answering 0,
    // MPI_Finalize doing nothing) that Ipopt brings into the process first.
    // RTLD_GLOBAL: Open MPI's plugins resolve libmpi's symbols through it.
    void* module = dlopen(candidate.c_str(), RTLD_NOW | RTLD_GLOBAL | RTLD_DEEPBIND);
    if (module == nullptr) {
      tried += "\n  " + std::string(dlerror());
      continue;
    }
    auto connect = reinterpret_cast<ConnectMpiFunction>(dlsym(module, kConnectMpiSymbol));
    if (connect == nullptr) {
      throw std::runtime_error(candidate.string() + " has no " + kConnectMpiSymbol);
    }
    char error[512] = "";
    Cluster* cluster = connect(argc, argv, error, sizeof error);
    if (cluster == nullptr) throw std::runtime_error("MPI: " + std::string(error));
    return std::unique_ptr<Cluster>(cluster);  // the module stays loaded
  }
  throw std::runtime_error(
      "started by an MPI launcher, but hush's MPI module could not be loaded (hush was built "
      "without MPI, or Open MPI's libmpi is missing: apt-get install openmpi-bin "
      "libopenmpi-dev, then rebuild); tried:" +
      tried);
}

}  // namespace hush
