// The physics closed loop: episodes of a joint policy executed by robots in
// Box2D. Each robot is its own agent running the shared policy; the decision
// at each epoch is planning's ImaginaryPlay::Step (Algorithms 1 and 2), the
// motion is sim's waypoint controllers and RunEpoch.
//
// One decision epoch:
//  1. every robot observes its cell from its pose (ObservedCell);
//  2. success when the observed joint state is in the game's target set (all
//     robots in their goal cells at once, judged at epoch boundaries; with
//     MakeGridGame also not a collision under the game's rule);
//     stuck when it has not changed for `stuck_epochs` epochs in a row;
//     timeout after `max_epochs` epochs;
//  3. the episode's CommChannel (link_model.h) gives every pair's link; the
//     team's link is up when all pairs are;
//  4. ImaginaryPlay::Step gives every robot's local action: the agreed joint
//     action with the link up, each robot's own imagined one otherwise;
//  5. each robot's waypoint is the centre of a cell drawn from the row
//     (cell, action) of MakeGridMdp(map, grid_slip) with the robot's own
//     stream (DrawTargetCell, physics_slip.h): with grid_slip 0 its action's
//     destination (stay: its current cell), an invalid action (off the map or
//     into a mountain) executed as a valid one drawn uniformly, the meaning
//     MakeGridMdp and CalibrateSlip give it; with the grid's slip, also the
//     slip the grid says (another valid destination, uniformly);
//  6. RunEpoch steps the physics for one epoch (disturbances on).
// The grid's avoid set does not end an episode: the physics does. (A robot
// observed in a cell classified as water, its centre still dry, goes on; the
// policy acts uniformly at such absorbing joint states.)
// Failure when the epoch brought physics events (PhysicsWorld): robot
// contact, water entry, or separation below the minimum distance. An epoch
// with several counts as the most severe, contact before water before
// separation, since a head-on approach passes below min_separation just
// before the discs touch.
//
// Random streams of episode e with N robots, under the options' seed: the
// team (link draws and the agreed joint action) RandomStream::For(seed,
// e (2N + 1)); robot i's decisions (imagined actions, waypoint draws)
// For(seed, e (2N + 1) + 1 + i); robot i's disturbances For(seed, e (2N + 1)
// + 1 + N + i). Episodes are independent, so results do not depend on the
// thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "abstraction/cell_grid.h"
#include "abstraction/link_model.h"
#include "abstraction/physics_slip.h"
#include "planning/gridworld.h"
#include "planning/imaginary_play.h"
#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/samplers.h"
#include "sim/episode_record.h"
#include "sim/line_of_sight.h"
#include "sim/physics_world.h"
#include "sim/waypoint_controller.h"

namespace hush {

struct ClosedLoopOptions {
  long long episodes = 1000;    // episodes of an Estimate
  long long first_episode = 0;  // an Estimate runs episodes first_episode, ..., + episodes - 1
  int max_epochs = 200;         // decision epochs before an episode is a timeout
  int stuck_epochs = 20;        // unchanged joint cell state for this many epochs: stuck (0: off)
  double epoch_duration = 0.0;  // s per decision epoch; 0: DecisionEpoch(grid, physics)
  std::uint64_t seed = 1;       // names the episodes' random streams (header comment)
  int threads = 0;              // 0: all hardware threads; results do not depend on it
  BelievedEnd believed_end = BelievedEnd::kResample;  // see planning/imaginary_play.h
  int frame_every = 1;  // recording: a pose frame every k-th physics step
};

enum class ClosedLoopOutcome : std::uint8_t {
  kSuccess,
  kContact,     // robot discs touched
  kSeparation,  // a surface gap fell below the world's min_separation
  kWater,       // a robot's centre entered water
  kStuck,       // no change of the joint cell state for stuck_epochs epochs
  kTimeout,     // max_epochs epochs without an end
};
const char* ToString(ClosedLoopOutcome outcome);

struct ClosedLoopEpisode {
  ClosedLoopOutcome outcome = ClosedLoopOutcome::kTimeout;
  int epochs = 0;       // decision epochs run
  double time = 0.0;    // s of physics
  int contacts = 0;     // robot contact events
  int separations = 0;  // separation events
  // Smallest surface gap of any pair during the episode (m; +infinity with one robot).
  double closest_gap = std::numeric_limits<double>::infinity();
  // A contact failure in an epoch whose grid step swapped the touching pair
  // (each robot's destination was the other's cell): the grid's state-based
  // collision rules do not see it.
  bool swap_contact = false;

