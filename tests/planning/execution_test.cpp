#include "planning/execution.h"

#include <gtest/gtest.h>

#include "planning/baseline.h"
#include "planning/occupancy.h"
#include "tests/fixture.h"

namespace hush {
namespace {

class ExecutionTest : public ::testing::Test {
 protected:
  ExecutionTest()
      : problem_(testing::LoadAbstraction("paper_two_agent")),
        policy_(ReadPolicyCsv(testing::ReferencePolicy("paper_two_agent"), problem_.game)),
        executor_(problem_.game, problem_.analysis, policy_) {}
  GridAbstraction problem_;
  Policy policy_;
  PolicyExecutor executor_;
};

TEST_F(ExecutionTest, BernoulliZeroMatchesFullCommunication) {
  RolloutOptions options;
  options.episodes = 20000;
  options.seed = 11;
  const double exact = EvaluatePolicy(problem_.game, problem_.analysis, policy_).reach_avoid;
  const SuccessEstimate q0 = executor_.Estimate(CommunicationModel::Bernoulli(0.0), options);
  const SuccessEstimate full = executor_.Estimate(CommunicationModel::Full(), options);
  EXPECT_NEAR(q0.rate, exact, testing::ThreeSigma(exact, options.episodes));
  EXPECT_NEAR(full.rate, exact, testing::ThreeSigma(exact, options.episodes));
}

TEST_F(ExecutionTest, BernoulliOneMatchesImaginaryPlayFromTheStart) {
  RolloutOptions options;
  options.episodes = 20000;
  options.seed = 12;
  options.believed_end = BelievedEnd::kUniform;
  const SuccessEstimate q1 = executor_.Estimate(CommunicationModel::Bernoulli(1.0), options);
  options.seed = 13;
  const SuccessEstimate never = executor_.Estimate(CommunicationModel::LossAt(0), options);
  const double p = 0.5 * (q1.rate + never.rate);
  EXPECT_NEAR(q1.rate, never.rate, std::sqrt(2.0) * testing::ThreeSigma(p, options.episodes));
  // And it is far from full communication: the baseline needs to talk.
  EXPECT_LT(q1.rate, 0.9);
}

// Steps to the goal are the mean over the successful episodes only: the
// steps of each successful episode, as RunEpisode reports them, summed and
// divided by the successes; the mean over all episodes counts failures too.
TEST_F(ExecutionTest, StepsToGoalAreOverTheSuccessfulEpisodes) {
  RolloutOptions options;
  options.episodes = 2000;
  options.seed = 21;
  const CommunicationModel none = CommunicationModel::Never();
  const SuccessEstimate e = executor_.Estimate(none, options);
  long long successes = 0, success_steps = 0, all_steps = 0;
  for (long long k = 0; k < options.episodes; ++k) {
    int steps = 0;
    const EpisodeOutcome outcome =
        executor_.RunEpisode(none, options, static_cast<std::uint64_t>(k), &steps);
    all_steps += steps;
    if (outcome != EpisodeOutcome::kSuccess) continue;
    ++successes;
    success_steps += steps;
  }
  ASSERT_GT(successes, 0);
  ASSERT_LT(successes, options.episodes);  // failures end early: the two means differ
  EXPECT_EQ(e.successes, successes);
  EXPECT_EQ(e.success_steps, success_steps);
  EXPECT_DOUBLE_EQ(e.mean_steps_to_goal,
                   static_cast<double>(success_steps) / static_cast<double>(successes));
  EXPECT_DOUBLE_EQ(e.mean_steps,
                   static_cast<double>(all_steps) / static_cast<double>(options.episodes));
  EXPECT_NE(e.mean_steps_to_goal, e.mean_steps);
  // Split in two ranges and merged: the same.
  RolloutOptions first = options, second = options;
  first.episodes = 700;
  second.first_episode = 700;
  second.episodes = options.episodes - 700;
  EXPECT_EQ(Merge({executor_.Estimate(none, first), executor_.Estimate(none, second)}), e);
  // Without a success the mean is 0 (callers print "-").
  options.max_steps = 1;
  const SuccessEstimate cut = executor_.Estimate(none, options);
  ASSERT_EQ(cut.successes, 0);
  EXPECT_EQ(cut.mean_steps_to_goal, 0.0);
}

TEST_F(ExecutionTest, DeterministicWhateverTheThreadCount) {
  RolloutOptions options;
  options.episodes = 5000;
  options.seed = 99;
  std::vector<long long> successes;
  for (int threads : {1, 2, 3}) {
    options.threads = threads;
    const SuccessEstimate e = executor_.Estimate(CommunicationModel::Bernoulli(0.5), options);
    successes.push_back(e.successes * 1000000 + e.collisions * 1000 + e.water);
  }
  EXPECT_EQ(successes[0], successes[1]);
  EXPECT_EQ(successes[0], successes[2]);
  // A different seed gives a different sample.
  options.seed = 100;
  const SuccessEstimate other = executor_.Estimate(CommunicationModel::Bernoulli(0.5), options);
  EXPECT_NE(other.successes * 1000000 + other.collisions * 1000 + other.water, successes[0]);
}

TEST_F(ExecutionTest, CustomAvailabilityFollowsTheHistoryFunction) {
  RolloutOptions options;
  options.episodes = 3000;
  CommunicationModel always{CommunicationModel::Kind::kCustom, 0.0, 0,
                            [](std::span<const int>, std::span<const int>) { return true; }};
  CommunicationModel never{CommunicationModel::Kind::kCustom, 0.0, 0,
                           [](std::span<const int>, std::span<const int>) { return false; }};
  const auto a = executor_.Estimate(always, options);
  const auto f = executor_.Estimate(CommunicationModel::Full(), options);
  const auto n = executor_.Estimate(never, options);
  const auto z = executor_.Estimate(CommunicationModel::Never(), options);
  EXPECT_EQ(a.successes, f.successes);
  EXPECT_EQ(n.successes, z.successes);
  // History-dependent: talk only while the joint state has been seen once.
  CommunicationModel first_step{CommunicationModel::Kind::kCustom, 0.0, 0,
                                [](std::span<const int> states, std::span<const int> actions) {
                                  EXPECT_EQ(states.size(), actions.size() + 1);
                                  return states.size() <= 1;
                                }};
  const auto one = executor_.Estimate(first_step, options);
  const auto loss1 = executor_.Estimate(CommunicationModel::LossAt(1), options);
  EXPECT_EQ(one.successes, loss1.successes);
}

TEST(WilsonInterval, ContainsTheRateAndShrinks) {
  double lo, hi;
  WilsonInterval(90, 100, lo, hi);
  EXPECT_LT(lo, 0.9);
  EXPECT_GT(hi, 0.9);
  double lo2, hi2;
  WilsonInterval(9000, 10000, lo2, hi2);
  EXPECT_LT(hi2 - lo2, hi - lo);
  EXPECT_NEAR(lo2, 0.8940, 5e-4);
  EXPECT_NEAR(hi2, 0.9058, 5e-4);
}

TEST(WilsonInterval, EndsAtExactlyZeroAndOne) {
  for (const long long n : {1LL, 7LL, 300LL, 1000LL, 123457LL}) {
    double lo, hi;
    WilsonInterval(0, n, lo, hi);
    EXPECT_EQ(lo, 0.0) << n;  // not a rounding residue such as 8.67e-19
    EXPECT_GT(hi, 0.0) << n;
    WilsonInterval(n, n, lo, hi);
    EXPECT_EQ(hi, 1.0) << n;
    EXPECT_LT(lo, 1.0) << n;
    // The z^2 / (n + z^2) closed form of the end points.
    const double z2 = 1.959963984540054 * 1.959963984540054;
    EXPECT_NEAR(1.0 - lo, z2 / (n + z2), 1e-12) << n;
  }
}

// Paper fig. 4 and appendix E: the reference baseline policies under
// Algorithm 2 with the uniform believed-end behaviour, point by point.
struct Reproduction {
  const char* world;
  std::vector<double> rates;  // q = 0, 0.1, ..., 1
};

TEST(PaperReproduction, ReferenceBaselineSuccessVersusQ) {
  const std::vector<Reproduction> cases = {
      {"paper_two_agent",
       {.9985, .9969, .9974, .9946, .9918, .9825, .9718, .9515, .9253, .8816, .8192}},
      {"paper_three_agent",
       {.9911, .9792, .9518, .907, .8539, .7722, .681, .5753, .4481, .3189, .1698}}};
  for (const Reproduction& c : cases) {
    const GridAbstraction problem = testing::LoadAbstraction(c.world);
    const Policy policy = ReadPolicyCsv(testing::ReferencePolicy(c.world), problem.game);
    const PolicyExecutor executor(problem.game, problem.analysis, policy);
    RolloutOptions options;
    options.episodes = 6000;  // 3 standard errors <= 0.0194 at any rate
    options.seed = 2022;
    options.believed_end = BelievedEnd::kUniform;
    for (int k = 0; k <= 10; ++k) {
      const double q = k / 10.0;
      const SuccessEstimate e = executor.Estimate(CommunicationModel::Bernoulli(q), options);
      EXPECT_NEAR(e.rate, c.rates[k], 0.02) << c.world << " q = " << q;
      ASSERT_LE(testing::ThreeSigma(e.rate, options.episodes), 0.02);
    }
  }
}

// Two agents in a 1 x 2 corridor, each with its goal in the other's cell: the
// one-step plan swaps them. Policy: agent 0 moves right, agent 1 left.
struct Corridor {
  GridMap map{1, 2, {Terrain::kFree, Terrain::kFree}};
  std::vector<GridAgent> agents{{{0, 0}, {0, 1}}, {{0, 1}, {0, 0}}};
  Policy SwapPolicy(const MarkovGame& game) const {
    std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
    const int locals[2] = {0, 1}, actions[2] = {kRight, kLeft};
    rows[game.EncodeState(locals)] = {{game.EncodeAction(actions), 1.0}};
    return Policy(game.num_joint_actions(), std::move(rows));
  }
};

TEST(PolicyExecutor, ASwapIsACollisionOnlyWhenAskedFor) {
  const Corridor c;
  const MarkovGame game = MakeGridGame(c.map, c.agents, 0.0, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  const PolicyExecutor executor(game, analysis, c.SwapPolicy(game));
  RolloutOptions options;
  options.episodes = 50;
  const SuccessEstimate paper = executor.Estimate(CommunicationModel::Full(), options);
  EXPECT_EQ(paper.successes, 50);
  options.swaps_collide = true;
  const SuccessEstimate physical = executor.Estimate(CommunicationModel::Full(), options);
  EXPECT_EQ(physical.successes, 0);
  EXPECT_EQ(physical.collisions, 50);
  EXPECT_EQ(physical.swaps, 50);
}

TEST(PolicyExecutor, TheTruthMovesByTheDynamicsTheAgentsImagineByTheGame) {
  // Planned with slip 0.5, executed without slip: the swap policy never
  // slips, so with swaps allowed every episode succeeds in one step.
  const Corridor c;
  const MarkovGame planned = MakeGridGame(c.map, c.agents, 0.5, CollisionRule::kSameCell);
  const MarkovGame exact = MakeGridGame(c.map, c.agents, 0.0, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(planned);
  const Policy policy = c.SwapPolicy(planned);
  RolloutOptions options;
  options.episodes = 2000;
  const SuccessEstimate slipping =
      PolicyExecutor(planned, analysis, policy).Estimate(CommunicationModel::Full(), options);
  const SuccessEstimate deterministic = PolicyExecutor(planned, analysis, policy, &exact)
                                            .Estimate(CommunicationModel::Full(), options);
  EXPECT_EQ(deterministic.successes, 2000);
  EXPECT_DOUBLE_EQ(deterministic.mean_steps, 1.0);
  // With slip 0.5 each agent moves as told with probability 1/2 per step.
  EXPECT_LT(slipping.successes, 1900);
  const MarkovGame other = MakeGridGame(GridMap{1, 3, std::vector<Terrain>(3, Terrain::kFree)},
                                        c.agents, 0.0, CollisionRule::kSameCell);
  EXPECT_THROW(PolicyExecutor(planned, analysis, policy, &other), std::invalid_argument);
}

}  // namespace
}  // namespace hush
