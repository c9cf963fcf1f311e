// docs/api.md shows the consumer project of tests/consumer/ (which the
// package test builds against the installed hush) file by file, and lists the
// expectation metrics; these tests keep it so, so the documented example is
// the tested one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "api/hush.h"

namespace {

const std::filesystem::path kSource = HUSH_SOURCE_DIR;

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The code block that follows the line "`NAME`:" in `markdown` (the fence
// with its language on the next line), without its fences; empty when there is none.
std::optional<std::string> CodeBlockNamed(const std::string& markdown, const std::string& name) {
  const std::string label = "\n`" + name + "`:\n```";
  const std::size_t at = markdown.find(label);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t begin = markdown.find('\n', at + label.size());
  if (begin == std::string::npos) return std::nullopt;
  const std::size_t end = markdown.find("\n```\n", begin);
  if (end == std::string::npos) return std::nullopt;
  return markdown.substr(begin + 1, end + 1 - (begin + 1));
}

TEST(Docs, ApiMdShowsEveryFileOfTheConsumerProjectVerbatim) {
  const std::string markdown = ReadFile(kSource / "docs/api.md");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource / "tests/consumer")) {
    const std::string name = "tests/consumer/" + entry.path().filename().string();
    const std::optional<std::string> block = CodeBlockNamed(markdown, name);
    ASSERT_TRUE(block.has_value())
        << "docs/api.md has no code block after a line `" << name << "`:";
    EXPECT_EQ(*block, ReadFile(entry.path())) << "docs/api.md shows " << name << " otherwise";
    ++files;
  }
  EXPECT_GE(files, 2);  // CMakeLists.txt and collision_check.cpp at least
}

TEST(Docs, ApiMdListsEveryExpectationMetric) {
  const std::string markdown = ReadFile(kSource / "docs/api.md");
  for (const hush::MetricInfo& metric : hush::ExpectationMetrics()) {
    EXPECT_NE(markdown.find("| `" + std::string(metric.name) + "` | " + metric.meaning + " |"),
              std::string::npos)
        << "docs/api.md's table of metrics has no row for " << metric.name;
  }
}

TEST(Docs, CodeBlockNamedFindsTheBlockAfterItsLabelOnly) {
  const std::string markdown = "text\n`a.txt`:\n```text\none\ntwo\n```\n\n`b.txt` is not a label\n";
  EXPECT_EQ(CodeBlockNamed(markdown, "a.txt"), "one\ntwo\n");
  EXPECT_EQ(CodeBlockNamed(markdown, "b.txt"), std::nullopt);
  EXPECT_EQ(CodeBlockNamed("\n`a.txt`:\n```text\nunterminated\n", "a.txt"), std::nullopt);
}

}  // namespace
