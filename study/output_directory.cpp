#include "study/output_directory.h"

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace hush {
namespace {

namespace fs = std::filesystem;
using Names = std::vector<std::string>;

constexpr char kManifestFormat[] = "hush output manifest 1";
constexpr char kStagingInfix[] = ".partial-";
// Names a staging directory uses while it takes its marker.
constexpr char kProbeA[] = ".hush-probe-a";
constexpr char kProbeB[] = ".hush-probe-b";
// Renames that find DIR changed by a concurrent writer are retried this often.
constexpr int kSwapAttempts = 16;

// A file descriptor closed on scope exit.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  int get() const { return fd_; }
  // Gives up ownership (the caller closes it).
  int release() { return std::exchange(fd_, -1); }

 private:
  int fd_;
};

std::string Reason(int error) { return std::strerror(error); }

[[noreturn]] void Refuse(const fs::path& given, const std::string& why) {
  throw OutputError("--out " + given.string() + ": " + why);
}

[[noreturn]] void Fail(const std::string& what, const fs::path& path, int error) {
  throw OutputWriteError(what + " " + path.string() + ": " + Reason(error));
}

// A name hush may write in an output directory: one path component, not
// reserved.
bool IsPlainName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos && name != kManifestName &&
         name != kStagingMarkerName;
}

bool Contains(const Names& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string ListForMessage(const Names& names) {
  std::string text;
  const size_t shown = std::min<size_t>(names.size(), 5);
  for (size_t k = 0; k < shown; ++k) text += (k ? ", " : "") + names[k];
  if (names.size() > shown) text += ", ... (" + std::to_string(names.size()) + " in all)";
  return text;
}

// True if `ancestor` is `path` or one of its ancestors (both absolute, normal).
bool IsSameOrAncestor(const fs::path& ancestor, const fs::path& path) {
  auto p = path.begin();
  for (const fs::path& component : ancestor) {
    if (p == path.end() || component != *p) return false;
    ++p;
  }
  return true;
}

// An absolute path without a trailing slash, symlinks resolved as far as
// they can be.
fs::path Resolve(const fs::path& path) {
  std::error_code error;
  fs::path resolved = fs::weakly_canonical(fs::absolute(path), error);
  if (error) resolved = fs::absolute(path);
  resolved = resolved.lexically_normal();
  if (!resolved.has_filename() && resolved != resolved.root_path()) {
    resolved = resolved.parent_path();
  }
  return resolved;
}

// The entry names of an open directory.
Names ListAt(int dir_fd) {
  Names names;
  const int copy = ::dup(dir_fd);
  DIR* stream = copy >= 0 ? ::fdopendir(copy) : nullptr;
  if (!stream) {
    if (copy >= 0) ::close(copy);
    return names;
  }
  while (const dirent* entry = ::readdir(stream)) {
    const std::string name = entry->d_name;
    if (name != "." && name != "..") names.push_back(name);
  }
  ::closedir(stream);
  std::sort(names.begin(), names.end());
  return names;
}

bool IsRegularAt(int dir_fd, const std::string& name) {
  struct stat info;
  return ::fstatat(dir_fd, name.c_str(), &info, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(info.st_mode);
}

std::optional<std::string> ReadAt(int dir_fd, const std::string& name) {
  Descriptor fd(::openat(dir_fd, name.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  if (fd.get() < 0) return std::nullopt;
  std::string text;
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd.get(), buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::nullopt;
    if (n == 0) return text;
    text.append(buffer, static_cast<size_t>(n));
  }
}

std::string ManifestText(const std::string& command, const Names& files) {
  nlohmann::ordered_json manifest;
  manifest["format"] = kManifestFormat;
  manifest["hush_version"] = HUSH_VERSION;
  manifest["command"] = command;
  manifest["files"] = files;
  return manifest.dump(2) + "\n";
}

// The files a manifest lists, or nothing if it is not a valid hush manifest.
std::optional<Names> ParseManifest(const std::string& text) {
  const nlohmann::json manifest = nlohmann::json::parse(text, nullptr, false);
  if (!manifest.is_object() || manifest.value("format", "") != kManifestFormat ||
      !manifest.contains("files") || !manifest["files"].is_array()) {
    return std::nullopt;
  }
  Names files;
  for (const nlohmann::json& file : manifest["files"]) {
    if (!file.is_string() || !IsPlainName(file.get<std::string>())) return std::nullopt;
    files.push_back(file.get<std::string>());
  }
  return files;
}

// What a directory holds, by owner.
struct Contents {
  bool has_manifest = false;  // a valid hush manifest
  Names hush_files;           // regular files the manifest lists
  Names foreign;              // every other entry
};

// Reads the manifest before listing: hush deletes an old output's files
// before its manifest, so a directory being deleted never shows files the
// manifest read does not list.
Contents InspectAt(int dir_fd) {
  Contents contents;
  const std::optional<std::string> text = ReadAt(dir_fd, kManifestName);
  const std::optional<Names> listed = text ? ParseManifest(*text) : std::nullopt;
  contents.has_manifest = listed.has_value();
  for (const std::string& name : ListAt(dir_fd)) {
    if (listed && name == kManifestName) continue;
    if (listed && Contains(*listed, name) && IsRegularAt(dir_fd, name)) {
      contents.hush_files.push_back(name);
    } else {
      contents.foreign.push_back(name);
    }
  }
  return contents;
}

// Contents of a directory path; an absent directory is empty.
Contents Inspect(const fs::path& dir) {
  Descriptor fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) {
    if (errno == ENOENT) return {};
    Fail("cannot read", dir, errno);
  }
  return InspectAt(fd.get());
}

void SyncPath(const fs::path& path, int flags) {
  Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags));
  if (fd.get() < 0) Fail("cannot open", path, errno);
  if (::fsync(fd.get()) != 0 && errno != EINVAL) Fail("cannot sync", path, errno);
}

