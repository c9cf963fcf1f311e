// LineWriter (base/line_writer.h): every double reads back as itself, lines
// longer than a block and more lines than a block arrive whole and in order,
// and a write to a file that cannot take it shows in ferror.
#include "base/line_writer.h"

#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace hush {
namespace {

// The text a LineWriter wrote through a temporary file.
template <typename Write>
std::string Written(Write&& write) {
  std::FILE* file = std::tmpfile();
  EXPECT_NE(file, nullptr);
  {
    LineWriter out(file);
    write(out);
  }
  std::rewind(file);
  std::string text;
  char block[4096];
  size_t got = 0;
  while ((got = std::fread(block, 1, sizeof block, file)) > 0) text.append(block, got);
  std::fclose(file);
  return text;
}

TEST(LineWriter, DoublesReadBackExactly) {
  std::mt19937_64 random(7);
  std::vector<double> values = {0.1, 1.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, -0.0, 0.0};
  for (int k = 0; k < 10000; ++k) {
    const double magnitude = std::ldexp(1.0, static_cast<int>(random() % 2000) - 1000);
    values.push_back(std::uniform_real_distribution<double>(0.0, 1.0)(random) * magnitude);
  }
  const std::string text = Written([&](LineWriter& out) {
    for (double v : values) out.Put(v).Put('\n');
  });
  std::istringstream lines(text);
  std::string line;
  size_t k = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(k, values.size());
    double back = std::numeric_limits<double>::quiet_NaN();
    const auto [end, error] = std::from_chars(line.data(), line.data() + line.size(), back);
    ASSERT_EQ(error, std::errc()) << line;
    EXPECT_EQ(end, line.data() + line.size()) << line;
    EXPECT_EQ(back, values[k]) << line;
    EXPECT_EQ(std::signbit(back), std::signbit(values[k])) << line;
    ++k;
  }
  EXPECT_EQ(k, values.size());
  EXPECT_EQ(Written([](LineWriter& out) { out.Put(0.1).Put(','); }), "0.1,");
}

TEST(LineWriter, ManyBlocksOfLinesArriveInOrder) {
  constexpr int kLines = 300000;  // several blocks of 1 MiB
  const std::string text = Written([](LineWriter& out) {
    for (int s = 0; s < kLines; ++s) out.Put(s).Put(',').Put(-7LL * s).Put('\n');
  });
  std::string expected;
  for (int s = 0; s < kLines; ++s) {
    expected += std::to_string(s) + "," + std::to_string(-7LL * s) + "\n";
  }
  EXPECT_EQ(text, expected);
}

TEST(LineWriter, AFailedWriteShowsInTheFilesErrorFlag) {
  std::FILE* full = std::fopen("/dev/full", "w");
  if (full == nullptr) GTEST_SKIP() << "skipped: no /dev/full";
  {
    LineWriter out(full);
    for (int s = 0; s < 200000; ++s) out.Put(s).Put('\n');
  }
  std::fflush(full);
  EXPECT_NE(std::ferror(full), 0);
  std::fclose(full);
}

}  // namespace
}  // namespace hush
