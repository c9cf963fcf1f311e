// WorldSpec: the plain description of a world, parsed from a YAML world file
// (docs/world-format.md): either a grid (`grid:`, a text layout) or continuous
// geometry (`bounds:`, `terrain:`, `robots:` with `physics:`, `abstraction:`,
// `communication:`), with the synthesis and evaluation settings. A grid world
// also has a continuous form (ExpandGridShorthand).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/geometry.h"
#include "sim/input_error.h"
#include "sim/link_model.h"
#include "sim/physics_world.h"
#include "sim/setting_names.h"

namespace hush {

// terrain[].kind as world files spell it (the parser's, and the Python
// module's terrain items).
inline constexpr std::array<SettingName<TerrainKind>, 2> kTerrainKindNames{
    {{"mountain", TerrainKind::kMountain}, {"water", TerrainKind::kWater}}};

struct GridAgentSpec {
  int start_row = -1, start_col = -1;
  int goal_row = -1, goal_col = -1;
  int start_line = 0;  // world-file lines, for messages
  int goal_line = 0;
};

struct GridSpec {
  int rows = 0;
  int cols = 0;
  std::vector<char> terrain;  // row major: '.' free, 'M' mountain, 'W' water
  std::vector<GridAgentSpec> agents;
  double slip = 0.05;  // probability of slipping to another valid move
  CollisionSetting collision = CollisionSetting::kSameCell;
  int line = 0;         // line of `grid:`
  int layout_line = 0;  // line of the first layout row
};

struct SynthesisSpec {
  double reach_weight = 1.0;         // weight of v_full
  double length_weight = 0.01;       // delta
  double correlation_weight = 0.4;   // beta
  int iterations = 100;              // CCP iterations
  std::optional<double> max_length;  // optional cap on l in every CCP subproblem
  double initial_length_weight = 0.1;
  double initial_entropy_weight = 0.1;
  double initial_max_length = 20.0;
  BaselineSetting baseline = BaselineSetting::kGreedy;
  SolverSetting solver = SolverSetting::kFast;
  bool multistart = true;       // run the CCP from several starts, keep the best
  int starts = 2;               // random starts besides entropy, reach and baseline
  unsigned long long seed = 1;  // seed of the random starts (not of the Monte Carlo)
};

struct EvaluationSpec {
  long long episodes = 10000;
  int max_steps = 200;
  unsigned long long seed = 1;
  std::vector<double> q = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  double loss_probability = 0.1;  // p of Theorem 2 (geometric loss)
  BelievedEndSetting believed_end = BelievedEndSetting::kResample;
};

// Where an item of a world file is, for messages of later checks.
struct SourceMark {
  int line = 0;
  int column = 0;  // 1-based
};

// Slip probability estimated from physics rollouts instead of given.
struct CalibrationSetting {
  int samples = 1000;           // rollouts per estimate
  unsigned long long seed = 1;  // seed of those rollouts
};

// How the continuous world is cut into the grid game. The parser resolves
// `cell_size` or `rows`/`cols` into all four of rows, cols and the cell's
// width and height (m); the cells tile the bounds exactly.
struct AbstractionSpec {
  int rows = 0;
  int cols = 0;
  Vec2 cell{1.0, 1.0};              // m, width (x) and height (y) of a cell
  double coverage_threshold = 0.5;  // a cell whose area is covered more than this is terrain
  // Continuous worlds default to the rule that punishes what the physics
  // punishes; the grid shorthand keeps its grid's rule.
  AbstractionCollisionSetting collision = AbstractionCollisionSetting::kSameCellOrSwap;
  double slip = 0.05;  // given slip probability, when not calibrated
  // Set: the transitions are measured in the physics instead (only when the
  // world file asks, see docs/world-format.md for why it is not the default).
  std::optional<CalibrationSetting> calibrate;
};

// The parameters of communication.model when the file names the model
// without them.
inline constexpr double kDefaultWorldBernoulliQ = 0.5;  // bernoulli: q
inline constexpr double kDefaultWorldLossP = 0.1;       // loss: p

// A continuous world: the PhysicsSpec plus what the abstraction and the
// closed loop need. goals[i], robot_marks[i] belong to physics.robots[i].
struct ContinuousSpec {
  PhysicsSpec physics;
  std::vector<Shape> goals;  // each a Box or a Circle, m
  // s, length of a decision epoch; 0 (not given): the time the slowest robot
  // needs for a move of one cell and its slip (abstraction's DecisionEpoch)
  double epoch = 0.0;
  unsigned long long seed = 1;  // seed of the physics disturbances and calibration rollouts
  // Whether the world gives the physics a slip of its own (the file writes
  // physics.disturbances.slip_probability). Otherwise a given grid slip is
  // the physics' slip too (abstraction's PhysicsGridSlip).
  bool own_slip = false;
  AbstractionSpec abstraction;
  LinkModel communication;              // the world's own link (default full)
  std::vector<SourceMark> robot_marks;  // where each robot is written; zeros when expanded
  int line = 0;                         // line of `robots:` (0 when expanded from a grid)
};

struct WorldSpec {
  std::filesystem::path source;
  std::string name;
  std::string description;
  GridSpec grid;  // rows == 0 when the world is continuous only
  std::optional<ContinuousSpec> continuous;
  SynthesisSpec synthesis;
  EvaluationSpec evaluation;
};

// Radius (m) of the robots of a grid world's continuous form.
inline constexpr double kGridRobotRadius = 0.25;
// physics.min_separation (m) of a continuous world when not given.
inline constexpr double kDefaultMinSeparation = 0.05;

// The continuous form of a grid: bounds [0, cols] x [0, rows] (1 m cells,
// row 0 at the top, i.e. at y in [rows - 1, rows]); each `M` or `W` cell a
// cell-sized Box of that kind; robot k ("robot<k>", radius kGridRobotRadius,
// default MotionLimits) at the centre of its start cell with its goal cell
// as a Box goal; the abstraction 1 m cells with the grid's slip and
// collision rule (a given slip without a slip of the physics' own, so the
// physics slips as the grid says); the other settings their defaults.
ContinuousSpec ExpandGridShorthand(const GridSpec& grid);
// The abstraction's collision setting of a grid world's `grid.collision`.
AbstractionCollisionSetting ToAbstractionCollision(CollisionSetting grid);
// world.continuous when given, else ExpandGridShorthand(world.grid).
ContinuousSpec ContinuousForm(const WorldSpec& world);

// Parses a world file. Throws WorldError (file, line, what is wrong) on a
// missing or unreadable file, YAML syntax, unknown or duplicate keys, wrong
// types, values out of range, text that is not UTF-8 or has control
// characters, YAML aliases or tags, or more than one YAML document. No other
// exception escapes (but std::bad_alloc).
WorldSpec LoadWorld(const std::filesystem::path& path);

// The same from the text of a world file; `name` is the file named in errors
// and WorldSpec::source.
WorldSpec ParseWorld(std::string_view text, const std::filesystem::path& name);

}  // namespace hush
