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

// What one episode reads: the loop's fixed parts.
struct Setting {
  const PhysicsSpec& physics;
  const CellGrid& grid;
  const GridMap& map;
  const MarkovGame& game;
  const ReachAvoidAnalysis& analysis;
  const JointPolicySampler& policy;
  const LocalTransitionSampler& transitions;
  const LocalMdp& targets;
};

void CheckOptions(const ClosedLoopOptions& options) {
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
}

// One episode in progress (the steps of the header comment).
class Episode {
 public:
  Episode(const Setting& setting, const LinkModel& link, const ClosedLoopOptions& options,
          std::uint64_t episode, EpisodeRecord* record);
  ClosedLoopEpisode Run();

 private:
  std::optional<ClosedLoopOutcome> EndAtBoundary(int epoch);
  bool TeamLinkUp(int epoch);
  void CommandWaypoints();
  void RecordEpoch(int epoch, std::int64_t step);
  std::optional<ClosedLoopOutcome> Failure(std::size_t first_event, bool& swap) const;

  const Setting& s_;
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
  std::array<int, kMaxAgents> actions_{};       // chosen by ImaginaryPlay
  std::array<int, kMaxAgents> destinations_{};  // cells the waypoints are in
  std::vector<std::uint8_t> links_;             // per pair (PairIndex)
  int last_joint_ = -1;
  int unchanged_ = 0;
};

Episode::Episode(const Setting& setting, const LinkModel& link, const ClosedLoopOptions& options,
                 std::uint64_t episode, EpisodeRecord* record)
    : s_(setting),
      options_(options),
      n_(setting.game.num_agents()),
      duration_(options.epoch_duration > 0.0 ? options.epoch_duration
                                             : DecisionEpoch(setting.grid, setting.physics)),
      record_(record),
      world_(setting.physics),
      team_(RandomStream::For(options.seed, episode * (2 * n_ + 1))),
      own_pointers_{},
      play_(setting.game, setting.analysis, setting.policy, setting.transitions,
            options.believed_end),
      links_(PairCount(n_), 0) {
  const std::uint64_t base = episode * (2 * n_ + 1);
  own_.reserve(n_);
  for (int i = 0; i < n_; ++i) {
    own_.push_back(RandomStream::For(options.seed, base + 1 + i));
    own_pointers_[i] = &own_[i];
    controllers_.emplace_back(s_.physics.robots[i].limits, s_.physics.disturbances,
                              RandomStream::For(options.seed, base + 1 + n_ + i));
  }
  channel_ = MakeEpisodeChannel(link, options.max_epochs, team_);
  play_.Reset(s_.game.initial_local_states());
  if (record_ != nullptr) {
    const std::int64_t steps_per_epoch = std::max(1L, std::lround(duration_ * s_.physics.rate));
    *record_ = StartRecord(world_, options.frame_every, steps_per_epoch * options.max_epochs);
  }
}

// Observes the cells; success, stuck or timeout at this boundary.
std::optional<ClosedLoopOutcome> Episode::EndAtBoundary(int epoch) {
  for (int i = 0; i < n_; ++i) {
    cells_[i] = ObservedCell(s_.grid, s_.map, world_.Position(RobotId{i}));
  }
  const int joint = s_.game.EncodeState({cells_.data(), static_cast<std::size_t>(n_)});
  if (s_.game.IsTarget(joint)) return ClosedLoopOutcome::kSuccess;
  unchanged_ = joint == last_joint_ ? unchanged_ + 1 : 0;
  last_joint_ = joint;
  if (options_.stuck_epochs > 0 && unchanged_ >= options_.stuck_epochs) {
    return ClosedLoopOutcome::kStuck;
  }
  if (epoch >= options_.max_epochs) return ClosedLoopOutcome::kTimeout;
  return std::nullopt;
}

