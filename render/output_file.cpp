#include "render/output_file.h"

#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

namespace hush {

std::filesystem::path PartialPath(const std::filesystem::path& target) {
  std::string name(1, '.');
  name += target.stem().string();
  name += '.';
  name += std::to_string(::getpid());
  name += ".partial";
  name += target.extension().string();
  return target.parent_path() / name;
}

void CommitPartial(const std::filesystem::path& partial, const std::filesystem::path& target) {
  std::error_code error;
  std::filesystem::rename(partial, target, error);
  if (!error) return;
  std::filesystem::remove(partial, error);
  throw std::runtime_error("cannot rename " + partial.string() + " to " + target.string());
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("WritePng: empty image for " + path.string());
  if (path.extension() != ".png") {
    throw std::invalid_argument("WritePng: " + path.string() + " does not end in .png");
  }
  const std::filesystem::path partial = PartialPath(path);
  bool written = false;
  try {
    written = cv::imwrite(partial.string(), image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) {
    std::error_code error;
    std::filesystem::remove(partial, error);
    throw std::runtime_error("cannot write " + path.string());
  }
  CommitPartial(partial, path);
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = PartialPath(path);
  std::ofstream out(partial, std::ios::binary);
  out << text;
  out.close();
  if (out.fail()) {
    std::error_code error;
    std::filesystem::remove(partial, error);
    throw std::runtime_error("cannot write " + path.string());
  }
  CommitPartial(partial, path);
}

}  // namespace hush
