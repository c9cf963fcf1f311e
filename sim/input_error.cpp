#include "sim/input_error.h"

namespace hush {

namespace {

// "file: message" or "file:line: message".
std::string Located(const std::filesystem::path& file, int line, const std::string& message) {
  std::string text = file.string();
  if (line != WorldError::kWholeFile) text.append(":").append(std::to_string(line));
  return text.append(": ").append(message);
}

}  // namespace

WorldError::WorldError(const std::filesystem::path& file, int line, const std::string& message)
    : std::runtime_error(Located(file, line, message)),
      file_(file),
      line_(line) {}

WorldError::WorldError(const std::filesystem::path& file, int line, int column,
                       const std::string& message)
    : std::runtime_error(file.string() + ":" + std::to_string(line) + ":" + std::to_string(column) +
                         ": " + message),
      file_(file),
      line_(line),
      column_(column) {}

}  // namespace hush