// Deletes a directory hush owns entirely (staging): its regular files and
// symlinks, then the directory; anything else inside keeps it in place. Never
// throws; retries while a writer still adds files (interrupt cleanup).
void RemoveStagingTree(const fs::path& dir) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    Descriptor fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW));
    if (fd.get() < 0) return;
    for (const std::string& name : ListAt(fd.get())) {
      struct stat info;
      if (::fstatat(fd.get(), name.c_str(), &info, AT_SYMLINK_NOFOLLOW) == 0 &&
          (S_ISREG(info.st_mode) || S_ISLNK(info.st_mode))) {
        ::unlinkat(fd.get(), name.c_str(), 0);
      }
    }
    if (::rmdir(dir.c_str()) == 0 || errno != ENOTEMPTY) return;
  }
}

// Deletes an earlier output: the files its manifest lists, then the manifest,
// then the directory if nothing else is left.
void RemoveHushOutput(const fs::path& dir, const Contents& contents) {
  for (const std::string& name : contents.hush_files) ::unlink((dir / name).c_str());
  if (contents.has_manifest) ::unlink((dir / kManifestName).c_str());
  if (::rmdir(dir.c_str()) != 0 && errno != ENOENT) {
    spdlog::warn("left {} in place: {}", dir.string(), Reason(errno));
  }
}

