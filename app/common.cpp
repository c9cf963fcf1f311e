#include "app/common.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace hush {

StagedDirectory::StagedDirectory(std::filesystem::path out) : out_(std::move(out)) {
  staging_ =
      out_.parent_path() / (out_.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::filesystem::remove_all(staging_);
  std::filesystem::create_directories(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove_all(staging_, ignored);
  }
}

void StagedDirectory::Commit() {
  std::filesystem::remove_all(out_);
  std::filesystem::rename(staging_, out_);
  committed_ = true;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace hush
