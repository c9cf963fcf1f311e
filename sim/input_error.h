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
// (1-based; 0 when not); problems of the whole file (it cannot be opened or
// read, it is too large, its name is not UTF-8) are on line kWholeFile and
// read "file: message", with no line a reader would look for.
class WorldError : public std::runtime_error {
 public:
  static constexpr int kWholeFile = 0;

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
