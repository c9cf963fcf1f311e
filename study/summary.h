// summary.md of `hush synthesize`: one table row per policy, where pi_MD came
// from, the warnings, and the evaluation settings.
#pragma once

#include <string>

#include "study/report.h"

namespace hush {

std::string SummaryMarkdown(const SynthesisReport& report);

// Under a collision rule that does not count swaps (the paper's same-cell
// rule), a paragraph with v_full of each policy with swaps counted as
// collisions; "" under a rule that counts them.
std::string SwapsCountedNote(const SynthesisReport& report);

}  // namespace hush
