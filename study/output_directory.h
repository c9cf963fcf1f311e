// The one way a hush command writes its output directory (`--out DIR`): the
// directory is validated before any computation, written in a private staging
// directory beside it, and committed so that DIR is always complete or
// absent. hush never deletes or overwrites a file it did not write.
//
// Ownership. Every output directory carries `.hush-manifest.json` (format,
// hush version, command, and the list of files hush wrote there). A file is
// hush's when it is a regular file named in a valid manifest of its directory;
// every other entry is foreign. Beside DIR (in its parent) hush owns the names
// that start with `.DIR.hush-` (DIR's own name): staging directories, a
// previous output moved aside, the lock file.
//
// Validation (the constructor; OutputError naming `--out` and the path):
//  - refused outright, even with --force: `/`, the working directory or one of
//    its ancestors, $HOME or one of its ancestors, an existing non-directory
//    (a file, e.g. the world file; a symlink to one, a dangling symlink), a
//    mount point, a parent that does not exist, is not a directory or in which
//    the lock file or the staging directory cannot be created;
//  - an existing DIR with foreign entries is refused unless `force`;
//  - an absent DIR, an empty one, or one holding only hush's files is fine.
//
// Lock. The constructor takes an advisory lock on `.DIR.hush-lock` beside DIR
// (flock; fcntl where flock is not supported; a warning and no lock where
// neither is) and holds it until the object is destroyed, i.e. for the whole
// command; the file holds the holder's PID and is removed on release (a
// killed holder leaves it, and the next run reuses it). A second writer is
// refused with OutputError naming the path and the holder's PID, or waits
// with `wait` (--wait). Everything below happens under the lock.
//
// Repair (the constructor, before validating DIR's contents), of what a
// killed commit leaves:
//  - a previous output moved aside (`.DIR.hush-old-PID-HEX`, recognised by its
//    name and by holding only the files of its own manifest): put back if DIR
//    is absent (the killed run's output is dropped: DIR is the whole previous
//    output again), deleted from its manifest if DIR exists (the new output
//    was already in place);
//  - a merge journal `.hush-merge-journal.json` in DIR: the merge is finished
//    from the killed run's staging directory (the journal is the commit
//    point); if that staging lost files, hush's files are all removed from
//    DIR instead (its foreign entries alone are left). A foreign entry in the
//    way of a file to move stops the repair with OutputError, nothing changed.
//
// Commit. Swap mode (DIR absent, empty or only hush's files): staging gets its
// manifest and takes DIR's place: an absent DIR by one rename (renameat2
// RENAME_NOREPLACE, or a plain rename where the filesystem lacks it, which
// fails on a DIR that appeared non-empty); an existing one by one renameat2
// RENAME_EXCHANGE, so DIR is always the whole previous output or the whole
// new one, and the previous one is then deleted file by file from its own
// manifest. A filesystem without RENAME_EXCHANGE (NFS, FUSE; found by trying:
// EINVAL, ENOSYS, EOPNOTSUPP) gets the fallback: DIR is renamed aside to
// `.DIR.hush-old-PID-HEX`, staging is renamed to DIR, the aside directory is
// deleted from its manifest; a kill in between is repaired as above. If DIR
// gained foreign entries during the run, the commit is undone and throws.
// Merge mode (`force` and DIR holds foreign entries): the journal (the staged
// files and the previous run's) is renamed into DIR, then hush's files are
// renamed in one by one (each replacement atomic), the earlier run's files
// that this run did not write are deleted, the manifest lists this run's
// files only, and the journal goes; foreign entries are never touched. A
// foreign entry with the name of a file this run writes is an error (nothing
// is changed): found by the constructor for OutputOptions::writes, before
// any computation, else by the commit.
//
// Staging. `.DIR.hush-staging-PID-HEX` beside DIR (HEX random, the directory
// created anew), holding a marker `.hush-staging` on which the writer holds
// an flock while it lives. A later run removes sibling staging directories:
// with a marker nobody holds, their regular files and symlinks; without a
// marker (a run killed as it made the directory, or during the commit), only
// the files of their manifest and the manifest, and the directory if that
// leaves it empty; anything else stays. The staging directories of earlier
// hush versions (`DIR.partial-PID`) are removed only with an unheld marker.
//
// Testing hook: with HUSH_TEST_KILL_AT=STEP in the environment the process
// kills itself (SIGKILL) at that step of a commit: swap-exchanged,
// swap-aside, swap-moved-in, swap-old-removing, merge-journal, merge-moving,
// merge-moved, merge-manifest.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hush {

// A bad `--out` or a failed write of the output; the message names the path.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// The failed write (a full disk, an I/O error), as opposed to a bad `--out`.
class OutputWriteError : public OutputError {
 public:
  using OutputError::OutputError;
};

// The manifest hush leaves in every output directory, the marker of a
// staging directory and the journal of a merge (reserved names).
inline constexpr char kManifestName[] = ".hush-manifest.json";
inline constexpr char kStagingMarkerName[] = ".hush-staging";
inline constexpr char kMergeJournalName[] = ".hush-merge-journal.json";

