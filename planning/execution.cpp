#include "planning/execution.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <optional>

#include "base/parallel.h"

namespace hush {

void WilsonInterval(long long successes, long long trials, double& low, double& high) {
  if (trials <= 0) {
    low = 0.0;
    high = 1.0;
    return;
  }
  constexpr double z = 1.959963984540054;
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double denominator = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denominator;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denominator;
  // At the ends the bound is exactly 0 or 1 (centre - half cancels to a
  // rounding residue such as 8.67e-19).
  low = successes <= 0 ? 0.0 : std::max(0.0, centre - half);
  high = successes >= trials ? 1.0 : std::min(1.0, centre + half);
}

namespace {

// The first step without communication under a loss model, drawn at the
// start of an episode: P(t_loss = t) = (1 - p)^t p for geometric loss.
int LossTime(const CommunicationModel& comm, int max_steps, RandomStream& random) {
  if (comm.kind != CommunicationModel::Kind::kGeometricLoss) return comm.loss_time;
  int loss_time = 0;
  while (loss_time < max_steps && !random.Bernoulli(comm.probability)) ++loss_time;
  return loss_time;
}

// Whether the link is up at step t (decided at the start of the step).
bool LinkUp(const CommunicationModel& comm, int t, int loss_time, std::span<const int> states,
            std::span<const int> actions, RandomStream& random) {
  switch (comm.kind) {
    case CommunicationModel::Kind::kFull:
      return true;
    case CommunicationModel::Kind::kNever:
      return false;
    case CommunicationModel::Kind::kLossAt:
    case CommunicationModel::Kind::kGeometricLoss:
      return t < loss_time;
    case CommunicationModel::Kind::kBernoulli:
      return !random.Bernoulli(comm.probability);
    case CommunicationModel::Kind::kCustom:
      return comm.availability(states, actions);
  }
  return true;
}

}  // namespace

PolicyExecutor::PolicyExecutor(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const Policy& policy, const MarkovGame* dynamics)
    : game_(game), analysis_(analysis), policy_(game, analysis, policy), transitions_(game) {
  if (dynamics == nullptr) return;
  if (dynamics->num_joint_states() != game.num_joint_states() ||
      dynamics->num_joint_actions() != game.num_joint_actions() ||
      dynamics->initial_state() != game.initial_state()) {
    throw std::invalid_argument("the true dynamics are of another game");
  }
  dynamics_.emplace(*dynamics);
}

std::optional<EpisodeOutcome> PolicyExecutor::Ended(int joint_state) const {
  if (game_.IsTarget(joint_state)) return EpisodeOutcome::kSuccess;
  if (!game_.IsAvoid(joint_state)) return std::nullopt;
  return game_.avoid_cause(joint_state) == AvoidCause::kWater ? EpisodeOutcome::kWater
                                                              : EpisodeOutcome::kCollision;
}

EpisodeOutcome PolicyExecutor::RunEpisode(const CommunicationModel& comm,
                                          const RolloutOptions& options, std::uint64_t episode,
                                          int* steps) const {
  constexpr int kMaxAgents = ImaginaryPlay::kMaxAgents;
  const size_t n = static_cast<size_t>(game_.num_agents());
  // One stream for the whole episode: the link, the team and the world.
  RandomStream random = RandomStream::For(options.seed, episode);
  std::array<RandomStream*, kMaxAgents> stream_of;
  stream_of.fill(&random);
  std::array<int, kMaxAgents> truth_storage, action_storage;
  const std::span<int> truth(truth_storage.data(), n), actions(action_storage.data(), n);
  std::copy_n(game_.initial_local_states().begin(), n, truth.begin());
  ImaginaryPlay play(game_, analysis_, policy_, transitions_, options.believed_end);
  const LocalTransitionSampler& world = dynamics_ ? *dynamics_ : transitions_;
  play.Reset(truth);
  // Histories for a custom (history-dependent) availability only.
  const bool custom = comm.kind == CommunicationModel::Kind::kCustom;
  std::vector<int> state_history, action_history;
  const int loss_time = LossTime(comm, options.max_steps, random);
  for (int t = 0; t <= options.max_steps; ++t) {
    const int joint = game_.EncodeState(truth);
    if (steps) *steps = t;
    if (const auto outcome = Ended(joint)) return *outcome;
    if (t == options.max_steps) break;
    if (custom) state_history.push_back(joint);
    const bool up = LinkUp(comm, t, loss_time, state_history, action_history, random);
    play.Step(truth, up, random, {stream_of.data(), n}, actions);
    if (custom) action_history.push_back(game_.EncodeAction(actions));
    std::array<int, kMaxAgents> before_storage;
    const bool swaps_collide = options.swaps_collide || game_.swaps_collide();
    if (swaps_collide) std::copy_n(truth.begin(), n, before_storage.begin());
    for (size_t i = 0; i < n; ++i) {
      truth[i] = world.Sample(static_cast<int>(i), truth[i], actions[i], random);
    }
    if (swaps_collide && AnySwapped({before_storage.data(), n}, truth)) {
      if (steps) *steps = t + 1;
      return EpisodeOutcome::kSwap;
    }
  }
  return EpisodeOutcome::kTimeout;
}

SuccessEstimate PolicyExecutor::Estimate(const CommunicationModel& comm,
                                         const RolloutOptions& options) const {
  SuccessEstimate total;
  std::mutex merge;
  ParallelFor(options.episodes, options.threads, 1024, [&](long long begin, long long end) {
    SuccessEstimate part;
    long long part_steps = 0;
    for (long long e = begin; e < end; ++e) {
      int steps = 0;
      const auto number = static_cast<std::uint64_t>(options.first_episode + e);
      switch (RunEpisode(comm, options, number, &steps)) {
        case EpisodeOutcome::kSuccess:
          ++part.successes;
          part.success_steps += steps;
          break;
        case EpisodeOutcome::kCollision:
          ++part.collisions;
          break;
        case EpisodeOutcome::kSwap:
          ++part.collisions;
          ++part.swaps;
          break;
        case EpisodeOutcome::kWater:
          ++part.water;
          break;
        case EpisodeOutcome::kTimeout:
          ++part.timeouts;
          break;
      }
      part_steps += steps;
    }
    std::lock_guard<std::mutex> lock(merge);
    total.successes += part.successes;
    total.collisions += part.collisions;
    total.swaps += part.swaps;
    total.water += part.water;
    total.timeouts += part.timeouts;
    total.steps += part_steps;
    total.success_steps += part.success_steps;
  });
  total.episodes = options.episodes;
  return Merge({total});
}

SuccessEstimate Merge(const std::vector<SuccessEstimate>& parts) {
  SuccessEstimate total;
  for (const SuccessEstimate& part : parts) {
    total.episodes += part.episodes;
    total.successes += part.successes;
    total.collisions += part.collisions;
    total.swaps += part.swaps;
    total.water += part.water;
    total.timeouts += part.timeouts;
    total.steps += part.steps;
    total.success_steps += part.success_steps;
  }
  if (total.episodes > 0) {
    total.rate = static_cast<double>(total.successes) / static_cast<double>(total.episodes);
    total.mean_steps = static_cast<double>(total.steps) / static_cast<double>(total.episodes);
  }
  if (total.successes > 0) {
    total.mean_steps_to_goal =
        static_cast<double>(total.success_steps) / static_cast<double>(total.successes);
  }
  WilsonInterval(total.successes, total.episodes, total.ci_low, total.ci_high);
  return total;
}

}  // namespace hush
