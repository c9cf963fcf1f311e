// What every study shares: its progress reports and the grid abstraction
// it builds.
#pragma once

#include <functional>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "sim/world_file.h"

namespace hush {

// Progress of long work in stages: `done` of `total` units of `stage`
// ("slip calibration of 'robot1'", "physics episodes", "sweep jobs") are
// finished. Called from worker threads: it must be thread-safe. The command
// line draws it on stderr (app/progress.h); empty: not reported.
using StageProgress =
    std::function<void(const std::string& stage, long long done, long long total)>;

// The grid abstraction of `world` as the studies build it: slip calibrations
// kept in DefaultCalibrationCache() (calibration_cache.h), their progress
// reported to `progress`.
GridAbstraction BuildStudyAbstraction(const WorldSpec& world, const StageProgress& progress = {});

}  // namespace hush
