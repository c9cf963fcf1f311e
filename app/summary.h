// summary.md of `hush synthesize`: one table row per policy, where pi_MD came
// from, the warnings, and the evaluation settings.
#pragma once

#include <string>

#include "app/report.h"

namespace hush {

std::string SummaryMarkdown(const SynthesisReport& report);

}  // namespace hush
