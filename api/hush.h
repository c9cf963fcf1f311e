// hush's public API for collision-statistics tests: a world file in, the
// statistics of a policy executed in the physics and on the grid out, and
// expectations on them. A user's own GoogleTest needs only this header (see
// tests/api/collision_statistics_test.cpp):
//
//   hush::EvaluationRequest request;
//   request.policy = "min_dependency";
//   request.comm = "none";
//   request.episodes = 2000;
//   const hush::WorldStatistics stats = hush::EvaluateWorld("worlds/paper_two_agent.yaml",
//   request); EXPECT_TRUE(hush::Check(hush::ParseExpectation("success>=0.9"), stats).holds);
//
// `hush evaluate` is this API on the command line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "abstraction/calibration_cache.h"
#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "abstraction/link_model.h"
#include "planning/execution.h"
#include "planning/policy.h"

namespace hush {

// A communication setting: its text as given (or, for the world's own, its
// LinkSpelling) and the typed model (sim/link_model.h lists the spellings:
// full, none, bernoulli:Q, loss:P, los[:RANGE]; `los` alone takes the
// world's communication.range when it is line of sight, else 10 m). On the
// grid, line of sight is between the centres of the agents' cells
// (GridCommunication).
struct CommSetting {
  std::string text;  // as given
  LinkModel link;    // the physics' model; the grid's is derived from it
};

// Throws std::invalid_argument naming the flag, the text and what is wrong.
CommSetting ParseComm(std::string_view text, double default_range = kDefaultLineOfSightRange);

// The world file's communication section as a setting ("full" for grid worlds).
CommSetting WorldComm(const WorldSpec& world);

struct EvaluationRequest {
  // baseline | min_dependency | a policy CSV (as `hush synthesize` writes)
  std::string policy = "min_dependency";
  std::string comm;           // empty: the world's communication section
  long long episodes = 1000;  // physics episodes, and as many on the grid
  // The episodes run are first_episode, ..., first_episode + episodes - 1 (each
  // names its random streams), so one evaluation can be split into ranges run
  // apart, in other processes or on other machines, and joined by Combine.
  long long first_episode = 0;
  std::optional<std::uint64_t> seed;  // empty: the world's evaluation.seed
  int threads = 0;                    // 0: all cores; the figures do not depend on it
  // Calibrate the grid figure's transitions in the physics with this many
  // trials per (cell, action) (CalibrateSlip, seed physics.seed). The policy
  // is still synthesized on the world's own game, which is also what the
  // robots imagine their teammates by.
  std::optional<int> calibrate;
  std::optional<int> max_epochs;  // empty: the world's evaluation.max_steps
  // Where slip calibrations are kept between runs (abstraction/calibration_cache.h,
  // e.g. DefaultCalibrationCache(), as the hush command does); empty: not kept.
  std::filesystem::path calibration_cache;
  // Called as work finishes, from worker threads: the stages "slip
  // calibration of '<robot>'" (rows of (cell, action) done) while a
  // calibration runs, then "physics episodes".
  std::function<void(const std::string& stage, long long done, long long total)> progress;
};

// Everything EvaluateWorld measured, with what it ran on.
struct WorldStatistics {
  std::string world;   // the world's name
  std::string policy;  // baseline | min_dependency | the CSV path
  CommSetting comm;
  long long episodes = 0;
  long long first_episode = 0;
  std::uint64_t seed = 0;
  int max_epochs = 0;
  ClosedLoopStatistics physics;                     // the Box2D closed loop
  std::vector<ClosedLoopEpisode> physics_episodes;  // each episode's, in order
  // The same policy and link on the grid game, a step that swaps two agents
  // counted as a collision (RolloutOptions::swaps_collide), as in the physics.
  SuccessEstimate grid;
  // The game the policy was synthesized on, and the grid figure's (the same
  // unless calibrated).
  std::shared_ptr<const GridAbstraction> planning;
  std::shared_ptr<const GridAbstraction> dynamics;
  Policy joint_policy;
  // The warnings of the policy's synthesis here (pi_MD's; none for a policy
  // given or read from a file).
  std::vector<std::string> synthesis_warnings;
};

// Loads the world, obtains the policy, and runs request.episodes episodes in
// the physics and on the grid. Throws WorldError on a bad world (file:line),
// std::invalid_argument on a bad request (policy file, comm text, numbers),
// SolverError when the policy cannot be synthesized.
WorldStatistics EvaluateWorld(const std::filesystem::path& world, const EvaluationRequest& request);
// The same for a loaded (and possibly edited) world.
WorldStatistics EvaluateWorld(const WorldSpec& world, const EvaluationRequest& request);
// The same with the joint policy given (a policy of the world's grid game,
// e.g. one synthesized earlier and kept in memory, or the Python module's
// tables); request.policy only names it. Throws std::invalid_argument when
// its joint states or actions are not the game's.
WorldStatistics EvaluateWorld(const WorldSpec& world, const EvaluationRequest& request,
                              const Policy& policy);

// The warnings of an evaluation, each with the fix it suggests: the
// synthesis' (WorldStatistics::synthesis_warnings), then the physics'
// (abstraction/physics_warnings.h): physics without disturbances beside a
// grid that plans with slip, contact during swaps in more than 1% of the
// physics episodes, and physics success below the grid's beyond both Wilson
// 95% intervals. Empty when none applies; `hush evaluate` prints them.
std::vector<std::string> EvaluationWarnings(const WorldStatistics& statistics);

// One evaluation from statistics of consecutive episode ranges of it (the
// same world, policy, comm, seed and max_epochs; each part's first_episode
// where the previous one ended), exactly as if run as one: the physics figures
// summarized from the episodes joined in order, the grid counts added. The
// games and the policy are the first part's. Throws std::invalid_argument
// when the parts are empty or do not fit together.
WorldStatistics Combine(std::vector<WorldStatistics> parts);

// An expectation on the statistics: "METRIC OP THRESHOLD", OP one of >= > <= <,
// e.g. "success>=0.9", "collision_rate <= 0.02". Every metric is a fraction
// of the episodes, with its Wilson 95% interval (ExpectationMetrics lists them).
struct Expectation {
  enum class Op { kAtLeast, kAbove, kAtMost, kBelow };
  std::string text;  // as given
  std::string metric;
  Op op = Op::kAtLeast;
  double threshold = 0.0;
};

// Throws std::invalid_argument naming the text, the metric names or the operators.
Expectation ParseExpectation(std::string_view text);

// The metric names ParseExpectation accepts, with what each counts.
struct MetricInfo {
  const char* name;
  const char* meaning;
};
const std::vector<MetricInfo>& ExpectationMetrics();

// A fraction of the episodes with its Wilson 95% interval.
struct Fraction {
  long long count = 0;
  long long episodes = 0;
  double value = 0.0;
  double low = 0.0;
  double high = 0.0;
};

// The figure of `metric` (a name of ExpectationMetrics; std::invalid_argument otherwise).
Fraction FigureOf(const WorldStatistics& statistics, std::string_view metric);

struct ExpectationResult {
  Expectation expectation;
  Fraction figure;
  // Whether the whole 95% interval lies on the expected side: a lower bound
  // (>=, >) holds when the interval's low end meets it, an upper bound
  // (<=, <) when its high end does. Too few episodes to tell is a failure.
  bool holds = false;
};

ExpectationResult Check(const Expectation& expectation, const WorldStatistics& statistics);

// "success >= 0.9: 0.9570 [0.9472, 0.9651] of 2000 episodes: holds"
std::string Describe(const ExpectationResult& result);

}  // namespace hush
