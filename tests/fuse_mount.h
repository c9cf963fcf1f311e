// A FUSE mount (bindfs) for the tests of filesystems without
// renameat2(RENAME_EXCHANGE), as network and cluster filesystems are.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/fixture.h"

namespace hush::testing {

// A FUSE mount (bindfs) of a temporary directory; not mounted when bindfs,
// fusermount or /dev/fuse is missing or the mount fails.
class FuseMount {
 public:
  FuseMount() {
    std::filesystem::create_directories(temp_.path() / "source");
    std::filesystem::create_directories(path_);
    if (!std::filesystem::exists("/dev/fuse") || !HasProgram("bindfs") ||
        (!HasProgram("fusermount") && !HasProgram("fusermount3"))) {
      return;
    }
    mounted_ = Shell("bindfs '" + (temp_.path() / "source").string() + "' '" + path_.string() +
                     "' 2>/dev/null") == 0;
  }
  ~FuseMount() {
    if (!mounted_) return;
    // Lazily (-z) if a plain unmount fails, so that the temporary directory
    // can go.
    const std::string at = " '" + path_.string() + "' 2>/dev/null";
    Shell("fusermount -u" + at + " || fusermount -uz" + at + " || fusermount3 -u" + at +
          " || fusermount3 -uz" + at);
  }
  FuseMount(const FuseMount&) = delete;
  FuseMount& operator=(const FuseMount&) = delete;
  bool mounted() const { return mounted_; }
  const std::filesystem::path& path() const { return path_; }

 private:
  static int Shell(const std::string& command) { return std::system(command.c_str()); }
  static bool HasProgram(const std::string& name) {
    return Shell("command -v " + name + " >/dev/null 2>&1") == 0;
  }

  TempDir temp_;
  std::filesystem::path path_ = temp_.path() / "mount";
  bool mounted_ = false;
};

}  // namespace hush::testing
