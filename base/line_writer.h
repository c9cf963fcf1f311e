// LineWriter: fast text for the large record files (policy CSVs, PRISM
// chains: tens of millions of lines on four robots). Integers and doubles
// are appended to a buffer that goes to the file in large blocks; a double is
// written as the shortest text that reads back as the same double
// (std::to_chars: 0.1, not 0.10000000000000001), three to five times faster
// than printf's %.17g. A failed write shows in std::ferror(file), as with
// fprintf.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>

namespace hush {

class LineWriter {
 public:
  explicit LineWriter(std::FILE* file) : file_(file) { buffer_.reserve(kBlock + kLongest); }
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;
  ~LineWriter() { Flush(); }

  template <typename Number>
  LineWriter& Put(Number value) {
    char text[kLongest];
    const char* end = std::to_chars(text, text + kLongest, value).ptr;
    buffer_.append(text, static_cast<size_t>(end - text));
    return *this;
  }
  LineWriter& Put(char c) {
    buffer_.push_back(c);
    if (c == '\n' && buffer_.size() >= kBlock) Flush();
    return *this;
  }
  void Flush() {
    if (!buffer_.empty()) std::fwrite(buffer_.data(), 1, buffer_.size(), file_);
    buffer_.clear();
  }

 private:
  static constexpr size_t kBlock = 1 << 20;
  static constexpr int kLongest = 32;  // a double's shortest text has at most 24 characters
  std::FILE* file_;
  std::string buffer_;
};

}  // namespace hush
