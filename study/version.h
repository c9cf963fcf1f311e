// hush's version text, in a unit of its own so that the parsers' fuzzers can
// link it without the rest of the study library.
#pragma once

#include <string>

namespace hush {

// The version of hush and the source commit it was built from, as every
// report.json and `hush --version` give it: "hush 0.1.0 (commit 1a2b3c4d5e6f)".
std::string VersionText();

}  // namespace hush