bool HasDigitsOnly(const std::string& text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// Removes DIR.partial-N siblings whose marker nobody holds (a killed run).
void RemoveStaleStaging(const fs::path& dir) {
  const fs::path parent = dir.parent_path();
  const std::string prefix = dir.filename().string() + kStagingInfix;
  Descriptor parent_fd(::open(parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (parent_fd.get() < 0) return;
  for (const std::string& name : ListAt(parent_fd.get())) {
    if (name.rfind(prefix, 0) != 0 || !HasDigitsOnly(name.substr(prefix.size()))) continue;
    const fs::path marker = parent / name / kStagingMarkerName;
    Descriptor fd(::open(marker.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
    if (fd.get() < 0 || ::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) continue;
    RemoveStagingTree(parent / name);
    spdlog::info("removed {}, the staging directory of a killed run", (parent / name).string());
  }
}

bool RenameAt2(const fs::path& from, const fs::path& to, unsigned flags) {
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0;
}

bool IsMountPoint(const fs::path& dir) {
  struct stat self, parent;
  if (::stat(dir.c_str(), &self) != 0 || ::stat(dir.parent_path().c_str(), &parent) != 0) {
    return false;
  }
  if (self.st_dev != parent.st_dev) return true;
  struct statx extended;
  return ::statx(AT_FDCWD, dir.c_str(), AT_SYMLINK_NOFOLLOW, STATX_BASIC_STATS, &extended) == 0 &&
         (extended.stx_attributes_mask & STATX_ATTR_MOUNT_ROOT) &&
         (extended.stx_attributes & STATX_ATTR_MOUNT_ROOT);
}

// Paths a resolved --out may not be: `/`, the working directory, $HOME and
// their ancestors.
void RefuseProtected(const fs::path& given, const fs::path& dir) {
  if (dir == dir.root_path()) Refuse(given, "refusing to write over the root directory");
  if (IsSameOrAncestor(dir, Resolve(fs::current_path()))) {
    Refuse(given, dir.string() + " is the working directory or contains it");
  }
  const char* home = std::getenv("HOME");
  if (home && *home && IsSameOrAncestor(dir, Resolve(home))) {
    Refuse(given, dir.string() + " is the home directory or contains it");
  }
}

void RefuseBadParent(const fs::path& given, const fs::path& parent) {
  std::error_code error;
  const fs::file_status status = fs::status(parent, error);
  if (!fs::exists(status)) {
    Refuse(given, "the parent directory " + parent.string() + " does not exist");
  }
  if (!fs::is_directory(status)) Refuse(given, parent.string() + " is not a directory");
}

void RefuseBadTarget(const fs::path& given, const fs::path& dir, bool force) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(dir, error);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(status)) {
    Refuse(given, dir.string() + " exists and is not a directory; hush writes a directory there");
  }
  if (IsMountPoint(dir)) {
    Refuse(given, dir.string() +
                      " is a mount point, which hush cannot swap atomically; name a directory "
                      "inside it");
  }
  const Contents contents = Inspect(dir);
  if (contents.foreign.empty() || force) return;
  Refuse(given, dir.string() + " holds files hush did not write (" +
                    ListForMessage(contents.foreign) +
                    "); hush never deletes them. Choose a new directory, or pass --force to "
                    "add hush's files beside them");
}

// Live staging directories, for the interrupt thread; Commit() holds the mutex.
std::mutex& ActiveMutex() {
  static std::mutex mutex;
  return mutex;
}
std::vector<fs::path>& ActiveStaging() {
  static std::vector<fs::path> active;
  return active;
}

void Unregister(const fs::path& staging) {
  std::vector<fs::path>& active = ActiveStaging();
  active.erase(std::remove(active.begin(), active.end(), staging), active.end());
}

// The regular files in staging besides the marker and the manifest.
Names StagedFiles(const fs::path& staging) {
  Descriptor fd(::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) Fail("cannot read", staging, errno);
  Names files;
  for (const std::string& name : ListAt(fd.get())) {
    if (name == kStagingMarkerName || name == kManifestName) continue;
    if (!IsRegularAt(fd.get(), name)) {
      throw std::logic_error("an output directory holds regular files only: " + name);
    }
    files.push_back(name);
  }
  return files;
}

}  // namespace

fs::path CheckOutputTree(const fs::path& out, const OutputOptions& options,
                         const std::string& marker_name) {
  if (out.empty()) Refuse(out, "the path is empty");
  const fs::path dir = Resolve(out);
  RefuseProtected(out, dir);
  RefuseBadParent(out, dir.parent_path());
  std::error_code error;
  const fs::file_status status = fs::symlink_status(dir, error);
  if (!fs::exists(status)) return dir;
  if (!fs::is_directory(status)) {
    Refuse(out, dir.string() + " exists and is not a directory; hush writes a directory there");
  }
  const bool ours = fs::is_regular_file(fs::symlink_status(dir / marker_name, error));
  if (!ours && !fs::is_empty(dir, error) && !options.force) {
    Refuse(out, dir.string() +
                    " holds files hush did not write; hush never deletes them. Choose a new "
                    "directory, or pass --force to add hush's files beside them");
  }
  return dir;
}

fs::path PrepareOutputTree(const fs::path& out, const OutputOptions& options,
                           const std::string& marker_name, std::string_view marker_text,
                           const std::vector<std::string>& subdirectories) {
  const fs::path dir = CheckOutputTree(out, options, marker_name);
  if (::mkdir(dir.c_str(), 0777) != 0 && errno != EEXIST) Fail("cannot create", dir, errno);
  std::error_code error;
  for (const std::string& name : subdirectories) {
    const fs::path sub = dir / name;
    if (::mkdir(sub.c_str(), 0777) == 0) continue;
    if (errno != EEXIST) Fail("cannot create", sub, errno);
    if (!fs::is_directory(fs::symlink_status(sub, error))) {
      Refuse(out, sub.string() + " exists and is not a directory");
    }
  }
  const fs::path marker = dir / marker_name;
  if (!fs::exists(fs::symlink_status(marker, error))) {
    const fs::path temporary = dir / (marker_name + ".partial-" + std::to_string(::getpid()));
    WriteFileChecked(temporary, marker_text);
    if (::rename(temporary.c_str(), marker.c_str()) != 0) Fail("cannot write", marker, errno);
  }
  return dir;
}

std::string ReadFileText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFileChecked(const fs::path& path, std::string_view text) {
  Descriptor fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666));
  if (fd.get() < 0) Fail("cannot create", path, errno);
  while (!text.empty()) {
    const ssize_t n = ::write(fd.get(), text.data(), text.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) Fail("cannot write", path, errno);
    text.remove_prefix(static_cast<size_t>(n));
  }
  // EINVAL: a special file (a pipe, a device), nothing to sync.
  if (::fsync(fd.get()) != 0 && errno != EINVAL) Fail("cannot write", path, errno);
  if (::close(fd.release()) != 0) Fail("cannot write", path, errno);
}

