// Settings as text: the numbers and names of a world file and of the command
// line, read by one set of rules so that both refuse the same values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace hush {

// An integer setting in [min, max]. Accepts decimal digits with an optional
// sign, and decimal fraction or exponent forms that denote an exact integer
// ("1e3", "2.50e1"); refuses everything else ("1.5", "0x10", "inf", " 7").
// Returns nullopt with `error` set to "must be an integer between MIN and MAX,
// not `TEXT`" when the text is not such an integer or is out of range.
std::optional<std::uint64_t> ParseInteger(std::string_view text, std::uint64_t min,
                                          std::uint64_t max, std::string& error);

// A real setting in [min, max]: decimal digits with an optional sign, fraction
// and exponent. NaN and infinity are refused, and so are values that overflow
// or underflow a double. Returns nullopt with `error` set to "must be a number
// between MIN and MAX, not `TEXT`" otherwise.
std::optional<double> ParseReal(std::string_view text, double min, double max, std::string& error);

// Byte offset of the first byte of `text` that is not part of well-formed
// UTF-8 (overlong forms, surrogates and code points above U+10FFFF are not),
// or npos.
std::size_t FindInvalidUtf8(std::string_view text);

// Byte offset of the first control character of UTF-8 `text`: C0 (tab and
// line feed only when `allow_tab_and_newline`), DEL, or C1 (two bytes in
// UTF-8); npos if none.
std::size_t FindControlCharacter(std::string_view text, bool allow_tab_and_newline);

// The code point at byte `offset` of UTF-8 `text`, as "U+XXXX".
std::string CodePointAt(std::string_view text, std::size_t offset);

// `text` for an error message: in backticks, cut at 40 bytes (at a character
// boundary) with "..." after it.
std::string Quoted(std::string_view text);

}  // namespace hush
