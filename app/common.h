// Pieces the hush commands share: the staged output directory, text output.
#pragma once

#include <filesystem>
#include <string>

namespace hush {

// An output directory written atomically: files go into a private staging
// directory beside `out`, which replaces `out` on Commit(); without Commit()
// (an exception, a failure) the staging directory is removed and `out` is
// left as it was.
class StagedDirectory {
 public:
  explicit StagedDirectory(std::filesystem::path out);
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  const std::filesystem::path& path() const { return staging_; }
  void Commit();

 private:
  std::filesystem::path out_;
  std::filesystem::path staging_;
  bool committed_ = false;
};

// Writes `text` to `path`; throws std::runtime_error on failure.
void WriteText(const std::filesystem::path& path, const std::string& text);

}  // namespace hush
