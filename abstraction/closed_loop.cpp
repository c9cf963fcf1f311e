#include "abstraction/closed_loop.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "abstraction/physics_slip.h"
#include "abstraction/slip_calibration.h"
#include "base/parallel.h"
#include "planning/execution.h"
#include "sim/epoch.h"

namespace hush {
namespace {

constexpr int kMaxAgents = ImaginaryPlay::kMaxAgents;

const ClosedLoopOptions& CheckOptions(const ClosedLoopOptions& options) {
  if (options.episodes < 0) throw std::invalid_argument("closed loop: episodes must be >= 0");
  if (options.first_episode < 0) {
    throw std::invalid_argument("closed loop: first_episode must be >= 0");
  }
  if (options.max_epochs < 0) throw std::invalid_argument("closed loop: max_epochs must be >= 0");
  if (options.stuck_epochs < 0) {
    throw std::invalid_argument("closed loop: stuck_epochs must be >= 0");
  }
  if (!std::isfinite(options.epoch_duration) || options.epoch_duration < 0.0) {
    throw std::invalid_argument("closed loop: epoch_duration must be >= 0 s");
  }
  if (options.frame_every < 1) throw std::invalid_argument("closed loop: frame_every must be >= 1");
  return options;
}

// Quantile q of sorted values, linear between order statistics.
double Quantile(const std::vector<double>& sorted, double q) {
  const double position = q * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double weight = position - static_cast<double>(below);
  if (weight == 0.0 || sorted[above] == sorted[below]) return sorted[below];  // also +infinity
  return sorted[below] + weight * (sorted[above] - sorted[below]);
}

Distribution Describe(std::vector<double> values) {
  Distribution d;
  if (values.empty()) return d;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  d.min = values.front();
  d.max = values.back();
  d.q05 = Quantile(values, 0.05);
  d.q25 = Quantile(values, 0.25);
  d.median = Quantile(values, 0.5);
  d.q75 = Quantile(values, 0.75);
  d.q95 = Quantile(values, 0.95);
  return d;
}

}  // namespace

const char* ToString(ClosedLoopOutcome outcome) {
  switch (outcome) {
    case ClosedLoopOutcome::kSuccess:
      return "success";
    case ClosedLoopOutcome::kContact:
      return "contact";
    case ClosedLoopOutcome::kSeparation:
      return "separation";
    case ClosedLoopOutcome::kWater:
      return "water";
    case ClosedLoopOutcome::kStuck:
      return "stuck";
    case ClosedLoopOutcome::kTimeout:
      return "timeout";
  }
  return "unknown";
}

ClosedLoop::ClosedLoop(const PhysicsSpec& physics, const CellGrid& grid, const GridMap& map,
                       const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                       const Policy& policy, double grid_slip)
    : physics_(physics),
      grid_(grid),
      map_(map),
      game_(game),
      analysis_(analysis),
      policy_(game, analysis, policy),
      transitions_(game),
      targets_(MakeGridMdp(map, grid_slip)) {
  CheckCellGrid(grid);
  const PhysicsWorld world(physics);  // throws on an invalid spec
  const int n = static_cast<int>(physics.robots.size());
  if (game.num_agents() != n) {
    throw std::invalid_argument("closed loop: the game has " + std::to_string(game.num_agents()) +
                                " agents, the physics " + std::to_string(n) + " robots");
  }
  if (n > kMaxAgents) {
    throw std::invalid_argument("closed loop: at most " + std::to_string(kMaxAgents) +
                                " robots are supported");
  }
  if (map.rows != grid.rows || map.cols != grid.cols ||
      map.terrain.size() != static_cast<std::size_t>(grid.cell_count())) {
    throw std::invalid_argument("closed loop: the map does not match the grid");
  }
  for (int i = 0; i < n; ++i) {
    const std::string who =
        "closed loop: robot " + std::to_string(i) + " ('" + physics.robots[i].name + "')";
    if (game.agent(i).num_states() != grid.cell_count() ||
        game.agent(i).num_actions() != kNumGridActions) {
      throw std::invalid_argument(who + ": its local MDP is not over the grid's cells and actions");
    }
    const int start = ObservedCell(grid, map, physics.robots[i].start);
    if (start != game.initial_local_states()[i]) {
      throw std::invalid_argument(who + " starts in cell " + std::to_string(start) +
                                  ", but its agent starts in cell " +
                                  std::to_string(game.initial_local_states()[i]));
    }
  }
}

ClosedLoopEpisodeRun::ClosedLoopEpisodeRun(const ClosedLoop& loop, const LinkModel& link,
                                           const ClosedLoopOptions& options, std::uint64_t episode,
                                           EpisodeRecord* record)
    : loop_(loop),
      options_(CheckOptions(options)),
      n_(loop.game_.num_agents()),
      duration_(options.epoch_duration > 0.0 ? options.epoch_duration
                                             : DecisionEpoch(loop.grid_, loop.physics_)),
      record_(record),
      world_(loop.physics_),
      team_(RandomStream::For(options.seed, episode * (2 * n_ + 1))),
      own_pointers_{},
      play_(loop.game_, loop.analysis_, loop.policy_, loop.transitions_, options.believed_end),
      links_(PairCount(n_), 0) {
  const std::uint64_t base = episode * (2 * n_ + 1);
  own_.reserve(n_);
  for (int i = 0; i < n_; ++i) {
    own_.push_back(RandomStream::For(options.seed, base + 1 + i));
    own_pointers_[i] = &own_[i];
    controllers_.emplace_back(loop_.physics_.robots[i].limits, loop_.physics_.disturbances,
                              RandomStream::For(options.seed, base + 1 + n_ + i));
  }
  channel_ = MakeEpisodeChannel(link, options.max_epochs, team_);
  play_.Reset(loop_.game_.initial_local_states());
  if (record_ != nullptr) {
    const std::int64_t steps_per_epoch = std::max(1L, std::lround(duration_ * loop_.physics_.rate));
    *record_ = StartRecord(world_, options.frame_every, steps_per_epoch * options.max_epochs);
  }
}

ClosedLoopEpisodeRun::~ClosedLoopEpisodeRun() = default;

// Observes the cells; success, stuck or timeout at this boundary.
std::optional<ClosedLoopOutcome> ClosedLoopEpisodeRun::EndAtBoundary() {
  for (int i = 0; i < n_; ++i) {
    cells_[i] = ObservedCell(loop_.grid_, loop_.map_, world_.Position(RobotId{i}));
  }
  const int joint = loop_.game_.EncodeState({cells_.data(), static_cast<std::size_t>(n_)});
  if (loop_.game_.IsTarget(joint)) return ClosedLoopOutcome::kSuccess;
  unchanged_ = joint == last_joint_ ? unchanged_ + 1 : 0;
  last_joint_ = joint;
  if (options_.stuck_epochs > 0 && unchanged_ >= options_.stuck_epochs) {
    return ClosedLoopOutcome::kStuck;
  }
  if (epoch_ >= options_.max_epochs) return ClosedLoopOutcome::kTimeout;
  return std::nullopt;
}

bool ClosedLoopEpisodeRun::Observe() {
  if (!outcome_) outcome_ = EndAtBoundary();
  return done();
}

bool ClosedLoopEpisodeRun::ExchangeLinks() {
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      const bool link = channel_->LinkUp(epoch_, world_, RobotId{i}, RobotId{j});
      links_[PairIndex(i, j, n_)] = link ? 1 : 0;
    }
  }
  team_up_ = TeamLinkUp(links_);
  return team_up_;
}

