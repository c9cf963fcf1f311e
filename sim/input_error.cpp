#include "sim/input_error.h"

namespace hush {

WorldError::WorldError(const std::filesystem::path& file, int line, const std::string& message)
    : std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + message),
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
