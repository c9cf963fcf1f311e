#include "planning/execution.h"

#include <algorithm>
#include <cmath>
#include <mutex>

#include "planning/internal/parallel.h"

namespace hush {

const char* ToString(BelievedEnd behaviour) {
  switch (behaviour) {
    case BelievedEnd::kUniform: return "uniform";
    case BelievedEnd::kStay: return "stay";
    case BelievedEnd::kResample: return "resample";
  }
  return "unknown";
}

bool ParseBelievedEnd(const std::string& text, BelievedEnd& behaviour) {
  if (text == "uniform") behaviour = BelievedEnd::kUniform;
  else if (text == "stay") behaviour = BelievedEnd::kStay;
  else if (text == "resample") behaviour = BelievedEnd::kResample;
  else return false;
  return true;
}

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
  low = std::max(0.0, centre - half);
  high = std::min(1.0, centre + half);
}

namespace {

// SplitMix64: the per-episode stream and its seeding.
inline std::uint64_t NextRandom(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline double Uniform(std::uint64_t& state) {
  return static_cast<double>(NextRandom(state) >> 11) * 0x1.0p-53;
}
std::uint64_t EpisodeStream(std::uint64_t seed, std::uint64_t episode) {
  std::uint64_t mix = seed ^ 0x6a09e667f3bcc909ULL;
  const std::uint64_t a = NextRandom(mix);
  std::uint64_t e = episode ^ a;
  return NextRandom(e);
}

constexpr int kMaxAgents = 16;
constexpr int kResampleDraws = 64;

}  // namespace

PolicyExecutor::PolicyExecutor(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const Policy& policy)
    : game_(game), analysis_(analysis) {
  // Alias tables (Vose) for the policy rows of transient states.
  const int states = game.num_joint_states();
  policy_.start.assign(states, -1);
  policy_.count.assign(states, 0);
  std::vector<double> scaled;
  std::vector<int> small, large;
  for (int s = 0; s < states; ++s) {
    if (!analysis.IsTransient(s) || s >= policy.num_states() || !policy.HasRow(s)) continue;
    const auto row = policy.Row(s);
    const int n = static_cast<int>(row.size());
    policy_.start[s] = static_cast<int>(policy_.threshold.size());
    policy_.count[s] = n;
    scaled.assign(n, 0.0);
    small.clear();
    large.clear();
    for (int k = 0; k < n; ++k) {
      scaled[k] = row[k].probability * n;
      (scaled[k] < 1.0 ? small : large).push_back(k);
    }
    std::vector<double> threshold(n, 1.0);
    std::vector<int> alias(n);
    for (int k = 0; k < n; ++k) alias[k] = k;
    while (!small.empty() && !large.empty()) {
      const int lo = small.back();
      small.pop_back();
      const int hi = large.back();
      threshold[lo] = scaled[lo];
      alias[lo] = hi;
      scaled[hi] -= 1.0 - scaled[lo];
      if (scaled[hi] < 1.0) {
        large.pop_back();
        small.push_back(hi);
      }
    }
    for (int k = 0; k < n; ++k) {
      policy_.threshold.push_back(threshold[k]);
      policy_.alias.push_back(row[alias[k]].action);
      policy_.value.push_back(row[k].action);
    }
  }
  // Cumulative local successor tables.
  const int agents = game.num_agents();
  local_start_.resize(agents);
  local_cumulative_.resize(agents);
  local_next_.resize(agents);
  for (int i = 0; i < agents; ++i) {
    const LocalMdp& mdp = game.agent(i);
    for (int s = 0; s < mdp.num_states(); ++s) {
      for (int a = 0; a < mdp.num_actions(); ++a) {
        local_start_[i].push_back(static_cast<int>(local_next_[i].size()));
        double total = 0.0;
        for (const Successor& next : mdp.Successors(s, a)) {
          total += next.probability;
          local_cumulative_[i].push_back(total);
          local_next_[i].push_back(next.state);
        }
        local_cumulative_[i].back() = 2.0;  // guards against rounding
      }
    }
    local_start_[i].push_back(static_cast<int>(local_next_[i].size()));
  }
}

int PolicyExecutor::SampleAction(int joint_state, std::uint64_t& rng) const {
  const int n = policy_.count[joint_state];
  if (n == 0) {
    return static_cast<int>(Uniform(rng) * game_.num_joint_actions());
  }
  const double u = Uniform(rng) * n;
  const int k = std::min(n - 1, static_cast<int>(u));
  const int slot = policy_.start[joint_state] + k;
  return (u - k) < policy_.threshold[slot] ? policy_.value[slot] : policy_.alias[slot];
}

int PolicyExecutor::SampleLocal(int agent, int state, int action, std::uint64_t& rng) const {
  const int row = state * game_.agent(agent).num_actions() + action;
  const double u = Uniform(rng);
  int k = local_start_[agent][row];
  while (local_cumulative_[agent][k] <= u) ++k;
  return local_next_[agent][k];
}

EpisodeOutcome PolicyExecutor::RunEpisode(const CommunicationModel& comm,
                                          const RolloutOptions& options, std::uint64_t episode,
                                          int* steps) const {
  const int n = game_.num_agents();
  std::uint64_t rng = EpisodeStream(options.seed, episode);
  int truth[kMaxAgents];
  int belief[kMaxAgents][kMaxAgents];    // belief[i][j]: agent i's imagined state of j
  int previous[kMaxAgents][kMaxAgents];  // the belief before its last advance
  int imagined_action[kMaxAgents];       // agent i's last (imagined or agreed) joint action
  bool has_previous = false;
  for (int i = 0; i < n; ++i) {
    truth[i] = game_.initial_local_states()[i];
    for (int j = 0; j < n; ++j) belief[i][j] = previous[i][j] = game_.initial_local_states()[j];
    imagined_action[i] = 0;
  }
  std::vector<int> state_history;
  std::vector<int> action_history;
  const bool custom = comm.kind == CommunicationModel::Kind::kCustom;
  int loss_time = comm.loss_time;
  if (comm.kind == CommunicationModel::Kind::kGeometricLoss) {
    // P(t_loss = t) = (1 - p)^t p
    loss_time = 0;
    while (loss_time < options.max_steps && !(Uniform(rng) < comm.probability)) ++loss_time;
  }
  int executed[kMaxAgents];
  for (int t = 0; t < options.max_steps; ++t) {
    int joint = 0;
    for (int i = 0; i < n; ++i) joint += truth[i] * game_.state_stride(i);
    if (steps) *steps = t;
    if (game_.IsTarget(joint)) return EpisodeOutcome::kSuccess;
    if (game_.IsAvoid(joint)) {
      return game_.avoid_cause(joint) == AvoidCause::kWater ? EpisodeOutcome::kWater
                                                            : EpisodeOutcome::kCollision;
    }
    if (custom) state_history.push_back(joint);

    bool up = true;
    switch (comm.kind) {
      case CommunicationModel::Kind::kFull: up = true; break;
      case CommunicationModel::Kind::kNever: up = false; break;
      case CommunicationModel::Kind::kLossAt:
      case CommunicationModel::Kind::kGeometricLoss: up = t < loss_time; break;
      case CommunicationModel::Kind::kBernoulli: up = !(Uniform(rng) < comm.probability); break;
      case CommunicationModel::Kind::kCustom: up = comm.availability(state_history, action_history);
    }

    if (up) {
      // Shared states, one agreed joint action; beliefs are the true states.
      const int action = SampleAction(joint, rng);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) belief[i][j] = truth[j];
        imagined_action[i] = action;
        executed[i] = game_.LocalAction(action, i);
      }
      has_previous = true;
    } else {
      for (int i = 0; i < n; ++i) {
        // Advance the imagined teammates with their part of the last imagined action.
        if (has_previous) {
          for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            previous[i][j] = belief[i][j];
            belief[i][j] = SampleLocal(j, belief[i][j], game_.LocalAction(imagined_action[i], j), rng);
          }
        }
        belief[i][i] = truth[i];
        auto imagined_state = [&] {
          int s = 0;
          for (int j = 0; j < n; ++j) s += belief[i][j] * game_.state_stride(j);
          return s;
        };
        int imagined = imagined_state();
        if (options.believed_end == BelievedEnd::kResample && has_previous &&
            analysis_.state_class[imagined] == StateClass::kDeadEnd) {
          for (int draw = 0; draw < kResampleDraws; ++draw) {
            for (int j = 0; j < n; ++j) {
              if (j == i) continue;
              belief[i][j] =
                  SampleLocal(j, previous[i][j], game_.LocalAction(imagined_action[i], j), rng);
            }
            imagined = imagined_state();
            if (analysis_.state_class[imagined] != StateClass::kDeadEnd) break;
          }
        }
        int action;
        if (!analysis_.IsAbsorbing(imagined)) {
          action = SampleAction(imagined, rng);
        } else if (options.believed_end == BelievedEnd::kStay ||
                   (options.believed_end == BelievedEnd::kResample && game_.IsTarget(imagined))) {
          action = 0;
          for (int j = 0; j < n; ++j) {
            action += (game_.agent(j).num_actions() - 1) * game_.action_stride(j);
          }
        } else {
          action = static_cast<int>(Uniform(rng) * game_.num_joint_actions());
        }
        imagined_action[i] = action;
        executed[i] = game_.LocalAction(action, i);
      }
      has_previous = true;
    }
    if (custom) {
      int action = 0;
      for (int i = 0; i < n; ++i) action += executed[i] * game_.action_stride(i);
      action_history.push_back(action);
    }
    for (int i = 0; i < n; ++i) truth[i] = SampleLocal(i, truth[i], executed[i], rng);
  }
  int joint = 0;
  for (int i = 0; i < n; ++i) joint += truth[i] * game_.state_stride(i);
  if (steps) *steps = options.max_steps;
  if (game_.IsTarget(joint)) return EpisodeOutcome::kSuccess;
  if (game_.IsAvoid(joint)) {
    return game_.avoid_cause(joint) == AvoidCause::kWater ? EpisodeOutcome::kWater
                                                          : EpisodeOutcome::kCollision;
  }
  return EpisodeOutcome::kTimeout;
}