  bool operator==(const ClosedLoopEpisode&) const = default;
};

// Summary of a per-episode quantity.
struct Distribution {
  double mean = 0.0;
  double min = 0.0;
  double q05 = 0.0;  // quantiles, linear interpolation between order statistics
  double q25 = 0.0;
  double median = 0.0;
  double q75 = 0.0;
  double q95 = 0.0;
  double max = 0.0;

  bool operator==(const Distribution&) const = default;
};

struct ClosedLoopStatistics {
  long long episodes = 0;
  long long successes = 0;
  double rate = 0.0;    // successes / episodes
  double ci_low = 0.0;  // Wilson 95% interval (planning's WilsonInterval)
  double ci_high = 0.0;
  // Episodes by the cause that ended them.
  long long contact = 0;
  long long separation = 0;
  long long water = 0;
  long long stuck = 0;
  long long timeout = 0;
  long long swap_contacts = 0;           // contact failures during a grid swap (ClosedLoopEpisode)
  double contacts_per_episode = 0.0;     // robot contact events
  double separations_per_episode = 0.0;  // min-distance violations
  Distribution closest_gap;              // m, per episode (+infinity with one robot)
  double mean_time_to_goal = 0.0;        // s, over successes (0 without any)
  double mean_epochs_to_goal = 0.0;      // epochs, over successes

  bool operator==(const ClosedLoopStatistics&) const = default;
};

class ClosedLoopEpisodeRun;

class ClosedLoop {
 public:
  // The game's agents are the robots of `physics`, in order; its local states
  // are the cells of `grid` (map: their classification) and its local actions
  // the grid actions. Keeps references: all arguments must outlive it. Throws
  // std::invalid_argument when the physics is invalid (PhysicsWorld), the
  // sizes disagree, there are more than ImaginaryPlay::kMaxAgents robots, or a
  // robot's start cell is not its agent's initial state in the game, or
  // grid_slip is outside [0, 1). `grid_slip` is the slip the physics applies
  // through the waypoints (step 5; PhysicsGridSlip of the world, 0: none).
  ClosedLoop(const PhysicsSpec& physics, const CellGrid& grid, const GridMap& map,
             const MarkovGame& game, const ReachAvoidAnalysis& analysis, const Policy& policy,
             double grid_slip);

  // One episode, numbered `episode` (it names the random streams). Records
  // into `record` when given: frames every options.frame_every steps, one
  // EpochEntry per decision epoch (believed teammate positions: centres of
  // the believed cells), and the events.
  ClosedLoopEpisode RunEpisode(const LinkModel& link, const ClosedLoopOptions& options,
                               std::uint64_t episode, EpisodeRecord* record = nullptr) const;

  // options.episodes episodes options.first_episode, ... + 1, ..., in
  // parallel, in that order. `progress`, when set, is called after every
  // episode with the count done so far, from the worker threads (it must be
  // thread-safe). Episodes are numbered globally, so consecutive ranges run
  // apart (other threads, processes or machines) and joined give the
  // episodes of one range.
  std::vector<ClosedLoopEpisode> RunEpisodes(
      const LinkModel& link, const ClosedLoopOptions& options,
      const std::function<void(long long done)>& progress = {}) const;
  // Summarize(RunEpisodes(link, options, progress)).
  ClosedLoopStatistics Estimate(const LinkModel& link, const ClosedLoopOptions& options,
                                const std::function<void(long long done)>& progress = {}) const;

 private:
  friend class ClosedLoopEpisodeRun;

