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
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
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
constexpr char kJournalFormat[] = "hush merge journal 1";
// Names beside DIR: .DIR.hush-staging-PID-HEX, .DIR.hush-old-PID-HEX,
// .DIR.hush-lock; earlier versions staged in DIR.partial-PID.
constexpr char kStagingInfix[] = ".hush-staging-";
constexpr char kAsideInfix[] = ".hush-old-";
constexpr char kLockSuffix[] = ".hush-lock";
constexpr char kOldStagingInfix[] = ".partial-";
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
         name != kStagingMarkerName && name != kMergeJournalName;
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

// fsync of `path`; EINVAL (nothing to sync) and, for directories, a
// filesystem that cannot sync them (EOPNOTSUPP, ENOSYS) pass.
void SyncPath(const fs::path& path, int flags) {
  Descriptor fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags));
  if (fd.get() < 0) Fail("cannot open", path, errno);
  if (::fsync(fd.get()) != 0 && errno != EINVAL && errno != EOPNOTSUPP && errno != ENOSYS) {
    Fail("cannot sync", path, errno);
  }
}

// HUSH_TEST_KILL_AT=STEP: the process kills itself at that step (see the
// header); for the tests of what a killed commit leaves. Read at every call,
// so that a forked test child can set it.
void KillPoint(const char* step) {
  const char* chosen = std::getenv("HUSH_TEST_KILL_AT");
  if (chosen && std::strcmp(chosen, step) == 0) ::kill(::getpid(), SIGKILL);
}

// The errors of a filesystem without a renameat2 flag (NFS, FUSE).
bool IsUnsupported(int error) { return error == EINVAL || error == ENOSYS || error == EOPNOTSUPP; }

bool RenameAt2(const fs::path& from, const fs::path& to, unsigned flags) {
  return ::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0;
}

// Renames the directory `from` to `to`, which must not exist: renameat2
// RENAME_NOREPLACE, or a plain rename where the filesystem lacks the flag
// (which fails on a non-empty directory at `to`, and replaces an empty one).
// Returns 0, or the errno (EEXIST when `to` is taken).
int RenameNoReplace(const fs::path& from, const fs::path& to) {
  if (RenameAt2(from, to, RENAME_NOREPLACE)) return 0;
  if (!IsUnsupported(errno)) return errno;
  if (::rename(from.c_str(), to.c_str()) == 0) return 0;
  return errno == ENOTEMPTY ? EEXIST : errno;
}

// "PID-HEX", with a random HEX, for names hush makes unique beside DIR.
std::string UniqueSuffix() {
  std::random_device device;
  char hex[16];
  std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(device()));
  return std::to_string(::getpid()) + "-" + hex;
}

bool IsUniqueSuffix(const std::string& text) {
  const size_t dash = text.find('-');
  if (dash == std::string::npos || dash == 0 || text.size() != dash + 9) return false;
  for (size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (k < dash ? !std::isdigit(static_cast<unsigned char>(c))
                 : k > dash && !std::isxdigit(static_cast<unsigned char>(c))) {
      return false;
    }
  }
  return true;
}

