#include "render/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace hush {
namespace {

// Writes `bytes` to `path` (created or truncated), then syncs and closes it;
// on failure removes it and throws naming the path and the system's reason
// (a full disk: "No space left on device").
void WriteBytes(const std::filesystem::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) {
    throw std::runtime_error("cannot create " + path.string() + ": " + std::strerror(errno));
  }
  int error = 0;
  while (!bytes.empty() && error == 0) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) error = errno;
    if (n > 0) bytes.remove_prefix(static_cast<size_t>(n));
  }
  // EINVAL: a special file (a pipe, a device), nothing to sync.
  if (error == 0 && ::fsync(fd) != 0 && errno != EINVAL) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0) return;
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
  throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(error));
}

}  // namespace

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
  std::error_code ignored;
  std::filesystem::remove(partial, ignored);
  throw std::runtime_error("cannot rename " + partial.string() + " to " + target.string() + ": " +
                           error.message());
}

// Encoded in memory and written by WriteBytes, so that a failed write says why
// (cv::imwrite only says that it failed).
void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("WritePng: empty image for " + path.string());
  if (path.extension() != ".png") {
    throw std::invalid_argument("WritePng: " + path.string() + " does not end in .png");
  }
  std::vector<unsigned char> png;
  bool encoded = false;
  try {
    encoded = cv::imencode(".png", image, png);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write " + path.string() + ": PNG encoding failed (" +
                             e.what() + ")");
  }
  if (!encoded) throw std::runtime_error("cannot write " + path.string() + ": PNG encoding failed");
  const std::filesystem::path partial = PartialPath(path);
  WriteBytes(partial, {reinterpret_cast<const char*>(png.data()), png.size()});
  CommitPartial(partial, path);
}

void CheckWrittenPng(const std::filesystem::path& written, const std::filesystem::path& target) {
  // The last 12 bytes of every PNG: IEND's length (0), type and CRC.
  static constexpr unsigned char kEnd[12] = {0,   0,   0,    0,    'I',  'E',
                                             'N', 'D', 0xAE, 0x42, 0x60, 0x82};
  std::string why;
  const int fd = ::open(written.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  struct stat info;
  unsigned char end[sizeof kEnd] = {};
  if (fd < 0) {
    why = std::strerror(errno);
  } else if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    why = "not a regular file";
  } else if (info.st_size < static_cast<off_t>(sizeof kEnd) ||
             ::pread(fd, end, sizeof end, info.st_size - static_cast<off_t>(sizeof end)) !=
                 static_cast<ssize_t>(sizeof end) ||
             std::memcmp(end, kEnd, sizeof end) != 0) {
    // The writer's error is lost: a full filesystem is the likely one.
    struct statvfs space;
    const bool full = ::statvfs(written.parent_path().c_str(), &space) == 0 && space.f_bavail == 0;
    why = full ? std::strerror(ENOSPC) : "the PNG is incomplete";
  } else if (::fsync(fd) != 0 && errno != EINVAL) {
    why = std::strerror(errno);
  }
  if (fd >= 0) ::close(fd);
  if (why.empty()) return;
  std::error_code ignored;
  std::filesystem::remove(written, ignored);
  throw std::runtime_error("cannot write " + target.string() + ": " + why);
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path partial = PartialPath(path);
  WriteBytes(partial, text);
  CommitPartial(partial, path);
}

}  // namespace hush
