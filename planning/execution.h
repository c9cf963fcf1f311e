// Execution of a joint policy in the abstract game (paper section 5): full
// communication, imaginary play (Algorithm 1) and intermittent communication
// (Algorithm 2), with Monte Carlo estimates of the success rate. Success means
// the TRUE joint state enters T before the avoid set; imagined teammates only
// drive each agent's own choice of action.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"

namespace hush {

// What an agent does when its imagined joint state is absorbing (it believes
// the team done or failed) while the real episode goes on:
//  - uniform: a uniformly random joint action (the public reference code; use
//    it to reproduce the paper);
//  - stay: hold position (the last local action, `stay` on grids);
//  - resample: re-imagine the teammates' last move (up to 64 draws) until the
//    imagined state is in play or at the target; at the target it holds
//    position; if no draw is in play it acts uniformly.
enum class BelievedEnd { kUniform, kStay, kResample };
const char* ToString(BelievedEnd behaviour);
// Parses "uniform" / "stay" / "resample"; returns false otherwise.
bool ParseBelievedEnd(const std::string& text, BelievedEnd& behaviour);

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
  int max_steps = 200;  // steps before an episode counts as a timeout
  std::uint64_t seed = 1;
  int threads = 0;      // 0: all hardware threads; results do not depend on it
  BelievedEnd believed_end = BelievedEnd::kResample;
};

enum class EpisodeOutcome : std::uint8_t { kSuccess, kCollision, kWater, kTimeout };

struct SuccessEstimate {
  long long episodes = 0;
  long long successes = 0;
  long long collisions = 0;
  long long water = 0;
  long long timeouts = 0;
  double rate = 0.0;
  double ci_low = 0.0;   // Wilson 95% interval
  double ci_high = 0.0;
  double mean_steps = 0.0;
};

// Wilson score interval at 95% for k successes in n trials.
void WilsonInterval(long long successes, long long trials, double& low, double& high);

// Precomputed samplers (alias tables) for one policy on one game.
class PolicyExecutor {
 public:
  // The policy's rows are used on transient states; states without a row act
  // uniformly (the paper's convention for unvisited states).
  PolicyExecutor(const MarkovGame& game, const ReachAvoidAnalysis& analysis, const Policy& policy);

  SuccessEstimate Estimate(const CommunicationModel& comm, const RolloutOptions& options) const;
  // One episode with the random stream of (options.seed, episode); steps taken.
  EpisodeOutcome RunEpisode(const CommunicationModel& comm, const RolloutOptions& options,
                            std::uint64_t episode, int* steps = nullptr) const;

 private:
  struct Alias {
    std::vector<int> start;        // per joint state: first slot, -1 if none
    std::vector<int> count;        // per joint state
    std::vector<double> threshold;
    std::vector<int> alias;
    std::vector<int> value;
  };
  int SampleAction(int joint_state, std::uint64_t& rng) const;
  int SampleLocal(int agent, int state, int action, std::uint64_t& rng) const;

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  Alias policy_;
  // Local successor tables: per agent, per (s, a), cumulative probabilities.
  std::vector<std::vector<int>> local_start_;
  std::vector<std::vector<double>> local_cumulative_;
  std::vector<std::vector<int>> local_next_;
};

}  // namespace hush