bool HasDigitsOnly(const std::string& text) {
  return !text.empty() &&
         std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The name `.BASE<infix>PID-HEX` of a staging or aside directory of BASE.
bool IsSiblingName(const std::string& base, const char* infix, const std::string& name) {
  const std::string prefix = "." + base + infix;
  return name.starts_with(prefix) && IsUniqueSuffix(name.substr(prefix.size()));
}

fs::path SiblingPath(const fs::path& dir, const char* infix) {
  std::string name = ".";
  name += dir.filename().string();
  name += infix;
  name += UniqueSuffix();
  return dir.parent_path() / name;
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
// then the directory if nothing else is left. `kill_step`: a KillPoint after
// the first file.
void RemoveHushOutput(const fs::path& dir, const Contents& contents,
                      const char* kill_step = nullptr) {
  for (const std::string& name : contents.hush_files) {
    ::unlink((dir / name).c_str());
    if (kill_step) KillPoint(kill_step);
  }
  if (contents.has_manifest) ::unlink((dir / kManifestName).c_str());
  if (::rmdir(dir.c_str()) != 0 && errno != ENOENT) {
    spdlog::warn("left {} in place: {}", dir.string(), Reason(errno));
  }
}

bool IsDirectoryNoFollow(const fs::path& path) {
  struct stat info;
  return ::lstat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
}

bool Exists(const fs::path& path) {
  struct stat info;
  return ::lstat(path.c_str(), &info) == 0 || errno != ENOENT;
}

// True if someone holds the flock of the file `marker` (a live writer).
bool IsHeld(const fs::path& marker) {
  Descriptor fd(::open(marker.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW));
  return fd.get() >= 0 && ::flock(fd.get(), LOCK_EX | LOCK_NB) != 0;
}

// The entries beside DIR named after it (hush's names and lookalikes), from
// one listing of its parent (a sweep's jobs/ may hold thousands of entries).
Names SiblingsOf(const fs::path& dir) {
  const std::string base = dir.filename().string();
  Descriptor parent_fd(::open(dir.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  Names siblings;
  if (parent_fd.get() < 0) return siblings;
  for (const std::string& name : ListAt(parent_fd.get())) {
    if (name.starts_with("." + base + ".hush-") || name.starts_with(base + kOldStagingInfix)) {
      siblings.push_back(name);
    }
  }
  return siblings;
}

// Removes the staging directories beside DIR that no live writer holds (left
// by a killed run); see the header for what is deleted of each.
void RemoveStaleStaging(const fs::path& dir, const Names& siblings) {
  const fs::path parent = dir.parent_path();
  const std::string base = dir.filename().string();
  const std::string old_prefix = base + kOldStagingInfix;
  for (const std::string& name : siblings) {
    const fs::path staging = parent / name;
    const bool old = name.starts_with(old_prefix) && HasDigitsOnly(name.substr(old_prefix.size()));
    if (!(old || IsSiblingName(base, kStagingInfix, name)) || !IsDirectoryNoFollow(staging)) {
      continue;
    }
    const fs::path marker = staging / kStagingMarkerName;
    struct stat info;
    if (::lstat(marker.c_str(), &info) == 0 && S_ISREG(info.st_mode)) {
      if (IsHeld(marker)) continue;
      RemoveStagingTree(staging);
    } else if (old) {
      continue;  // named like an earlier version's staging, not marked: foreign
    } else {
      // Killed as it was made, or during a commit: only what a manifest lists.
      try {
        RemoveHushOutput(staging, Inspect(staging));
      } catch (const OutputError& e) {
        spdlog::warn("left {} in place: {}", staging.string(), e.what());
      }
    }
    if (!Exists(staging)) {
      spdlog::info("removed {}, the staging directory of a killed run", staging.string());
    }
  }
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

// An existing DIR that is no directory, or a mount point.
void RefuseBadTarget(const fs::path& given, const fs::path& dir) {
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
}

// The foreign entries of `foreign` that a merge of `files` would replace
// (the reserved names included).
Names Collisions(const Names& foreign, const Names& files) {
  Names collisions;
  for (const std::string& name : foreign) {
    if (Contains(files, name) || name == kManifestName || name == kMergeJournalName) {
      collisions.push_back(name);
    }
  }
  return collisions;
}

[[noreturn]] void RefuseCollisions(const fs::path& given, const fs::path& dir,
                                   const Names& collisions) {
  Refuse(given, "hush did not write " + ListForMessage(collisions) + " in " + dir.string() +
                    " and would replace it; nothing was written. Move it away and run again");
}

// Foreign entries: refused without --force; with it, those of the names
// this command always writes.
void RefuseForeign(const fs::path& given, const fs::path& dir, const OutputOptions& options) {
  const Contents contents = Inspect(dir);
  if (contents.foreign.empty()) return;
  if (!options.force) {
    Refuse(given, dir.string() + " holds files hush did not write (" +
                      ListForMessage(contents.foreign) +
                      "); hush never deletes them. Choose a new directory, or pass --force to "
                      "add hush's files beside them");
  }
  if (const Names collisions = Collisions(contents.foreign, options.writes); !collisions.empty()) {
    RefuseCollisions(given, dir, collisions);
  }
}

// ---- previous outputs moved aside ------------------------------------------

// What a killed fallback commit left: DIR moved aside. Put back when DIR is
// absent, else deleted from its manifest (never a foreign entry).
void RepairAsides(const fs::path& dir, const Names& siblings) {
  const fs::path parent = dir.parent_path();
  const std::string base = dir.filename().string();
  for (const std::string& name : siblings) {
    const fs::path aside = parent / name;
    if (!IsSiblingName(base, kAsideInfix, name) || !IsDirectoryNoFollow(aside)) continue;
    if (!Exists(dir)) {
      const int error = RenameNoReplace(aside, dir);
      if (error == 0) {
        spdlog::warn("put back {}, the previous output, which a killed run had moved to {}",
                     dir.string(), aside.string());
        continue;
      }
      if (error != EEXIST) Fail("cannot put back " + aside.string() + " at", dir, error);
    }
    const Contents previous = Inspect(aside);
    if (!previous.foreign.empty()) {
      spdlog::warn("left {} in place: it holds files hush did not write ({})", aside.string(),
                   ListForMessage(previous.foreign));
      continue;
    }
    RemoveHushOutput(aside, previous);
    spdlog::info("removed {}, a previous output left by a killed run", aside.string());
  }
}

// ---- the merge journal ---------------------------------------------------------

// A file of a merge as the journal knows it: by name and inode (a rename
// keeps the inode, so a file at its name with another inode is not it).
struct JournalFile {
  std::string name;
  unsigned long long inode = 0;
};

struct MergeJournal {
  std::string command;
  std::string staging;                // the staging directory's name, beside DIR
  std::vector<JournalFile> files;     // staged, to be moved into DIR
  std::vector<JournalFile> previous;  // the earlier run's hush files in DIR
};

std::optional<unsigned long long> InodeAt(int dir_fd, const std::string& name) {
  struct stat info;
  if (::fstatat(dir_fd, name.c_str(), &info, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(info.st_mode)) {
    return std::nullopt;
  }
  return static_cast<unsigned long long>(info.st_ino);
}

bool IsAt(int dir_fd, const JournalFile& file) { return InodeAt(dir_fd, file.name) == file.inode; }

nlohmann::json JournalFilesJson(const std::vector<JournalFile>& files) {
  nlohmann::json list = nlohmann::json::array();
  for (const JournalFile& file : files)
    list.push_back({{"name", file.name}, {"inode", file.inode}});
  return list;
}

std::string JournalText(const MergeJournal& journal) {
  nlohmann::ordered_json text;
  text["format"] = kJournalFormat;
  text["command"] = journal.command;
  text["staging"] = journal.staging;
  text["files"] = JournalFilesJson(journal.files);
  text["previous"] = JournalFilesJson(journal.previous);
  return text.dump(2) + "\n";
}

std::optional<std::vector<JournalFile>> ParseJournalFiles(const nlohmann::json& list) {
  if (!list.is_array()) return std::nullopt;
  std::vector<JournalFile> files;
  for (const nlohmann::json& item : list) {
    if (!item.is_object() || !item.contains("name") || !item["name"].is_string() ||
        !item.contains("inode") || !item["inode"].is_number_unsigned() ||
        !IsPlainName(item["name"].get<std::string>())) {
      return std::nullopt;
    }
    files.push_back({item["name"].get<std::string>(), item["inode"].get<unsigned long long>()});
  }
  return files;
}

std::optional<MergeJournal> ParseJournal(const std::string& text) {
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (!json.is_object() || json.value("format", "") != kJournalFormat ||
      !json.contains("staging") || !json["staging"].is_string() || !json.contains("files") ||
      !json.contains("previous")) {
    return std::nullopt;
  }
  MergeJournal journal;
  journal.command = json.value("command", "");
  journal.staging = json["staging"].get<std::string>();
  std::optional<std::vector<JournalFile>> files = ParseJournalFiles(json["files"]);
  std::optional<std::vector<JournalFile>> previous = ParseJournalFiles(json["previous"]);
  if (!files || !previous) return std::nullopt;
  journal.files = std::move(*files);
  journal.previous = std::move(*previous);
  return journal;
}

bool Lists(const std::vector<JournalFile>& files, const std::string& name) {
  return std::any_of(files.begin(), files.end(),
                     [&](const JournalFile& file) { return file.name == name; });
}

// Writes `text` as `name` in `staging`, then renames it into the directory
// `dir_fd` (replacing the entry of that name, which must be hush's).
void InstallAt(const fs::path& staging, int dir_fd, const fs::path& dir, const char* name,
               const std::string& text) {
  const fs::path staged = staging / name;
  WriteFileChecked(staged, text);
  if (::renameat(AT_FDCWD, staged.c_str(), dir_fd, name) != 0) {
    Fail(std::string("cannot move ") + name + " into", dir, errno);
  }
}

// The rest of a merge from its journal (the commit's, or a killed run's):
// moves the files not moved yet from `staging` into DIR, deletes the earlier
// run's files this one did not write, installs the manifest of this run's
// files and removes the journal, then the staging directory. The caller has
// checked that every file is in staging or already moved, and that the names
// still to be moved are free or the earlier run's files.
void FinishMerge(int dir_fd, const fs::path& dir, const fs::path& staging,
                 const MergeJournal& journal) {
  Descriptor staging_fd(::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (staging_fd.get() < 0) Fail("cannot open", staging, errno);
  bool first = true;
  for (const JournalFile& file : journal.files) {
    if (!IsAt(staging_fd.get(), file)) continue;  // moved before a kill
    if (::renameat(staging_fd.get(), file.name.c_str(), dir_fd, file.name.c_str()) != 0) {
      Fail("cannot move " + file.name + " into", dir, errno);
    }
    if (std::exchange(first, false)) KillPoint("merge-moving");
  }
  KillPoint("merge-moved");
  for (const JournalFile& file : journal.previous) {
    if (!Lists(journal.files, file.name) && IsAt(dir_fd, file)) {
      ::unlinkat(dir_fd, file.name.c_str(), 0);
    }
  }
  Names files;
  for (const JournalFile& file : journal.files) files.push_back(file.name);
  InstallAt(staging, dir_fd, dir, kManifestName, ManifestText(journal.command, files));
  if (::fsync(dir_fd) != 0 && errno != EINVAL && errno != EOPNOTSUPP && errno != ENOSYS) {
    Fail("cannot sync", dir, errno);
  }
  KillPoint("merge-manifest");
  if (::unlinkat(dir_fd, kMergeJournalName, 0) != 0)
    Fail("cannot remove the journal of", dir, errno);
  RemoveStagingTree(staging);
}

// What a killed merge left: its journal in DIR. Finished from the killed
// run's staging when that holds every file not moved yet; else hush's files
// (the journal's, checked by inode) are removed from DIR.
void RepairMerge(const fs::path& given, const fs::path& dir) {
  Descriptor dir_fd(::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW));
  if (dir_fd.get() < 0) return;
  const std::optional<std::string> text = ReadAt(dir_fd.get(), kMergeJournalName);
  if (!text) return;
  const std::optional<MergeJournal> journal = ParseJournal(*text);
  // Not hush's journal: a foreign entry like any other.
  if (!journal || !IsSiblingName(dir.filename().string(), kStagingInfix, journal->staging)) return;
  const fs::path staging = dir.parent_path() / journal->staging;
  Descriptor staging_fd(::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW));
  bool complete = true;
  Names blocked;
  for (const JournalFile& file : journal->files) {
    const bool staged = staging_fd.get() >= 0 && IsAt(staging_fd.get(), file);
    if (!staged && !IsAt(dir_fd.get(), file)) complete = false;
    const bool taken = Exists(dir / file.name);
    if (staged && taken) {
      const auto earlier = std::find_if(journal->previous.begin(), journal->previous.end(),
                                        [&](const JournalFile& p) { return p.name == file.name; });
      if (earlier == journal->previous.end() || !IsAt(dir_fd.get(), *earlier)) {
        blocked.push_back(file.name);
      }
    }
  }
  if (!blocked.empty()) {
    Refuse(given, "a killed run was merging its files into " + dir.string() +
                      " and cannot finish: " + ListForMessage(blocked) +
                      " is in the way and hush did not write it; move it away and run again");
  }
  if (complete) {
    // Every file is in: the staging directory is only needed for the manifest.
    if (staging_fd.get() < 0 && ::mkdir(staging.c_str(), 0777) != 0) {
      Fail("cannot create", staging, errno);
    }
    FinishMerge(dir_fd.get(), dir, staging, *journal);
    spdlog::warn("finished the merge into {} that a killed run had begun", dir.string());
    return;
  }
  // Its staged files are gone: hush's part of DIR goes as a whole.
  for (const std::vector<JournalFile>* list : {&journal->files, &journal->previous}) {
    for (const JournalFile& file : *list) {
      if (IsAt(dir_fd.get(), file)) ::unlinkat(dir_fd.get(), file.name.c_str(), 0);
    }
  }
  ::unlinkat(dir_fd.get(), kManifestName, 0);
  if (::unlinkat(dir_fd.get(), kMergeJournalName, 0) != 0) {
    Fail("cannot remove the journal of", dir, errno);
  }
  spdlog::warn(
      "removed hush's files from {}: a killed run was merging into it and its staged files "
      "are gone; the files hush did not write are untouched",
      dir.string());
}

// ---- the lock --------------------------------------------------------------

// How a lock call ended.
enum class Locking { kLocked, kBusy, kUnsupported };

// An exclusive lock on the open file `fd`: flock, else (a filesystem without
// it) an fcntl write lock of the whole file.
Locking LockFile(int fd, bool wait) {
  int error = 0;
  while ((error = ::flock(fd, LOCK_EX | (wait ? 0 : LOCK_NB)) != 0 ? errno : 0) == EINTR) {
  }
  if (error == 0) return Locking::kLocked;
  if (error == EWOULDBLOCK) return Locking::kBusy;
  if (error != ENOLCK && error != EOPNOTSUPP && error != ENOSYS && error != EINVAL) {
    return Locking::kUnsupported;
  }
  struct flock whole = {};
  whole.l_type = F_WRLCK;
  whole.l_whence = SEEK_SET;
  while ((error = ::fcntl(fd, wait ? F_SETLKW : F_SETLK, &whole) != 0 ? errno : 0) == EINTR) {
  }
  if (error == 0) return Locking::kLocked;
  if (error == EACCES || error == EAGAIN) return Locking::kBusy;
  return Locking::kUnsupported;
}

// A lock file's text: the holder's PID and a newline, or empty (just made).
bool IsLockText(const std::string& text) {
  if (text.empty()) return true;
  return text.size() < 24 && text.back() == '\n' && HasDigitsOnly(text.substr(0, text.size() - 1));
}

std::optional<std::string> ReadFd(int fd) {
  std::string text;
  char buffer[64];
  for (off_t offset = 0;;) {
    const ssize_t n = ::pread(fd, buffer, sizeof buffer, offset);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return std::nullopt;
    if (n == 0) return text;
    text.append(buffer, static_cast<size_t>(n));
    offset += n;
    if (text.size() > 64) return text;
  }
}

bool SameFile(int fd, const fs::path& path) {
  struct stat open_file, named;
  return ::fstat(fd, &open_file) == 0 && ::lstat(path.c_str(), &named) == 0 &&
         open_file.st_dev == named.st_dev && open_file.st_ino == named.st_ino;
}

// Live staging directories and held lock files, for the interrupt thread;
// Commit() holds the mutex.
std::mutex& ActiveMutex() {
  static std::mutex mutex;
  return mutex;
}
// Each staging directory with its writer's marker descriptor, closed before
// the directory is removed: a FUSE filesystem keeps an open file that is
// deleted as a hidden file until it is closed, and the directory with it.
std::vector<std::pair<fs::path, int*>>& ActiveStaging() {
  static std::vector<std::pair<fs::path, int*>> active;
  return active;
}
std::vector<std::pair<fs::path, int>>& ActiveLocks() {
  static std::vector<std::pair<fs::path, int>> active;
  return active;
}

void Unregister(const fs::path& staging) {
  std::vector<std::pair<fs::path, int*>>& active = ActiveStaging();
  std::erase_if(active, [&](const auto& entry) { return entry.first == staging; });
}

// The regular files in staging besides the marker and the manifest.
Names StagedFiles(const fs::path& staging) {
  Descriptor fd(::open(staging.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) Fail("cannot read", staging, errno);
  Names files;
  for (const std::string& name : ListAt(fd.get())) {
    if (name == kStagingMarkerName || name == kManifestName || name == kMergeJournalName) continue;
    if (!IsRegularAt(fd.get(), name)) {
      throw std::logic_error("an output directory holds regular files only: " + name);
    }
    files.push_back(name);
  }
  return files;
}

}  // namespace

namespace {

// The text of a lock file another process holds: it writes its PID right
// after it takes the lock, so an empty file is given up to 100 ms.
std::optional<std::string> HolderText(int fd) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    std::optional<std::string> text = ReadFd(fd);
    if (!text || !text->empty()) return text;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return ReadFd(fd);
}

}  // namespace

OutputLock::OutputLock(const fs::path& given, const fs::path& dir, bool wait)
    : path_(dir.parent_path() / ("." + dir.filename().string() + kLockSuffix)) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    // Held from the file's creation to its registration (but not while
    // waiting), so that an interrupt never leaves a lock file of ours behind.
    std::unique_lock guard(ActiveMutex());
    Descriptor fd(::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666));
    if (fd.get() < 0) {
      if (errno == ELOOP || errno == EISDIR) {
        Refuse(given, path_.string() + " is in the way and hush did not create it; remove it");
      }
      Refuse(given, "cannot write in " + dir.parent_path().string() + " (creating the lock file " +
                        path_.string() + ": " + Reason(errno) + ")");
    }
    struct stat info;
    const std::optional<std::string> text = ReadFd(fd.get());
    if (::fstat(fd.get(), &info) != 0 || !S_ISREG(info.st_mode) || !text || !IsLockText(*text)) {
      Refuse(given, path_.string() + " is in the way and hush did not write it; remove it");
    }
    Locking locking = LockFile(fd.get(), false);
    if (locking == Locking::kBusy) {
      const std::optional<std::string> holder = HolderText(fd.get());
      const std::string pid = holder && !holder->empty() && IsLockText(*holder)
                                  ? "hush process " + holder->substr(0, holder->size() - 1)
                                  : "another hush process";
      if (!wait) {
        Refuse(given, dir.string() + " is being written by " + pid + " (lock " + path_.string() +
                          "); wait until it is done, or pass --wait");
      }
      spdlog::info("waiting for {}, which writes {}", pid, dir.string());
      guard.unlock();
      locking = LockFile(fd.get(), true);
      guard.lock();
    }
    if (locking == Locking::kUnsupported) {
      spdlog::warn(
          "cannot lock {} ({}); another hush writing {} at the same time would not be stopped",
          path_.string(), Reason(errno), dir.string());
    }
    // The holder before us removed the file as it let go: lock the new one.
    if (!SameFile(fd.get(), path_)) continue;
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (::ftruncate(fd.get(), 0) != 0 || ::pwrite(fd.get(), pid.data(), pid.size(), 0) < 0) {
      Fail("cannot write", path_, errno);
    }
    fd_ = fd.release();
    ActiveLocks().emplace_back(path_, fd_);
    return;
  }
  Refuse(given, path_.string() + " kept changing while hush tried to lock it");
}

OutputLock::~OutputLock() { Release(); }

OutputLock::OutputLock(OutputLock&& other) noexcept
    : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
  if (this != &other) {
    Release();
    path_ = std::move(other.path_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

// The file goes before the lock, so a waiter that gets the lock finds the
// file gone and locks a new one.
void OutputLock::Release() {
  if (fd_ < 0) return;
  std::lock_guard lock(ActiveMutex());
  if (SameFile(fd_, path_)) ::unlink(path_.c_str());
  ::close(fd_);
  std::vector<std::pair<fs::path, int>>& active = ActiveLocks();
  active.erase(std::remove(active.begin(), active.end(), std::make_pair(path_, fd_)), active.end());
  fd_ = -1;
}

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

OutputTree PrepareOutputTree(const fs::path& out, const OutputOptions& options,
                             const std::string& marker_name, std::string_view marker_text,
                             const std::vector<std::string>& subdirectories) {
  OutputTree tree;
  tree.dir = CheckOutputTree(out, options, marker_name);
  tree.lock = OutputLock(out, tree.dir, options.wait);
  const fs::path& dir = tree.dir;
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
  return tree;
}

bool IsOutputScratchName(const std::string& name) {
  const size_t old = name.rfind(kOldStagingInfix);
  if (old != std::string::npos && old > 0 &&
      HasDigitsOnly(name.substr(old + std::strlen(kOldStagingInfix)))) {
    return true;
  }
  if (!name.starts_with(".")) return false;
  if (name.size() > std::strlen(kLockSuffix) + 1 && name.ends_with(kLockSuffix)) return true;
  for (const char* infix : {kStagingInfix, kAsideInfix}) {
    const size_t at = name.rfind(infix);
    if (at != std::string::npos && at > 1 && IsUniqueSuffix(name.substr(at + std::strlen(infix)))) {
      return true;
    }
  }
  return false;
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

// Validation, the lock, the repair of a killed run's commit, then staging (see
// the header).
OutputDirectory::OutputDirectory(const fs::path& out, const OutputOptions& options)
    : given_(out), options_(options) {
  if (out.empty()) Refuse(given_, "the path is empty");
  dir_ = Resolve(out);
  RefuseProtected(given_, dir_);
  RefuseBadParent(given_, dir_.parent_path());
  RefuseBadTarget(given_, dir_);
  lock_ = OutputLock(given_, dir_, options_.wait);
  const Names siblings = SiblingsOf(dir_);
  RepairAsides(dir_, siblings);
  RepairMerge(given_, dir_);
  RefuseForeign(given_, dir_, options_);
  RemoveStaleStaging(dir_, siblings);
  CreateStaging();
}

// Made under a fresh name and registered for the interrupt thread under its
// mutex; the marker is locked right after it is made (a staging directory
// without one is dead only for the holder of DIR's lock, which is this run).
void OutputDirectory::CreateStaging() {
  {
    std::lock_guard lock(ActiveMutex());
    int error = EEXIST;
    for (int attempt = 0; attempt < 100 && error == EEXIST; ++attempt) {
      staging_ = SiblingPath(dir_, kStagingInfix);
      error = ::mkdir(staging_.c_str(), 0777) == 0 ? 0 : errno;
    }
    if (error != 0) {
      Refuse(given_, "cannot write in " + dir_.parent_path().string() +
                         " (creating the staging directory " + staging_.string() + ": " +
                         Reason(error) + ")");
    }
    ActiveStaging().emplace_back(staging_, &marker_fd_);
  }
  try {
    const fs::path path = staging_ / kStagingMarkerName;
    Descriptor marker(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (marker.get() < 0) {
      Refuse(given_, "cannot write in " + staging_.string() + ": " + Reason(errno));
    }
    // Held while this writer lives (flock, else fcntl: no warning where only
    // flock is missing; IsHeld then takes every marker for a live one).
    if (LockFile(marker.get(), true) == Locking::kUnsupported) {
      spdlog::warn("cannot lock {} ({})", path.string(), Reason(errno));
    }
    const std::string text = "hush staging directory of process " + std::to_string(::getpid());
    if (::write(marker.get(), text.data(), text.size()) < 0) Fail("cannot write", path, errno);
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
  ReleaseMarker();
  if (!committed_) RemoveStagingTree(staging_);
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
// rename: a fresh name if DIR is absent, else by RENAME_EXCHANGE, after which
// staging holds the previous DIR, or by the fallback where the filesystem
// cannot exchange.
void OutputDirectory::CommitBySwap() {
  ReleaseMarker();
  ::unlink((staging_ / kStagingMarkerName).c_str());
  SyncPath(staging_, O_DIRECTORY);
  for (int attempt = 0; attempt < kSwapAttempts; ++attempt) {
    const int error = RenameNoReplace(staging_, dir_);
    if (error == 0) return;
    if (error != EEXIST) Fail("cannot rename " + staging_.string() + " to", dir_, error);
    if (RenameAt2(staging_, dir_, RENAME_EXCHANGE)) {
      KillPoint("swap-exchanged");
      return DisposeOfPrevious();
    }
    if (IsUnsupported(errno)) return ReplaceByMovingAside();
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
    if (previous.foreign.empty()) return RemoveHushOutput(staging_, previous, "swap-old-removing");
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

// A filesystem without RENAME_EXCHANGE: DIR is renamed aside, staging takes
// its name, the aside directory is deleted from its manifest. A kill in
// between leaves DIR absent or whole, and the aside directory for the next
// run to repair (see the header).
void OutputDirectory::ReplaceByMovingAside() {
  const fs::path aside = SiblingPath(dir_, kAsideInfix);
  int error = RenameNoReplace(dir_, aside);
  if (error == ENOENT) error = RenameNoReplace(staging_, dir_);  // DIR went meanwhile
  if (error != 0) Fail("cannot move " + dir_.string() + " aside to", aside, error);
  if (!Exists(aside)) return;
  KillPoint("swap-aside");
  const Contents previous = Inspect(aside);
  if (!previous.foreign.empty()) {
    if (const int back = RenameNoReplace(aside, dir_)) {
      Fail("the previous output is now " + aside.string() + "; cannot put it back at", dir_, back);
    }
    Refuse(given_, dir_.string() +
                       " changed during the run and is no longer hush's alone; it was "
                       "left as it was and nothing was written");
  }
  if (const int moved = RenameNoReplace(staging_, dir_)) {
    const int back = RenameNoReplace(aside, dir_);
    Fail(back == 0 ? "cannot rename " + staging_.string() + " to"
                   : "the previous output is now " + aside.string() + "; cannot rename " +
                         staging_.string() + " to",
         dir_, moved);
  }
  KillPoint("swap-moved-in");
  SyncPath(dir_.parent_path(), O_DIRECTORY);
  RemoveHushOutput(aside, previous, "swap-old-removing");
}

// --force into a directory with foreign entries: the journal goes in first
// (the commit point), then hush's files one by one; foreign entries are never
// touched.
void OutputDirectory::CommitInPlace(const Names& files) {
  Descriptor dir_fd(::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (dir_fd.get() < 0) Fail("cannot open", dir_, errno);
  const Contents contents = InspectAt(dir_fd.get());
  if (const Names collisions = Collisions(contents.foreign, files); !collisions.empty()) {
    RefuseCollisions(given_, dir_, collisions);
  }
  Descriptor staging_fd(::open(staging_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (staging_fd.get() < 0) Fail("cannot open", staging_, errno);
  MergeJournal journal;
  journal.command = options_.command;
  journal.staging = staging_.filename().string();
  for (const std::string& name : files) {
    journal.files.push_back({name, InodeAt(staging_fd.get(), name).value_or(0)});
  }
  for (const std::string& name : contents.hush_files) {
    journal.previous.push_back({name, InodeAt(dir_fd.get(), name).value_or(0)});
  }
  InstallAt(staging_, dir_fd.get(), dir_, kMergeJournalName, JournalText(journal));
  if (::fsync(dir_fd.get()) != 0 && errno != EINVAL && errno != EOPNOTSUPP && errno != ENOSYS) {
    Fail("cannot sync", dir_, errno);
  }
  KillPoint("merge-journal");
  // From here the journal makes the staging directory the merge's.
  ReleaseMarker();
  FinishMerge(dir_fd.get(), dir_, staging_, journal);
  spdlog::info("kept {} entries hush did not write in {}", contents.foreign.size(), dir_.string());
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
    for (const auto& [staging, marker_fd] : ActiveStaging()) {
      if (*marker_fd >= 0) ::close(std::exchange(*marker_fd, -1));
      RemoveStagingTree(staging);
      std::fprintf(stderr, "hush: removed the unfinished output %s\n", staging.c_str());
    }
    for (const auto& [path, fd] : ActiveLocks()) {
      if (SameFile(fd, path)) ::unlink(path.c_str());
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
