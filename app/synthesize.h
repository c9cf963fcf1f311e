// `hush synthesize`: builds the grid game of a world, the baseline and the
// minimum-dependency policy, evaluates both, and writes the output directory.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "app/settings.h"

namespace hush {

struct SynthesizeOptions {
  std::filesystem::path world;
  std::filesystem::path out;
  bool force = false;          // --force: write beside foreign files in out
  SettingOverrides overrides;  // flags that replace the world file's settings
  std::optional<std::filesystem::path> baseline_file;  // CSV policy instead of the baseline
  std::optional<double> min_reach;                     // constrained form: v_full >= this
  std::optional<double> min_reach_fraction;            // ... >= this times the maximum
  int threads = 0;                                     // 0: all cores
};

// Runs the command; returns the process exit code (0, or 1 when no pi_MD was
// found, reported in the output). Throws WorldError / std::invalid_argument
// on bad input, OutputError on a bad `out` (before any computation),
// OutputWriteError on a failed write, SolverError when the baseline LP fails.
int RunSynthesize(const SynthesizeOptions& options);

}  // namespace hush
