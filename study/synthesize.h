// `hush synthesize`: builds the grid game of a world, the baseline and the
// minimum-dependency policy, evaluates both, and writes the output directory.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "study/output_directory.h"
#include "study/report.h"
#include "study/settings.h"
#include "study/status.h"

namespace hush {

struct SynthesizeOptions {
  std::filesystem::path out;
  bool force = false;  // write beside files hush did not write in out
  bool wait = false;   // wait for another process writing out instead of refusing
  std::optional<std::filesystem::path> baseline_file;  // CSV policy instead of the baseline
  std::optional<double> min_reach;                     // constrained form: v_full >= this
  std::optional<double> min_reach_fraction;            // ... >= this times the maximum
  int threads = 0;                                     // 0: all cores
  // Progress of the CCP (stage "pi_MD CCP", in CCP iterations over all
  // starts; the initial guess counts 20), from worker threads; empty: none.
  StageProgress progress;
};

// Throws std::invalid_argument on options that cannot go together on
// `world` (checked before any computation).
void CheckSynthesisOptions(const WorldSpec& world, const SynthesizeOptions& options);

// The synthesis of `problem` (the world's grid game) and both policies' grid
// figures, as the command computes them; pi_MD as a sparse policy in
// `min_dependency` when found. Throws SolverError when the baseline fails.
SynthesisReport SynthesizeAndEvaluate(const WorldSpec& world, const GridAbstraction& problem,
                                      const SynthesizeOptions& options, Policy& min_dependency);

// policy_baseline.csv, policy_min_dependency.csv (when found) and the PRISM
// chains of both into `output`.
void WritePolicyFiles(const OutputDirectory& output, const SynthesisReport& report,
                      const Policy& min_dependency);

// Synthesizes and writes `out`: report.json, timings.json, summary.md and
// the policy files. kFailed when no pi_MD was found (reported in the
// output). Throws WorldError / std::invalid_argument on bad input,
// OutputError on a bad `out` (before any computation), OutputWriteError on a
// failed write, SolverError when the baseline LP fails.
Status RunSynthesize(const WorldSpec& world, const SynthesizeOptions& options);

}  // namespace hush