  const PhysicsSpec& physics_;
  const CellGrid& grid_;
  const GridMap& map_;
  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  JointPolicySampler policy_;
  LocalTransitionSampler transitions_;
  LocalMdp targets_;  // MakeGridMdp(map, grid_slip): the waypoints' cells
};

// One episode of a ClosedLoop, epoch by epoch (the steps of the header
// comment). ClosedLoop::RunEpisode is the loop
//   ClosedLoopEpisodeRun run(loop, link, options, episode, record);
//   while (!run.Observe()) {
//     run.Decide();
//     run.Move();
//   }
//   return run.Result();
// A driver that chooses the robots' moves itself (the Python environment,
// python/env.cpp) calls ExchangeLinks and SetActions instead of Decide, or
// MoveAtVelocities instead of Move; the streams, links, physics and
// outcomes are the same.
class ClosedLoopEpisodeRun {
 public:
  // Episode `episode` of `loop` (it names the random streams), recorded
  // into `record` when given (see ClosedLoop::RunEpisode). Keeps references:
  // all arguments must outlive it. Throws std::invalid_argument on bad options.
  ClosedLoopEpisodeRun(const ClosedLoop& loop, const LinkModel& link,
                       const ClosedLoopOptions& options, std::uint64_t episode,
                       EpisodeRecord* record = nullptr);
  ~ClosedLoopEpisodeRun();
  ClosedLoopEpisodeRun(const ClosedLoopEpisodeRun&) = delete;
  ClosedLoopEpisodeRun& operator=(const ClosedLoopEpisodeRun&) = delete;

  // Steps 1-2 at the start of epoch epoch(): observes every robot's cell;
  // true when the episode is over (success, stuck or timeout here, or the
  // last epoch's failure), and then stays so.
  bool Observe();
  // Steps 3-4: ExchangeLinks, then ImaginaryPlay's local action of every robot.
  void Decide();
  // Step 3: every pair's link at this epoch (from the episode's channel);
  // returns the team's.
  bool ExchangeLinks();
  // Step 4 from outside, after ExchangeLinks: robot i takes grid action
  // actions[i] (0..kNumGridActions - 1, else std::invalid_argument).
  void SetActions(std::span<const int> actions);
  // Steps 5-6: the waypoints of the actions, one epoch of physics, and the
  // failure it brought, if any.
  void Move();
  // Step 6 with robot i holding velocities[i] (m/s, clipped to its limits;
  // WaypointController::HoldVelocity) for the epoch instead of a waypoint.
  void MoveAtVelocities(std::span<const Vec2> velocities);

  bool done() const { return outcome_.has_value(); }
  // The outcome, once done.
  std::optional<ClosedLoopOutcome> outcome() const { return outcome_; }
  // The episode's figures so far (its outcome once done; kTimeout before).
  ClosedLoopEpisode Result() const;

  int robot_count() const { return n_; }
  int epoch() const { return epoch_; }  // epochs run
  const PhysicsWorld& world() const { return world_; }
  double epoch_duration() const { return duration_; }  // s
  // Observed at the last Observe.
  std::span<const int> cells() const { return {cells_.data(), static_cast<std::size_t>(n_)}; }
  // Every pair's link at the last ExchangeLinks (PairIndex), 1 when up.
  std::span<const std::uint8_t> links() const { return links_; }
  std::span<const int> actions() const { return {actions_.data(), static_cast<std::size_t>(n_)}; }

 private:
  std::optional<ClosedLoopOutcome> EndAtBoundary();
  void CommandWaypoints();
  void RecordEpoch(std::int64_t step);
  void RunPhysics();
  std::optional<ClosedLoopOutcome> Failure(std::size_t first_event);

  static constexpr int kMaxAgents = ImaginaryPlay::kMaxAgents;
  const ClosedLoop& loop_;
  const ClosedLoopOptions& options_;
  const int n_;
  const double duration_;
  EpisodeRecord* record_;
  PhysicsWorld world_;
  RandomStream team_;
  std::vector<RandomStream> own_;  // reserved once: own_pointers_ stay valid
  std::array<RandomStream*, kMaxAgents> own_pointers_;
  std::vector<WaypointController> controllers_;
  std::unique_ptr<CommChannel> channel_;
  ImaginaryPlay play_;
  std::array<int, kMaxAgents> cells_{};         // observed at this epoch
  std::array<int, kMaxAgents> actions_{};       // chosen by ImaginaryPlay or SetActions
  std::array<int, kMaxAgents> destinations_{};  // cells the waypoints are in
  std::vector<std::uint8_t> links_;             // per pair (PairIndex)
  bool team_up_ = false;
  bool waypoints_ = true;  // this epoch heads for waypoints (else it holds velocities)
  int epoch_ = 0;
  int last_joint_ = -1;
  int unchanged_ = 0;
  bool swap_contact_ = false;
  std::optional<ClosedLoopOutcome> outcome_;
};

// Statistics of a set of episodes (in order; the sums run in that order).
ClosedLoopStatistics Summarize(const std::vector<ClosedLoopEpisode>& episodes);

}  // namespace hush
