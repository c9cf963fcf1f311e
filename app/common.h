// Pieces the hush commands share: options from a world file, the staged
// output directory, text output.
#pragma once

#include <filesystem>
#include <string>

#include "planning/ccp.h"
#include "planning/execution.h"
#include "sim/world_spec.h"

namespace hush {

// CCP options from the world's synthesis section.
CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads);

// Rollout options from the world's evaluation section.
RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads,
                                       BelievedEnd believed_end);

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