SuccessEstimate PolicyExecutor::Estimate(const CommunicationModel& comm,
                                         const RolloutOptions& options) const {
  SuccessEstimate total;
  std::mutex merge;
  long long step_sum = 0;
  internal::ParallelFor(options.episodes, options.threads, 1024, [&](long long begin, long long end) {
    SuccessEstimate part;
    long long part_steps = 0;
    for (long long e = begin; e < end; ++e) {
      int steps = 0;
      switch (RunEpisode(comm, options, static_cast<std::uint64_t>(e), &steps)) {
        case EpisodeOutcome::kSuccess: ++part.successes; break;
        case EpisodeOutcome::kCollision: ++part.collisions; break;
        case EpisodeOutcome::kWater: ++part.water; break;
        case EpisodeOutcome::kTimeout: ++part.timeouts; break;
      }
      part_steps += steps;
    }
    std::lock_guard<std::mutex> lock(merge);
    total.successes += part.successes;
    total.collisions += part.collisions;
    total.water += part.water;
    total.timeouts += part.timeouts;
    step_sum += part_steps;
  });
  total.episodes = options.episodes;
  if (total.episodes > 0) {
    total.rate = static_cast<double>(total.successes) / total.episodes;
    total.mean_steps = static_cast<double>(step_sum) / total.episodes;
  }
  WilsonInterval(total.successes, total.episodes, total.ci_low, total.ci_high);
  return total;
}

}  // namespace hush
