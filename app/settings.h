// Command-line overrides of a world file's settings, applied in one place for
// every command.
#pragma once

#include <optional>
#include <string>

#include "abstraction/grid_abstraction.h"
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

// The grid abstraction of `world` as the commands build it: slip
// calibrations kept in DefaultCalibrationCache() (calibration_cache.h), their
// progress on stderr unless `quiet`.
GridAbstraction BuildCommandAbstraction(const WorldSpec& world, bool quiet = false);

}  // namespace hush