void ClosedLoopEpisodeRun::Decide() {
  const bool up = ExchangeLinks();
  play_.Step({cells_.data(), static_cast<std::size_t>(n_)}, up, team_,
             {own_pointers_.data(), static_cast<std::size_t>(n_)},
             {actions_.data(), static_cast<std::size_t>(n_)});
}

void ClosedLoopEpisodeRun::SetActions(std::span<const int> actions) {
  if (actions.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("closed loop: one action per robot needed");
  }
  for (int i = 0; i < n_; ++i) {
    if (actions[i] < 0 || actions[i] >= kNumGridActions) {
      throw std::invalid_argument("closed loop: robot " + std::to_string(i) + "'s action " +
                                  std::to_string(actions[i]) + " is not a grid action (0.." +
                                  std::to_string(kNumGridActions - 1) + ")");
    }
    actions_[i] = actions[i];
  }
}

// Each robot's waypoint: the centre of a cell drawn from its action's row of
// the target kernel, from the robot's own stream (physics_slip.h).
void ClosedLoopEpisodeRun::CommandWaypoints() {
  for (int i = 0; i < n_; ++i) {
    destinations_[i] = DrawTargetCell(loop_.targets_, cells_[i], actions_[i], own_[i]);
    controllers_[i].SetTarget(loop_.grid_.Centre(destinations_[i]));
  }
}