// Every pair's link at this epoch; the team's is up when all are.
bool Episode::TeamLinkUp(int epoch) {
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      const bool link = channel_->LinkUp(epoch, world_, RobotId{i}, RobotId{j});
      links_[PairIndex(i, j, n_)] = link ? 1 : 0;
    }
  }
  return hush::TeamLinkUp(links_);
}

// Each robot's waypoint: the centre of a cell drawn from its action's row of
// the target kernel, from the robot's own stream (physics_slip.h).
void Episode::CommandWaypoints() {
  for (int i = 0; i < n_; ++i) {
    destinations_[i] = DrawTargetCell(s_.targets, cells_[i], actions_[i], own_[i]);
    controllers_[i].SetTarget(s_.grid.Centre(destinations_[i]));
  }
}

void Episode::RecordEpoch(int epoch, std::int64_t step) {
  EpochEntry entry;
  entry.epoch = epoch;
  entry.step = step;
  entry.believed.resize(static_cast<std::size_t>(n_) * n_);
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      entry.believed[i * n_ + j] =
          i == j ? world_.Position(RobotId{i}) : s_.grid.Centre(play_.belief(i, j));
    }
  }
  entry.links = links_;
  record_->epochs.push_back(std::move(entry));
}

// The failure the events from `first_event` on amount to, if any; `swap`
// tells whether a touching pair was swapping cells.
std::optional<ClosedLoopOutcome> Episode::Failure(std::size_t first_event, bool& swap) const {
  const std::vector<PhysicsEvent>& events = world_.events();
  bool contact = false, water = false, separation = false;
  for (std::size_t k = first_event; k < events.size(); ++k) {
    const PhysicsEvent& event = events[k];
    contact = contact || event.kind == EventKind::kRobotContact;
    water = water || event.kind == EventKind::kWaterEntry;
    separation = separation || event.kind == EventKind::kSeparation;
    if (event.kind == EventKind::kRobotContact) {
      const int i = event.robot.index, j = event.other.index;
      swap = swap || Swapped(cells_[i], cells_[j], destinations_[i], destinations_[j]);
    }
  }
  if (contact) return ClosedLoopOutcome::kContact;
  if (water) return ClosedLoopOutcome::kWater;
  if (separation) return ClosedLoopOutcome::kSeparation;
  return std::nullopt;
}

ClosedLoopEpisode Episode::Run() {
  ClosedLoopEpisode result;
  for (int epoch = 0;; ++epoch) {
    result.epochs = epoch;
    if (const auto end = EndAtBoundary(epoch)) {
      result.outcome = *end;
      break;
    }
    const bool up = TeamLinkUp(epoch);
    play_.Step({cells_.data(), static_cast<std::size_t>(n_)}, up, team_,
               {own_pointers_.data(), static_cast<std::size_t>(n_)},
               {actions_.data(), static_cast<std::size_t>(n_)});
    CommandWaypoints();
    if (record_ != nullptr) RecordEpoch(epoch, world_.step_count());
    const std::size_t first_event = world_.events().size();
    RunEpoch(world_, controllers_, {.duration = duration_}, record_);
    if (const auto failure = Failure(first_event, result.swap_contact)) {
      result.outcome = *failure;
      result.epochs = epoch + 1;
      break;
    }
  }
  result.time = world_.time();
  for (const PhysicsEvent& event : world_.events()) {
    result.contacts += event.kind == EventKind::kRobotContact ? 1 : 0;
    result.separations += event.kind == EventKind::kSeparation ? 1 : 0;
  }
  result.swap_contact = result.swap_contact && result.outcome == ClosedLoopOutcome::kContact;
  result.closest_gap = world_.ClosestGap();
  return result;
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

ClosedLoopEpisode ClosedLoop::RunEpisode(const LinkModel& link, const ClosedLoopOptions& options,
                                         std::uint64_t episode, EpisodeRecord* record) const {
  CheckOptions(options);
  const Setting setting{physics_, grid_, map_, game_, analysis_, policy_, transitions_, targets_};
  return Episode(setting, link, options, episode, record).Run();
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