struct OutputOptions {
  std::string command;  // the hush subcommand, recorded in the manifest
  bool force = false;   // --force: write beside foreign files (kept untouched)
  bool wait = false;    // --wait: wait for another writer's lock instead of refusing
  // Files the command writes on every run: with `force`, a foreign entry of
  // one of these names (or of a reserved name) is refused by the constructor,
  // before any computation, as Commit() would refuse it after.
  std::vector<std::string> writes = {};
};

// The advisory lock of one output path (see "Lock" above), held from
// construction to destruction; movable. Throws OutputError when another
// process holds it (unless `wait`) or the lock file cannot be made.
class OutputLock {
 public:
  OutputLock() = default;
  // `given`: --out as typed, for messages; `dir`: absolute, resolved.
  OutputLock(const std::filesystem::path& given, const std::filesystem::path& dir, bool wait);
  ~OutputLock();
  OutputLock(OutputLock&& other) noexcept;
  OutputLock& operator=(OutputLock&& other) noexcept;

 private:
  void Release();

  std::filesystem::path path_;  // .DIR.hush-lock
  int fd_ = -1;                 // holds the lock; -1 when none is held
};

// An output directory being written; see the file comment for the semantics.
class OutputDirectory {
 public:
  // Validates `out` and creates the staging directory (after removing stale
  // ones); throws OutputError. Construct it before any computation.
  OutputDirectory(const std::filesystem::path& out, const OutputOptions& options);
  // Without Commit(), removes the staging directory; DIR is left as it was.
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  // The staging directory: every regular file written here is committed and
  // listed in the manifest (writers other than Write() may use it directly).
  const std::filesystem::path& path() const { return staging_; }
  // Writes `text` to the file `name` (a plain file name) in staging; throws
  // OutputError naming the file when any step fails.
  void Write(const std::string& name, std::string_view text) const;
  // Syncs every staged file, then swaps or merges into DIR (see above);
  // throws OutputError, leaving DIR as it was.
  void Commit();

 private:
  void CreateStaging();
  void CommitBySwap();
  void ReplaceByMovingAside();
  void CommitInPlace(const std::vector<std::string>& files);
  void DisposeOfPrevious();
  void ReleaseMarker();

  std::filesystem::path given_;    // --out as typed, for messages
  std::filesystem::path dir_;      // DIR, absolute, symlinks resolved
  std::filesystem::path staging_;  // .DIR.hush-staging-PID-HEX
  OutputOptions options_;
  OutputLock lock_;
  int marker_fd_ = -1;  // holds the flock on the staging marker
  bool committed_ = false;
};

// A directory of output directories (`hush sweep --out DIR`), prepared and
// locked for the command.
struct OutputTree {
  std::filesystem::path dir;  // DIR, absolute
  OutputLock lock;            // DIR's lock (see OutputDirectory), held while this lives
};

// A directory of output directories (`hush sweep --out DIR`): each output
// inside it is an OutputDirectory of its own (complete or absent), and DIR
// carries the marker file `marker_name` with `marker_text`, written once, by
// which hush knows DIR as its own on a later run. DIR is validated as an
// OutputDirectory's (protected paths, its parent, a non-directory, a mount
// point); an existing DIR must be empty or carry the marker, or `force` be
// set (hush's outputs then go beside the foreign entries, which are never
// touched). Takes DIR's lock (as an OutputDirectory does: refused, or waited
// for with `options.wait`, while another process holds it), creates DIR and
// the subdirectories `subdirectories` when absent (an entry of that name that
// is not a directory is refused) and returns DIR with its lock. Throws
// OutputError.
// PrepareOutputTree's checks alone: nothing is created or locked (for
// --dry-run).
std::filesystem::path CheckOutputTree(const std::filesystem::path& out,
                                      const OutputOptions& options, const std::string& marker_name);
OutputTree PrepareOutputTree(const std::filesystem::path& out, const OutputOptions& options,
                             const std::string& marker_name, std::string_view marker_text,
                             const std::vector<std::string>& subdirectories);

// True if `name` is one that hush gives to a transient entry beside an output
// directory (staging, a previous output moved aside, the lock file, and the
// staging names of earlier versions): not an output of its own.
bool IsOutputScratchName(const std::string& name);

// The bytes of the file at `path`; empty when it cannot be read.
std::string ReadFileText(const std::filesystem::path& path);

// Writes `text` to `path` (created or truncated), then fsyncs and closes it,
// checking every step; throws OutputError naming the path and the reason.
void WriteFileChecked(const std::filesystem::path& path, std::string_view text);

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and starts a thread
// that waits for them: on one, it removes the staging directory of every live
// OutputDirectory (a Commit in progress finishes first) and the lock files it
// holds, and exits the process with 128 + the signal number. Call first thing in main(), before any
// other thread exists, so that every thread inherits the blocked mask.
void InstallInterruptCleanup();

// `text` as a file name: every character but letters and digits made '_'.
std::string FileName(std::string text);

}  // namespace hush
