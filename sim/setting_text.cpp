#include "sim/setting_text.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace hush {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// A decimal number split into sign, significant digits and a power of ten:
// value = (negative ? -1 : 1) * digits * 10^exponent.
struct Decimal {
  bool negative = false;
  std::string digits;  // no leading zeros; empty for zero
  long long exponent = 0;
};

// Reads [+-]? (d+ (. d*)? | . d+) ([eE] [+-]? d+)? and nothing else.
std::optional<Decimal> SplitDecimal(std::string_view text) {
  Decimal number;
  size_t k = 0;
  if (k < text.size() && (text[k] == '+' || text[k] == '-')) number.negative = text[k++] == '-';
  std::string digits;
  size_t fraction_digits = 0;
  while (k < text.size() && IsDigit(text[k])) digits += text[k++];
  if (k < text.size() && text[k] == '.') {
    for (++k; k < text.size() && IsDigit(text[k]); ++fraction_digits) digits += text[k++];
  }
  if (digits.empty()) return std::nullopt;
  long long exponent = 0;
  if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
    ++k;
    bool negative_exponent = false;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) negative_exponent = text[k++] == '-';
    const size_t first = k;
    // Saturates far beyond any exponent a double or a 64-bit integer has.
    for (; k < text.size() && IsDigit(text[k]); ++k) {
      exponent = std::min<long long>(exponent * 10 + (text[k] - '0'), 1'000'000);
    }
    if (k == first) return std::nullopt;
    if (negative_exponent) exponent = -exponent;
  }
  if (k != text.size()) return std::nullopt;
  const size_t significant = digits.find_first_not_of('0');
  if (significant != std::string::npos) number.digits = digits.substr(significant);
  number.exponent = exponent - static_cast<long long>(fraction_digits);
  return number;
}

// The non-negative integer a decimal denotes, if it is one below 2^64.
std::optional<std::uint64_t> ExactInteger(Decimal number) {
  if (number.digits.empty()) return 0;
  if (number.negative) return std::nullopt;
  std::string& digits = number.digits;
  if (number.exponent < 0) {
    // The digits after the decimal point must all be zeros.
    const size_t fraction = static_cast<size_t>(-number.exponent);
    if (fraction >= digits.size()) return std::nullopt;
    if (digits.find_first_not_of('0', digits.size() - fraction) != std::string::npos) {
      return std::nullopt;
    }
    digits.resize(digits.size() - fraction);
  } else {
    if (digits.size() + static_cast<size_t>(number.exponent) > 20) return std::nullopt;
    digits.append(static_cast<size_t>(number.exponent), '0');
  }
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error != std::errc() || end != digits.data() + digits.size()) return std::nullopt;
  return value;
}

// A limit for a message: integers without a fraction, others as %g.
std::string FormatLimit(double value) {
  char text[64];
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    std::snprintf(text, sizeof text, "%.0f", value);
  } else {
    std::snprintf(text, sizeof text, "%g", value);
  }
  return text;
}

// Length of the UTF-8 sequence a lead byte starts, 0 if it cannot start one.
int SequenceLength(unsigned char lead) {
  if (lead < 0x80) return 1;
  if (lead >= 0xC2 && lead <= 0xDF) return 2;
  if (lead >= 0xE0 && lead <= 0xEF) return 3;
  if (lead >= 0xF0 && lead <= 0xF4) return 4;
  return 0;
}

}  // namespace

std::optional<std::uint64_t> ParseInteger(std::string_view text, std::uint64_t min,
                                          std::uint64_t max, std::string& error) {
  const std::optional<Decimal> number = SplitDecimal(text);
  const std::optional<std::uint64_t> value = number ? ExactInteger(*number) : std::nullopt;
  if (value && *value >= min && *value <= max) return value;
  error = "must be an integer between " + std::to_string(min) + " and " + std::to_string(max) +
          ", not " + Quoted(text);
  return std::nullopt;
}

std::optional<double> ParseReal(std::string_view text, double min, double max, std::string& error) {
  double value = 0.0;
  bool ok = SplitDecimal(text).has_value();
  if (ok) {
    // from_chars takes no leading '+'; the grammar above excludes inf and nan.
    const std::string_view unsigned_text = text.front() == '+' ? text.substr(1) : text;
    const char* last = unsigned_text.data() + unsigned_text.size();
    const auto [end, status] = std::from_chars(unsigned_text.data(), last, value);
    ok = status == std::errc() && end == last && std::isfinite(value);
  }
  if (ok && value >= min && value <= max) return value;
  error = "must be a number between " + FormatLimit(min) + " and " + FormatLimit(max) + ", not " +
          Quoted(text);
  return std::nullopt;
}

std::size_t FindInvalidUtf8(std::string_view text) {
  for (size_t k = 0; k < text.size();) {
    const auto lead = static_cast<unsigned char>(text[k]);
    const int length = SequenceLength(lead);
    if (length == 0 || k + length > text.size()) return k;
    for (int b = 1; b < length; ++b) {
      if ((static_cast<unsigned char>(text[k + b]) & 0xC0) != 0x80) return k;
    }
    if (length >= 3) {
      // Overlong three- and four-byte forms, surrogates, and above U+10FFFF.
      const auto second = static_cast<unsigned char>(text[k + 1]);
      if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second > 0x9F) ||
          (lead == 0xF0 && second < 0x90) || (lead == 0xF4 && second > 0x8F)) {
        return k;
      }
    }
    k += static_cast<size_t>(length);
  }
  return std::string_view::npos;
}

std::size_t FindControlCharacter(std::string_view text, bool allow_tab_and_newline) {
  for (size_t k = 0; k < text.size(); ++k) {
    const auto byte = static_cast<unsigned char>(text[k]);
    if (allow_tab_and_newline && (byte == '\t' || byte == '\n')) continue;
    if (byte < 0x20 || byte == 0x7F) return k;
    // C1 controls U+0080..U+009F are 0xC2 0x80..0x9F in UTF-8.
    if (byte == 0xC2 && k + 1 < text.size() && static_cast<unsigned char>(text[k + 1]) <= 0x9F) {
      return k;
    }
  }
  return std::string_view::npos;
}

std::string CodePointAt(std::string_view text, std::size_t offset) {
  const auto lead = static_cast<unsigned char>(text[offset]);
  const int length = std::max(1, SequenceLength(lead));
  std::uint32_t code = length == 1 ? lead : lead & (0x7F >> length);
  for (int b = 1; b < length && offset + b < text.size(); ++b) {
    code = (code << 6) | (static_cast<unsigned char>(text[offset + b]) & 0x3F);
  }
  char name[16];
  std::snprintf(name, sizeof name, "U+%04X", static_cast<unsigned>(code));
  return name;
}

std::string Quoted(std::string_view text) {
  constexpr size_t kShown = 40;
  size_t cut = std::min(text.size(), kShown);
  while (cut < text.size() && cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) {
    --cut;
  }
  std::string quoted(1, '`');
  quoted.append(text.substr(0, cut));
  if (cut < text.size()) quoted.append("...");
  quoted.push_back('`');
  return quoted;
}

}  // namespace hush