void ClosedLoopEpisodeRun::RecordEpoch(std::int64_t step) {
  EpochEntry entry;
  entry.epoch = epoch_;
  entry.step = step;
  entry.believed.resize(static_cast<std::size_t>(n_) * n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      entry.believed[i * n_ + j] =
          i == j ? world_.Position(RobotId{i}) : loop_.grid_.Centre(play_.belief(i, j));
    }
  }
  entry.links = links_;
  record_->epochs.push_back(std::move(entry));
}

// The failure the events from `first_event` on amount to, if any; notes
// whether a touching pair was swapping cells (waypoint epochs only).
std::optional<ClosedLoopOutcome> ClosedLoopEpisodeRun::Failure(std::size_t first_event) {
  const std::vector<PhysicsEvent>& events = world_.events();
  bool contact = false, water = false, separation = false;
  for (std::size_t k = first_event; k < events.size(); ++k) {
    const PhysicsEvent& event = events[k];
    contact = contact || event.kind == EventKind::kRobotContact;
    water = water || event.kind == EventKind::kWaterEntry;
    separation = separation || event.kind == EventKind::kSeparation;
    if (event.kind == EventKind::kRobotContact && waypoints_) {
      const int i = event.robot.index, j = event.other.index;
      swap_contact_ =
          swap_contact_ || Swapped(cells_[i], cells_[j], destinations_[i], destinations_[j]);
    }
  }
  if (contact) return ClosedLoopOutcome::kContact;
  if (water) return ClosedLoopOutcome::kWater;
  if (separation) return ClosedLoopOutcome::kSeparation;
  return std::nullopt;
}

// One epoch of physics under the controllers' commands, and its failure.
void ClosedLoopEpisodeRun::RunPhysics() {
  if (record_ != nullptr) RecordEpoch(world_.step_count());
  const std::size_t first_event = world_.events().size();
  RunEpoch(world_, controllers_, {.duration = duration_}, record_);
  ++epoch_;
  outcome_ = Failure(first_event);
}

void ClosedLoopEpisodeRun::Move() {
  waypoints_ = true;
  CommandWaypoints();
  RunPhysics();
}

void ClosedLoopEpisodeRun::MoveAtVelocities(std::span<const Vec2> velocities) {
  if (velocities.size() != static_cast<std::size_t>(n_)) {
    throw std::invalid_argument("closed loop: one velocity per robot needed");
  }
  waypoints_ = false;
  for (int i = 0; i < n_; ++i) {
    if (!std::isfinite(velocities[i].x) || !std::isfinite(velocities[i].y)) {
      throw std::invalid_argument("closed loop: robot " + std::to_string(i) + " ('" +
                                  loop_.physics_.robots[i].name + "')'s velocity is not finite");
    }
    controllers_[i].HoldVelocity(velocities[i]);
  }
  RunPhysics();
}

