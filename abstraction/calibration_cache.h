// Slip calibrations kept between runs, so that the second run of a world
// pays nothing for its calibration. A calibration is named by its key: the
// text of everything CalibrateSlip reads (the robot's body, the terrain, the
// physics' rate, iterations and disturbances, the cells and their classes,
// the trials, seed, epoch and grid slip) and hush's version, so an edit that
// changes any of them, or another hush, calibrates anew.
//
// The cache is one directory that hush owns: it writes only files named
// calibration-<16 hex digits of Fnv1aHex(key)>.txt there, each holding its
// full key (a file whose key differs is not used), and never deletes or
// replaces one: a file is written as a temporary file beside it and linked
// into its name only when that name is free, so a reader sees a whole file
// or none, and concurrent runs of one world all succeed. A file that cannot
// be read or written costs a log line and a calibration, never the run.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "abstraction/slip_calibration.h"

namespace hush {

// The cache directory: $HUSH_CACHE_DIR when set (the value `off`: no
// cache), else $XDG_CACHE_HOME/hush when XDG_CACHE_HOME is an absolute
// path, else $HOME/.cache/hush; std::nullopt when there is none.
std::optional<std::filesystem::path> DefaultCalibrationCache();

// The key of CalibrateSlip(physics, robot, grid, map, options) with this
// hush's version and source commit (threads and progress left out: they do
// not change the result). Throws std::invalid_argument for a bad robot index.
std::string CalibrationKey(const PhysicsSpec& physics, int robot, const CellGrid& grid,
                           const GridMap& map, const CalibrationOptions& options);

// CalibrateSlip(physics, robot, grid, map, options) read from `directory`
// when a file there has its key, else computed and stored there (the
// directory is created when missing). An empty `directory` only computes.
// Throws what CalibrateSlip throws.
SlipCalibration CachedCalibrateSlip(const std::filesystem::path& directory,
                                    const PhysicsSpec& physics, int robot, const CellGrid& grid,
                                    const GridMap& map, const CalibrationOptions& options);

}  // namespace hush
