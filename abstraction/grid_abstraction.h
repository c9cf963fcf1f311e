// The bridge from a world file to the grid Markov game, for grid and
// continuous worlds alike: the cells and their terrain, the agents' start and
// goal cells, the local transitions (the paper's slip, or calibrated in the
// physics), the collision rule, and the semantic checks a world must pass
// (starts and goals on free cells, each goal reachable, the joint target
// reachable, the game small enough). It also keeps the world's continuous
// form, which the physics closed loop runs.
//
// A grid world's cells are its layout; its continuous form is
// ExpandGridShorthand's, whose coverage classification gives back the layout.
// A continuous world's cells are ClassifyCells of its terrain at the
// abstraction's coverage threshold; each robot's start cell holds its centre,
// its goal cell the centre of its goal region.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "abstraction/cell_grid.h"
#include "abstraction/slip_calibration.h"
#include "planning/gridworld.h"
#include "planning/markov_game.h"
#include "planning/memory_estimate.h"
#include "planning/reach_avoid.h"
#include "sim/world_file.h"

namespace hush {

// The synthesis' memory as estimated before the game is built.
struct SynthesisMemory {
  double estimate = 0.0;  // bytes at the peak (EstimatePeakBytes, an upper-ish bound)
  double limit = 0.0;     // bytes the world was allowed
};

struct GridAbstraction {
  GridMap map;
  std::vector<GridAgent> agents;
  CollisionModel collision;  // the rule and, for the geometric rules, the geometry
  MarkovGame game;
  ReachAvoidAnalysis analysis;
  ContinuousSpec physics;  // ContinuousForm(world): what the closed loop runs
  CellGrid cells;          // the cells of `map` in metres
  // Per cell, the fractions of its area under mountains and under water
  // (ClassifyCells); a grid world's are 0 or 1 from its layout.
  std::vector<double> mountain_coverage;
  std::vector<double> water_coverage;
  // With calibrated slip: per robot, its calibration (robots of the same
  // radius, density and limits share one run). Empty with a given slip.
  std::vector<SlipCalibration> calibration;
  // Slip probability of the paper's model when given (NaN when calibrated).
  double slip = 0.0;
  SynthesisMemory memory;
};

struct GridAbstractionOptions {
  // Bytes the synthesis may use: a world whose estimate (EstimateSynthesisBytes)
  // is larger is refused before its game is built. 0: DefaultMemoryLimit().
  double memory_limit = 0.0;
  // Calibrate the local transitions in the physics with these trials, also
  // for a grid world or a world with a given slip (a continuous world's
  // `abstraction.calibrate` asks for it too: samples as trials, its seed).
  // The epoch of the trials is the closed loop's (physics.epoch, else
  // DecisionEpoch over all robots) and their grid slip PhysicsGridSlip's,
  // whatever these options say.
  std::optional<CalibrationOptions> calibrate;
  int threads = 0;  // calibration threads, 0: all; the result does not depend on it
  // Where calibrations are kept between runs (calibration_cache.h, e.g.
  // DefaultCalibrationCache()); empty: every calibration runs.
  std::filesystem::path calibration_cache;
  // Progress of each calibration run: its stage ("slip calibration of
  // 'robot1'"), the (cell, action) rows done and their total, from worker
  // threads (thread-safe); not called for a calibration read from the cache.
  std::function<void(const std::string& stage, long long done, long long total)> progress;
};

// The peak memory of the synthesis on the world's grid game, in bytes
// (EstimatePeakBytes of planning/memory_estimate.h, with the transient joint
// states bounded by the ways to place the agents on distinct free cells and
// the multi-start settings of the world; starts run on `threads` threads,
// 0: all hardware threads, as the commands' default). For a continuous
// world, the cells are classified first.
double EstimateSynthesisBytes(const WorldSpec& world, int threads = 0);

// BuildGridAbstraction's checks that need neither a slip calibration nor the
// game: the agent count, the cells, each robot's start and goal (on free
// cells, distinct, the goal reachable from the start) and the game's size.
// Cheap, for planning many runs before any starts (a sweep). Throws as
// BuildGridAbstraction does; returns the game's dimensions.
GameDimensions CheckGridWorld(const WorldSpec& world, const GridAbstractionOptions& options = {});

// Throws WorldError naming the world file and line (and column, in the
// continuous sections) of what is inconsistent, and of a game too large for
// the memory limit or for 32-bit indices.
GridAbstraction BuildGridAbstraction(const WorldSpec& world,
                                     const GridAbstractionOptions& options = {});

// The planning rule of a world's abstraction collision setting.
CollisionRule ToCollisionRule(AbstractionCollisionSetting setting);

}  // namespace hush