ClosedLoopEpisode ClosedLoopEpisodeRun::Result() const {
  ClosedLoopEpisode result;
  result.outcome = outcome_.value_or(ClosedLoopOutcome::kTimeout);
  result.epochs = epoch_;
  result.time = world_.time();
  for (const PhysicsEvent& event : world_.events()) {
    result.contacts += event.kind == EventKind::kRobotContact ? 1 : 0;
    result.separations += event.kind == EventKind::kSeparation ? 1 : 0;
  }
  result.swap_contact = swap_contact_ && result.outcome == ClosedLoopOutcome::kContact;
  result.closest_gap = world_.ClosestGap();
  return result;
}

ClosedLoopEpisode ClosedLoop::RunEpisode(const LinkModel& link, const ClosedLoopOptions& options,
                                         std::uint64_t episode, EpisodeRecord* record) const {
  ClosedLoopEpisodeRun run(*this, link, options, episode, record);
  while (!run.Observe()) {
    run.Decide();
    run.Move();
  }
  return run.Result();
}

std::vector<ClosedLoopEpisode> ClosedLoop::RunEpisodes(
    const LinkModel& link, const ClosedLoopOptions& options,
    const std::function<void(long long)>& progress) const {
  CheckOptions(options);
  CheckLinkModel(link);
  std::vector<ClosedLoopEpisode> episodes(static_cast<std::size_t>(options.episodes));
  std::atomic<long long> done{0};
  ParallelFor(options.episodes, options.threads, 1, [&](long long begin, long long end) {
    for (long long e = begin; e < end; ++e) {
      const auto number = static_cast<std::uint64_t>(options.first_episode + e);
      episodes[e] = RunEpisode(link, options, number);
      if (progress) progress(done.fetch_add(1, std::memory_order_relaxed) + 1);
    }
  });
  return episodes;
}

ClosedLoopStatistics ClosedLoop::Estimate(const LinkModel& link, const ClosedLoopOptions& options,
                                          const std::function<void(long long)>& progress) const {
  return Summarize(RunEpisodes(link, options, progress));
}

ClosedLoopStatistics Summarize(const std::vector<ClosedLoopEpisode>& episodes) {
  ClosedLoopStatistics total;
  total.episodes = static_cast<long long>(episodes.size());
  long long contacts = 0, separations = 0, epochs_to_goal = 0;
  double time_to_goal = 0.0;
  std::vector<double> gaps;
  for (const ClosedLoopEpisode& e : episodes) {
    switch (e.outcome) {
      case ClosedLoopOutcome::kSuccess:
        ++total.successes;
        time_to_goal += e.time;
        epochs_to_goal += e.epochs;
        break;
      case ClosedLoopOutcome::kContact:
        ++total.contact;
        break;
      case ClosedLoopOutcome::kSeparation:
        ++total.separation;
        break;
      case ClosedLoopOutcome::kWater:
        ++total.water;
        break;
      case ClosedLoopOutcome::kStuck:
        ++total.stuck;
        break;
      case ClosedLoopOutcome::kTimeout:
        ++total.timeout;
        break;
    }
    total.swap_contacts += e.swap_contact ? 1 : 0;
    contacts += e.contacts;
    separations += e.separations;
    gaps.push_back(e.closest_gap);
  }
  if (total.episodes > 0) {
    const double n = static_cast<double>(total.episodes);
    total.rate = static_cast<double>(total.successes) / n;
    total.contacts_per_episode = static_cast<double>(contacts) / n;
    total.separations_per_episode = static_cast<double>(separations) / n;
  }
  if (total.successes > 0) {
    total.mean_time_to_goal = time_to_goal / static_cast<double>(total.successes);
    total.mean_epochs_to_goal =
        static_cast<double>(epochs_to_goal) / static_cast<double>(total.successes);
  }
  WilsonInterval(total.successes, total.episodes, total.ci_low, total.ci_high);
  total.closest_gap = Describe(std::move(gaps));
  return total;
}

}  // namespace hush
