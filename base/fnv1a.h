// FNV-1a, 64 bits: a short stable name for some bytes (cache and job keys).
// Not a cryptographic hash: whoever keys by it keeps the full key to compare.
#pragma once

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace hush {

// The FNV-1a 64-bit hash of `bytes` as 16 lower-case hex digits.
inline std::string Fnv1aHex(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, hash);
  return text;
}

}  // namespace hush
