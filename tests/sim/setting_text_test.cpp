#include "sim/setting_text.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

namespace hush {
namespace {

constexpr std::uint64_t kMax = std::numeric_limits<std::uint64_t>::max();

// The integer ParseInteger reads from `text` in [0, 2^64 - 1], or -1.
double IntegerOf(const std::string& text) {
  std::string error;
  const auto value = ParseInteger(text, 0, kMax, error);
  return value ? static_cast<double>(*value) : -1.0;
}

TEST(SettingText, IntegersAreExactDecimals) {
  EXPECT_EQ(IntegerOf("0"), 0);
  EXPECT_EQ(IntegerOf("-0"), 0);
  EXPECT_EQ(IntegerOf("+42"), 42);
  EXPECT_EQ(IntegerOf("007"), 7);
  EXPECT_EQ(IntegerOf("1e3"), 1000);
  EXPECT_EQ(IntegerOf("1E3"), 1000);
  EXPECT_EQ(IntegerOf("2.50e1"), 25);
  EXPECT_EQ(IntegerOf("10e-1"), 1);
  EXPECT_EQ(IntegerOf("100.000"), 100);
  EXPECT_EQ(IntegerOf("0.0e99999999"), 0);
  for (const char* bad : {"", " 1", "1 ", "1.5", "1e-1", "0.5e0", "-1", "1e20", "0x10", "1_000",
                          ".", "e5", "1e", "1e+", "inf", ".nan", "+-1", "1..0", "\xD9\xA1"}) {
    EXPECT_EQ(IntegerOf(bad), -1) << bad;
  }
  std::string error;
  EXPECT_EQ(ParseInteger("18446744073709551615", 0, kMax, error), kMax);
  EXPECT_FALSE(ParseInteger("18446744073709551616", 0, kMax, error));
  EXPECT_FALSE(ParseInteger("1.8446744073709551616e19", 0, kMax, error));
  EXPECT_EQ(ParseInteger("1.8446744073709551615e19", 0, kMax, error), kMax);
  EXPECT_FALSE(ParseInteger("4", 5, 10, error));
  EXPECT_EQ(error, "must be an integer between 5 and 10, not `4`");
  EXPECT_FALSE(ParseInteger(std::string(60, '9'), 0, 10, error));
  EXPECT_EQ(error, "must be an integer between 0 and 10, not `" + std::string(40, '9') + "...`");
}

TEST(SettingText, RealsAreFiniteDecimals) {
  std::string error;
  EXPECT_EQ(ParseReal("0.5", 0, 1, error), 0.5);
  EXPECT_EQ(ParseReal("+.5", 0, 1, error), 0.5);
  EXPECT_EQ(ParseReal("5.", 0, 10, error), 5.0);
  EXPECT_EQ(ParseReal("-2.5e-1", -1, 1, error), -0.25);
  EXPECT_EQ(ParseReal("1", 1, 1, error), 1.0);
  for (const char* bad :
       {"nan", ".nan", "inf", "-.inf", "1e400", "1e-400", "0x1p3", "1,5", " 1", "", "1f", "--1"}) {
    EXPECT_FALSE(ParseReal(bad, -1e308, 1e308, error)) << bad;
  }
  EXPECT_FALSE(ParseReal("1.0000001", 0, 1, error));
  EXPECT_EQ(error, "must be a number between 0 and 1, not `1.0000001`");
  EXPECT_FALSE(ParseReal("0", 1e-6, 1e6, error));
  EXPECT_EQ(error, "must be a number between 1e-06 and 1000000, not `0`");
}

TEST(SettingText, Utf8AndControlCharacters) {
  constexpr auto npos = std::string_view::npos;
  EXPECT_EQ(FindInvalidUtf8("plain caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"), npos);
  EXPECT_EQ(FindInvalidUtf8("\xF4\x8F\xBF\xBF"), npos);  // U+10FFFF
  EXPECT_EQ(FindInvalidUtf8("ab\xC0\x80"), 2u);          // overlong NUL
  EXPECT_EQ(FindInvalidUtf8("\xE0\x80\xAF"), 0u);        // overlong '/'
  EXPECT_EQ(FindInvalidUtf8("\xED\xA0\x80"), 0u);        // surrogate U+D800
  EXPECT_EQ(FindInvalidUtf8("\xF4\x90\x80\x80"), 0u);    // above U+10FFFF
  EXPECT_EQ(FindInvalidUtf8("x\xE2\x82"), 1u);           // cut short
  EXPECT_EQ(FindInvalidUtf8("\x80"), 0u);                // lone continuation
  EXPECT_EQ(FindInvalidUtf8("\xFF"), 0u);

  EXPECT_EQ(FindControlCharacter("a\tb\nc", true), npos);
  EXPECT_EQ(FindControlCharacter("a\tb", false), 1u);
  EXPECT_EQ(FindControlCharacter("ab\x7F", true), 2u);
  EXPECT_EQ(FindControlCharacter("\xC3\xA9\xC2\x85", true), 2u);  // U+0085 after U+00E9
  EXPECT_EQ(FindControlCharacter("\xC2\xA0", true), npos);        // no-break space is text
  EXPECT_EQ(CodePointAt("\xC3\xA9\xC2\x85", 2), "U+0085");
  EXPECT_EQ(CodePointAt("\x01", 0), "U+0001");
  EXPECT_EQ(CodePointAt("\xF0\x9F\x98\x80", 0), "U+1F600");
  // Quoting cuts long text at a character boundary.
  EXPECT_EQ(Quoted(std::string(39, 'a') + "\xC3\xA9" + "b"), "`" + std::string(39, 'a') + "...`");
}

}  // namespace
}  // namespace hush
