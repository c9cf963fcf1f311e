// The one way a hush command writes its output directory (`--out DIR`): the
// directory is validated before any computation, written in a private staging
// directory beside it, and committed by an atomic swap. hush never deletes or
// overwrites a file it did not write.
//
// Ownership. Every output directory carries `.hush-manifest.json` (format,
// hush version, command, and the list of files hush wrote there). A file is
// hush's when it is a regular file named in a valid manifest of its directory;
// every other entry is foreign.
//
// Validation (the constructor; OutputError naming `--out` and the path):
//  - refused outright, even with --force: `/`, the working directory or one of
//    its ancestors, $HOME or one of its ancestors, an existing non-directory
//    (a file, e.g. the world file; a symlink to one, a dangling symlink), a
//    mount point, a parent that does not exist, is not a directory or in which
//    the staging directory cannot be created, and a filesystem without atomic
//    directory exchange (renameat2 RENAME_EXCHANGE, e.g. NFS);
//  - an existing DIR with foreign entries is refused unless `force`;
//  - an absent DIR, an empty one, or one holding only hush's files is fine.
//
// Commit. Swap mode (DIR absent, empty or only hush's files): staging gets its
// manifest and is exchanged with DIR in one renameat2, so DIR is always either
// the whole previous output or the whole new one; the previous one is then
// deleted file by file from its own manifest. If DIR gained foreign entries
// during the run, the exchange is undone and Commit throws. Concurrent hush
// writers to one DIR: each commit is one exchange, the last one wins, all
// succeed. Merge mode (`force` and DIR holds foreign entries): under an
// exclusive flock on DIR, hush's files are renamed into DIR one by one (each
// replacement atomic, the directory as a whole is not), the earlier run's
// hush files that this run did not write are deleted, and the manifest lists
// this run's files only; foreign entries are never touched. A foreign entry
// with the name of a file this run writes is an error (nothing is changed).
//
// Staging. DIR.partial-PID beside DIR, holding a marker `.hush-staging` on
// which the writer holds an flock while it lives. A later run deletes the
// files of sibling staging directories whose marker is unlocked (left by a
// killed run); directories named like staging without the marker are
// foreign and never touched.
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

// The manifest hush leaves in every output directory, and the marker of a
// staging directory (both reserved names).
inline constexpr char kManifestName[] = ".hush-manifest.json";
inline constexpr char kStagingMarkerName[] = ".hush-staging";

struct OutputOptions {
  std::string command;  // the hush subcommand, recorded in the manifest
  bool force = false;   // --force: write beside foreign files (kept untouched)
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
  void CommitInPlace(const std::vector<std::string>& files);
  void DisposeOfPrevious();
  void InstallManifestAt(int dir_fd, const std::vector<std::string>& files);
  void ReleaseMarker();

  std::filesystem::path given_;    // --out as typed, for messages
  std::filesystem::path dir_;      // DIR, absolute, symlinks resolved
  std::filesystem::path staging_;  // DIR.partial-PID
  OutputOptions options_;
  int marker_fd_ = -1;  // holds the flock on the staging marker
  bool committed_ = false;
};

// A directory of output directories (`hush sweep --out DIR`): each output
// inside it is an OutputDirectory of its own (complete or absent), and DIR
// carries the marker file `marker_name` with `marker_text`, written once, by
// which hush knows DIR as its own on a later run. DIR is validated as an
// OutputDirectory's (protected paths, its parent, a non-directory, a mount
// point); an existing DIR must be empty or carry the marker, or `force` be
// set (hush's outputs then go beside the foreign entries, which are never
// touched). Creates DIR and the subdirectories `subdirectories` when absent
// (an entry of that name that is not a directory is refused) and returns DIR,
// absolute. Throws OutputError.
// PrepareOutputTree's checks alone: nothing is created (for --dry-run).
std::filesystem::path CheckOutputTree(const std::filesystem::path& out,
                                      const OutputOptions& options, const std::string& marker_name);
std::filesystem::path PrepareOutputTree(const std::filesystem::path& out,
                                        const OutputOptions& options,
                                        const std::string& marker_name,
                                        std::string_view marker_text,
                                        const std::vector<std::string>& subdirectories);

// The bytes of the file at `path`; empty when it cannot be read.
std::string ReadFileText(const std::filesystem::path& path);

// Writes `text` to `path` (created or truncated), then fsyncs and closes it,
// checking every step; throws OutputError naming the path and the reason.
void WriteFileChecked(const std::filesystem::path& path, std::string_view text);

// Blocks SIGINT, SIGTERM and SIGHUP in the calling thread and starts a thread
// that waits for them: on one, it removes the staging directory of every live
// OutputDirectory (a Commit in progress finishes first) and exits the process
// with 128 + the signal number. Call first thing in main(), before any other
// thread exists, so that every thread inherits the blocked mask.
void InstallInterruptCleanup();

// `text` as a file name: every character but letters and digits made '_'.
std::string FileName(std::string text);

}  // namespace hush
