// The command line's overrides of a world file's settings (--seed,
// --iterations, ...), applied in one place for every command.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "sim/world_file.h"

namespace hush {

// Each set field replaces the world file's setting.
struct SettingOverrides {
  std::optional<unsigned long long> seed;            // evaluation.seed (Monte Carlo)
  std::optional<unsigned long long> synthesis_seed;  // synthesis.seed (random CCP starts)
  std::optional<std::string> solver;                 // synthesis.solver: fast | ipopt
  std::optional<std::string> baseline;               // synthesis.baseline: greedy | lp
  std::optional<long long> episodes;                 // evaluation.episodes
  std::optional<int> iterations;                     // synthesis.iterations
  std::optional<std::string> believed_end;           // evaluation.believed_end
  std::optional<int> starts;                         // synthesis.starts
  bool single_start = false;                         // synthesis.multistart = false
};

// Applies `overrides` to `world`. Throws std::invalid_argument naming the
// flag for a value the world file would refuse.
void ApplyOverrides(const SettingOverrides& overrides, WorldSpec& world);

// The world file at `path` with `overrides` applied: the world a study is handed.
WorldSpec LoadWorldWith(const std::filesystem::path& path, const SettingOverrides& overrides);

}  // namespace hush
