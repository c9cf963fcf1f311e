// Execution of a joint policy in the abstract game (paper section 5): full
// communication, imaginary play (Algorithm 1) and intermittent communication
// (Algorithm 2), with Monte Carlo estimates of the success rate. Success means
// the TRUE joint state enters T before the avoid set; imagined teammates only
// drive each agent's own choice of action.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planning/imaginary_play.h"
#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/samplers.h"

namespace hush {

// When the link is up. Availability is decided at the start of each step.
struct CommunicationModel {
  enum class Kind { kFull, kNever, kLossAt, kGeometricLoss, kBernoulli, kCustom };
  Kind kind = Kind::kFull;
  double probability = 0.0;  // p (geometric loss) or q (Bernoulli dropout) per step
  int loss_time = 0;         // kLossAt: the link is down from this step on
  // kCustom (Lemma 3): up at step t given the true joint states s_0..s_t and
  // the executed joint actions a_0..a_{t-1}.
  std::function<bool(std::span<const int> states, std::span<const int> actions)> availability;

  static CommunicationModel Full() { return {}; }
  static CommunicationModel Never() { return {Kind::kNever, 0.0, 0, nullptr}; }
  static CommunicationModel LossAt(int t) { return {Kind::kLossAt, 0.0, t, nullptr}; }
  static CommunicationModel GeometricLoss(double p) {
    return {Kind::kGeometricLoss, p, 0, nullptr};
  }
  static CommunicationModel Bernoulli(double q) { return {Kind::kBernoulli, q, 0, nullptr}; }
};

struct RolloutOptions {
  long long episodes = 10000;
  long long first_episode = 0;  // an Estimate runs episodes first_episode, ..., + episodes - 1
  int max_steps = 200;          // steps before an episode counts as a timeout
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all hardware threads; results do not depend on it
  BelievedEnd believed_end = BelievedEnd::kResample;
  // Count a step in which two agents exchange cells (each moves to the other's
  // state) as a collision, as bodies in the physics that pass through each
  // other would be, also where the game's rule does not (the paper's
  // same-cell rule). Games with MarkovGame::swaps_collide count swaps always.
  bool swaps_collide = false;
};

enum class EpisodeOutcome : std::uint8_t { kSuccess, kCollision, kWater, kTimeout, kSwap };

struct SuccessEstimate {
  long long episodes = 0;
  long long successes = 0;
  long long collisions = 0;  // swaps included
  long long swaps = 0;       // collisions by a swap (RolloutOptions::swaps_collide)
  long long water = 0;
  long long timeouts = 0;
  double rate = 0.0;
  double ci_low = 0.0;  // Wilson 95% interval
  double ci_high = 0.0;
  long long steps = 0;              // steps of all episodes
  double mean_steps = 0.0;          // steps / episodes: every episode, failures included
  long long success_steps = 0;      // steps of the successful episodes
  double mean_steps_to_goal = 0.0;  // success_steps / successes (0 without any)

  bool operator==(const SuccessEstimate&) const = default;
};

// The estimate of consecutive episode ranges run apart (RolloutOptions::
// first_episode), exactly as if run as one: the counts added, the rates and
// intervals recomputed.
SuccessEstimate Merge(const std::vector<SuccessEstimate>& parts);

// Wilson score interval at 95% for k successes in n trials.
void WilsonInterval(long long successes, long long trials, double& low, double& high);

// Monte Carlo execution of one policy on one game: the true joint state moves
// by the local transitions, the link by the communication model, and the
// agents decide by ImaginaryPlay.
class PolicyExecutor {
 public:
  // The policy's rows are used on transient states; states without a row act
  // uniformly (the paper's convention for unvisited states). The true joint
  // state moves by `dynamics`' local transitions when given (e.g. calibrated
  // in the physics: a game of the same agents, states and actions, with the
  // same target and avoid sets), by the game's otherwise; the agents always
  // imagine their teammates by the game's, the model they planned on. Keeps
  // references: the arguments must outlive it.
  PolicyExecutor(const MarkovGame& game, const ReachAvoidAnalysis& analysis, const Policy& policy,
                 const MarkovGame* dynamics = nullptr);

  // Episodes options.first_episode, ..., + options.episodes - 1.
  SuccessEstimate Estimate(const CommunicationModel& comm, const RolloutOptions& options) const;
  // One episode with the random stream of (options.seed, episode); steps taken.
  EpisodeOutcome RunEpisode(const CommunicationModel& comm, const RolloutOptions& options,
                            std::uint64_t episode, int* steps = nullptr) const;

 private:
  // The outcome of an episode whose true joint state is absorbing.
  std::optional<EpisodeOutcome> Ended(int joint_state) const;

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  JointPolicySampler policy_;
  LocalTransitionSampler transitions_;              // the game's: imagination
  std::optional<LocalTransitionSampler> dynamics_;  // the truth's, when they differ
};

}  // namespace hush