OutputDirectory::OutputDirectory(const fs::path& out, const OutputOptions& options)
    : given_(out), options_(options) {
  if (out.empty()) Refuse(given_, "the path is empty");
  dir_ = Resolve(out);
  RefuseProtected(given_, dir_);
  RefuseBadParent(given_, dir_.parent_path());
  RefuseBadTarget(given_, dir_, options_.force);
  RemoveStaleStaging(dir_);
  staging_ =
      dir_.parent_path() / (dir_.filename().string() + kStagingInfix + std::to_string(::getpid()));
  CreateStaging();
}

// Created and registered for the interrupt thread under its mutex. The marker
// is locked before it takes its name, so a live staging directory never looks
// stale; taking the name by an exchange checks that the filesystem can
// exchange atomically, which Commit() needs.
void OutputDirectory::CreateStaging() {
  {
    std::lock_guard lock(ActiveMutex());
    if (::mkdir(staging_.c_str(), 0777) != 0) {
      if (errno == EEXIST) {
        Refuse(given_, staging_.string() + " is in the way and hush did not create it; remove it");
      }
      Refuse(given_, "cannot write in " + dir_.parent_path().string() +
                         " (creating the staging directory " + staging_.string() + ": " +
                         Reason(errno) + ")");
    }
    ActiveStaging().push_back(staging_);
  }
  try {
    const fs::path a = staging_ / kProbeA;
    const fs::path b = staging_ / kProbeB;
    Descriptor marker(::open(a.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (marker.get() < 0 || ::flock(marker.get(), LOCK_EX) != 0) {
      Refuse(given_, "cannot write in " + staging_.string() + ": " + Reason(errno));
    }
    const std::string text = "hush staging directory of process " + std::to_string(::getpid());
    if (::write(marker.get(), text.data(), text.size()) < 0) Fail("cannot write", a, errno);
    WriteFileChecked(b, "");
    if (!RenameAt2(a, b, RENAME_EXCHANGE)) {
      Refuse(given_, "the filesystem of " + dir_.parent_path().string() +
                         " cannot exchange directories atomically (renameat2: " + Reason(errno) +
                         ")");
    }
    if (!RenameAt2(b, staging_ / kStagingMarkerName, RENAME_NOREPLACE)) {
      Fail("cannot write", staging_ / kStagingMarkerName, errno);
    }
    ::unlink(a.c_str());
    marker_fd_ = marker.release();
  } catch (...) {
    std::lock_guard lock(ActiveMutex());
    RemoveStagingTree(staging_);
    Unregister(staging_);
    throw;
  }
}

OutputDirectory::~OutputDirectory() {
  std::lock_guard lock(ActiveMutex());
  if (!committed_) RemoveStagingTree(staging_);
  ReleaseMarker();
  Unregister(staging_);
}

void OutputDirectory::ReleaseMarker() {
  if (marker_fd_ < 0) return;
  ::close(marker_fd_);
  marker_fd_ = -1;
}

void OutputDirectory::Write(const std::string& name, std::string_view text) const {
  if (!IsPlainName(name)) throw std::logic_error("not a plain output file name: " + name);
  WriteFileChecked(staging_ / name, text);
}

void OutputDirectory::Commit() {
  std::lock_guard lock(ActiveMutex());
  const Names files = StagedFiles(staging_);
  for (const std::string& name : files) SyncPath(staging_ / name, 0);
  const Contents contents = Inspect(dir_);
  if (contents.foreign.empty()) {
    WriteFileChecked(staging_ / kManifestName, ManifestText(options_.command, files));
    CommitBySwap();
  } else if (options_.force) {
    CommitInPlace(files);
  } else {
    Refuse(given_, dir_.string() + " gained files hush did not write during the run (" +
                       ListForMessage(contents.foreign) + "); nothing was written");
  }
  committed_ = true;
  Unregister(staging_);
  SyncPath(dir_.parent_path(), O_DIRECTORY);
}

// Staging (with its manifest, without its marker) takes DIR's place in one
// rename: with RENAME_NOREPLACE if DIR is absent, else by RENAME_EXCHANGE,
// after which staging holds the previous DIR.
void OutputDirectory::CommitBySwap() {
  ::unlink((staging_ / kStagingMarkerName).c_str());
  ReleaseMarker();
  SyncPath(staging_, O_DIRECTORY);
  for (int attempt = 0; attempt < kSwapAttempts; ++attempt) {
    if (RenameAt2(staging_, dir_, RENAME_NOREPLACE)) return;
    if (errno != EEXIST) Fail("cannot rename " + staging_.string() + " to", dir_, errno);
    if (RenameAt2(staging_, dir_, RENAME_EXCHANGE)) return DisposeOfPrevious();
    if (errno != ENOENT) Fail("cannot exchange " + staging_.string() + " with", dir_, errno);
  }
  throw OutputError("--out " + given_.string() + ": " + dir_.string() +
                    " kept changing while hush tried to replace it; nothing was written");
}

// Deletes the previous DIR, now at the staging path, if it holds only hush's
// files; otherwise (changed during the run) puts it back and throws.
void OutputDirectory::DisposeOfPrevious() {
  std::error_code error;
  if (fs::is_directory(fs::symlink_status(staging_, error))) {
    const Contents previous = Inspect(staging_);
    if (previous.foreign.empty()) return RemoveHushOutput(staging_, previous);
  }
  if (!RenameAt2(staging_, dir_, RENAME_EXCHANGE)) {
    // The staging path now holds what was DIR: it must not be cleaned up.
    committed_ = true;
    Unregister(staging_);
    Fail("the previous output is now " + staging_.string() + "; cannot put it back at", dir_,
         errno);
  }
  Refuse(given_, dir_.string() +
                     " changed during the run and is no longer hush's alone; it was "
                     "left as it was and nothing was written");
}

// --force into a directory with foreign entries: hush's files move in one by
// one under an flock on DIR; foreign entries are never touched.
void OutputDirectory::CommitInPlace(const Names& files) {
  Descriptor dir_fd(::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir_fd.get() < 0) Fail("cannot open", dir_, errno);
  if (::flock(dir_fd.get(), LOCK_EX) != 0) Fail("cannot lock", dir_, errno);
  const Contents contents = InspectAt(dir_fd.get());
  Names collisions;
  for (const std::string& name : contents.foreign) {
    if (Contains(files, name) || name == kManifestName) collisions.push_back(name);
  }
  if (!collisions.empty()) {
    Refuse(given_, "hush did not write " + ListForMessage(collisions) + " in " + dir_.string() +
                       " and would replace it; nothing was written. Move it away and run again");
  }
  // The manifest first claims the earlier run's files and this run's, so an
  // interruption never leaves a file of hush's unlisted.
  Names claimed = contents.hush_files;
  for (const std::string& name : files) {
    if (!Contains(claimed, name)) claimed.push_back(name);
  }
  InstallManifestAt(dir_fd.get(), claimed);
  for (const std::string& name : files) {
    if (::renameat(AT_FDCWD, (staging_ / name).c_str(), dir_fd.get(), name.c_str()) != 0) {
      Fail("cannot move " + name + " into", dir_, errno);
    }
  }
  for (const std::string& name : contents.hush_files) {
    if (!Contains(files, name)) ::unlinkat(dir_fd.get(), name.c_str(), 0);
  }
  InstallManifestAt(dir_fd.get(), files);
  if (::fsync(dir_fd.get()) != 0) Fail("cannot sync", dir_, errno);
  spdlog::info("kept {} entries hush did not write in {}", contents.foreign.size(), dir_.string());
  RemoveStagingTree(staging_);
  ReleaseMarker();
}

void OutputDirectory::InstallManifestAt(int dir_fd, const Names& files) {
  const fs::path staged = staging_ / kManifestName;
  WriteFileChecked(staged, ManifestText(options_.command, files));
  if (::renameat(AT_FDCWD, staged.c_str(), dir_fd, kManifestName) != 0) {
    Fail("cannot move the manifest into", dir_, errno);
  }
}

void InstallInterruptCleanup() {
  sigset_t signals;
  sigemptyset(&signals);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&signals, signal_number);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([signals] {
    int signal_number = 0;
    while (sigwait(&signals, &signal_number) != 0) {
    }
    // A Commit() in progress holds the mutex and finishes first.
    std::lock_guard lock(ActiveMutex());
    for (const fs::path& staging : ActiveStaging()) {
      RemoveStagingTree(staging);
      std::fprintf(stderr, "hush: removed the unfinished output %s\n", staging.c_str());
    }
    std::fprintf(stderr, "hush: interrupted by SIG%s\n", sigabbrev_np(signal_number));
    std::_Exit(128 + signal_number);
  }).detach();
}

std::string FileName(std::string text) {
  for (char& c : text) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return text;
}

}  // namespace hush
