// `hush synthesize`: builds the grid game of a world, the baseline and the
// minimum-dependency policy, evaluates both, and writes the output directory.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace hush {

struct SynthesizeOptions {
  std::filesystem::path world;
  std::filesystem::path out;
  bool force = false;                          // --force: write beside foreign files in out
  std::optional<unsigned long long> seed;      // overrides evaluation.seed
  std::optional<std::string> solver;           // fast | ipopt
  std::optional<std::string> baseline;         // greedy | lp
  std::optional<std::filesystem::path> baseline_file;  // CSV policy instead
  std::optional<long long> episodes;           // overrides evaluation.episodes
  std::optional<int> iterations;               // overrides synthesis.iterations
  std::optional<std::string> believed_end;     // uniform | stay | resample
  std::optional<int> starts;                   // random CCP starts (overrides synthesis.starts)
  bool single_start = false;                   // the paper's single entropy start only
  std::optional<double> min_reach;             // constrained form: v_full >= this
  std::optional<double> min_reach_fraction;    // ... >= this times the maximum
  int threads = 0;                             // 0: all cores
};

// Runs the command; returns the process exit code (0, or 1 on a solver failure
// reported in the output). Throws WorldError / std::runtime_error on bad input,
// OutputError on a bad `out` (before any computation) or a failed write.
int RunSynthesize(const SynthesizeOptions& options);

}  // namespace hush
