// WorldError: the error of every hush input file (world files, sweep files),
// what is wrong and where. The YAML reader (sim/yaml_document.h) and the
// parsers above it throw it; the command line reports it as bad input.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace hush {

// A problem in an input file: what and where. what() reads "file:line:
// message", or "file:line:column: message" where the column is known
// (1-based; 0 when not); problems of the whole file (it cannot be read, it is
// too large) are on line 1.
class WorldError : public std::runtime_error {
 public:
  WorldError(const std::filesystem::path& file, int line, const std::string& message);
  WorldError(const std::filesystem::path& file, int line, int column, const std::string& message);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::filesystem::path file_;
  int line_;
  int column_ = 0;
};

}  // namespace hush
