#include "planning/imaginary_play.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "planning/gridworld.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/samplers.h"

namespace hush {
namespace {

constexpr int kCols = 3;
int Cell(int row, int col) { return row * kCols + col; }

// Two agents on an open 3x3 grid and a policy, with the pieces ImaginaryPlay needs.
struct Team {
  Team(GridAgent first, GridAgent second, double slip)
      : game(MakeGridGame(GridMap{3, 3, std::vector<Terrain>(9, Terrain::kFree)}, {first, second},
                          slip, CollisionRule::kSameCell)),
        analysis(AnalyzeReachAvoid(game)),
        transitions(game) {}

  // Every transient state takes the joint action of (first, second) locally.
  void SetDeterministicPolicy(int first, int second) {
    SetPolicy([&](int) { return std::vector<PolicyEntry>{{Joint(first, second), 1.0}}; });
  }
  // Every transient state mixes all joint actions with weights 1, 2, 3, ...
  void SetMixedPolicy() {
    SetPolicy([&](int) {
      std::vector<PolicyEntry> row;
      const int n = game.num_joint_actions();
      for (int a = 0; a < n; ++a) row.push_back({a, 2.0 * (a + 1) / (n * (n + 1.0))});
      return row;
    });
  }
  template <typename Row>
  void SetPolicy(Row row_of) {
    std::vector<std::vector<PolicyEntry>> rows(game.num_joint_states());
    for (int s : analysis.transient) rows[s] = row_of(s);
    policy = Policy(game.num_joint_actions(), rows);
    sampler.emplace(game, analysis, policy);
  }
  int Joint(int first, int second) const {
    return first * game.action_stride(0) + second * game.action_stride(1);
  }
  ImaginaryPlay Play(BelievedEnd end) const {
    return ImaginaryPlay(game, analysis, *sampler, transitions, end);
  }

  MarkovGame game;
  ReachAvoidAnalysis analysis;
  LocalTransitionSampler transitions;
  Policy policy;
  std::optional<JointPolicySampler> sampler;
};

// One step of `play` with every draw from `random`.
std::array<int, 2> Step(ImaginaryPlay& play, std::array<int, 2> observed, bool link_up,
                        RandomStream& random) {
  std::array<RandomStream*, 2> streams = {&random, &random};
  std::array<int, 2> actions{};
  play.Step(observed, link_up, random, streams, actions);
  return actions;
}

TEST(ImaginaryPlay, LinkUpTakesTheJointPolicysDrawAtTheTrueState) {
  Team team({{0, 0}, {2, 2}}, {{2, 0}, {0, 2}}, 0.05);
  team.SetMixedPolicy();
  ImaginaryPlay play = team.Play(BelievedEnd::kResample);
  const std::array<int, 2> start = {Cell(0, 0), Cell(2, 0)};
  play.Reset(start);
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    RandomStream random = RandomStream::For(seed, 0);
    RandomStream expected_stream = random;
    const std::array<int, 2> observed = {Cell(seed % 3, 0), Cell(1, 1 + seed % 2)};
    const int expected = team.sampler->Sample(team.game.EncodeState(observed), expected_stream);
    const std::array<int, 2> actions = Step(play, observed, true, random);
    EXPECT_EQ(actions[0], team.game.LocalAction(expected, 0));
    EXPECT_EQ(actions[1], team.game.LocalAction(expected, 1));
    EXPECT_EQ(random.state(), expected_stream.state()) << "one draw, from the team stream";
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(play.joint_action(i), expected);
      for (int j = 0; j < 2; ++j) EXPECT_EQ(play.belief(i, j), observed[j]);
    }
  }
}

TEST(ImaginaryPlay, LinkDownImaginesTeammatesFromTheSharedStateNotTheTrueOne) {
  // No slip: an imagined teammate moves exactly by its part of the action.
  Team team({{0, 0}, {2, 2}}, {{2, 0}, {0, 2}}, 0.0);
  team.SetDeterministicPolicy(kRight, kUp);
  ImaginaryPlay play = team.Play(BelievedEnd::kUniform);
  play.Reset(std::array<int, 2>{Cell(0, 0), Cell(2, 0)});
  RandomStream random(1);
  const std::array<int, 2> agreed = Step(play, {Cell(0, 0), Cell(2, 0)}, true, random);
  EXPECT_EQ(agreed, (std::array<int, 2>{kRight, kUp}));
  // The world pushed agent 1 left of where the agreed action sends it.
  const std::array<int, 2> truth = {Cell(0, 1), Cell(2, 0)};
  Step(play, truth, false, random);
  // Agent 0 imagines agent 1 one row up from its shared state, not the truth.
  EXPECT_EQ(play.belief(0, 1), Cell(1, 0));
  EXPECT_EQ(play.belief(0, 0), truth[0]);
  EXPECT_EQ(play.imagined_joint_state(0),
            team.game.EncodeState(std::array{Cell(0, 1), Cell(1, 0)}));
  // Agent 1 imagines agent 0 one column right of (0, 0): (0, 1).
  EXPECT_EQ(play.belief(1, 0), Cell(0, 1));
  EXPECT_EQ(play.belief(1, 1), truth[1]);
  // A third step without the link advances the imagination again.
  Step(play, {Cell(0, 2), Cell(2, 1)}, false, random);
  EXPECT_EQ(play.belief(0, 1), Cell(0, 0));
  EXPECT_EQ(play.belief(1, 0), Cell(0, 2));
}

TEST(ImaginaryPlay, LinkDownActsOnEachAgentsOwnBelief) {
  Team team({{0, 0}, {2, 2}}, {{2, 0}, {0, 2}}, 0.3);
  // pi's local action of agent i depends on where agent i believes its teammate is.
  team.SetPolicy([&](int s) {
    const int first = team.game.LocalState(s, 1) % 2 == 0 ? kRight : kDown;
    const int second = team.game.LocalState(s, 0) % 2 == 0 ? kUp : kLeft;
    return std::vector<PolicyEntry>{{team.Joint(first, second), 1.0}};
  });
  ImaginaryPlay play = team.Play(BelievedEnd::kUniform);
  play.Reset(std::array<int, 2>{Cell(0, 0), Cell(2, 0)});
  RandomStream random = RandomStream::For(3, 0);
  std::array<int, 2> truth = {Cell(0, 0), Cell(2, 0)};
  std::array<int, 2> actions = Step(play, truth, true, random);
  int disagreements = 0;
  for (int t = 0; t < 400; ++t) {
    for (int i = 0; i < 2; ++i) {
      truth[i] = team.transitions.Sample(i, truth[i], actions[i], random);
    }
    if (team.analysis.IsAbsorbing(team.game.EncodeState(truth))) {
      truth = {Cell(0, 0), Cell(2, 0)};
      actions = Step(play, truth, true, random);
      continue;
    }
    actions = Step(play, truth, false, random);
    for (int i = 0; i < 2; ++i) {
      const int imagined = play.imagined_joint_state(i);
      EXPECT_EQ(team.game.LocalState(imagined, i), truth[i]);
      if (team.analysis.IsAbsorbing(imagined)) continue;
      const int expected = team.policy.Row(imagined)[0].action;
      EXPECT_EQ(play.joint_action(i), expected);
      EXPECT_EQ(actions[i], team.game.LocalAction(expected, i));
      if (play.belief(i, 1 - i) != truth[1 - i]) ++disagreements;
    }
  }
  EXPECT_GT(disagreements, 0) << "slip makes imagined teammates drift from the truth";
}

TEST(ImaginaryPlay, BeliefsResetToTheTrueStatesOnReconnection) {
  Team team({{0, 0}, {2, 2}}, {{2, 0}, {0, 2}}, 0.0);
  team.SetDeterministicPolicy(kRight, kUp);
  ImaginaryPlay play = team.Play(BelievedEnd::kUniform);
  play.Reset(std::array<int, 2>{Cell(0, 0), Cell(2, 0)});
  RandomStream random(5);
  Step(play, {Cell(0, 0), Cell(2, 0)}, true, random);
  Step(play, {Cell(1, 1), Cell(2, 2)}, false, random);
  ASSERT_NE(play.belief(0, 1), Cell(2, 2));
  const std::array<int, 2> now = {Cell(1, 2), Cell(2, 2)};
  Step(play, now, true, random);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) EXPECT_EQ(play.belief(i, j), now[j]);
  }
}

// Agent 0 reaches its goal; agent 1 is pushed back, but agent 0 imagines it at
// its goal too: agent 0 believes the team done while the episode goes on.
struct BelievedDone {
  BelievedDone() : team({{0, 0}, {0, 1}}, {{2, 0}, {2, 1}}, 0.0) {
    team.SetDeterministicPolicy(kRight, kRight);
  }
  int FirstAgentsAction(BelievedEnd end, std::uint64_t seed) const {
    ImaginaryPlay play = team.Play(end);
    play.Reset(std::array<int, 2>{Cell(0, 0), Cell(2, 0)});
    RandomStream random = RandomStream::For(seed, 0);
    Step(play, {Cell(0, 0), Cell(2, 0)}, true, random);
    const std::array<int, 2> actions = Step(play, {Cell(0, 1), Cell(2, 0)}, false, random);
    EXPECT_TRUE(team.game.IsTarget(play.imagined_joint_state(0)));
    return actions[0];
  }
  Team team;
};

TEST(ImaginaryPlay, BelievedTargetHoldsPositionUnderStayAndResample) {
  const BelievedDone world;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_EQ(world.FirstAgentsAction(BelievedEnd::kStay, seed), kStay);
    EXPECT_EQ(world.FirstAgentsAction(BelievedEnd::kResample, seed), kStay);
  }
}

TEST(ImaginaryPlay, BelievedEndUnderUniformActsUniformly) {
  const BelievedDone world;
  constexpr int n = 5000;
  std::array<int, kNumGridActions> counts{};
  for (std::uint64_t seed = 0; seed < n; ++seed) {
    ++counts[world.FirstAgentsAction(BelievedEnd::kUniform, seed)];
  }
  // Four standard deviations of a binomial count with p = 1/5.
  for (int count : counts) EXPECT_NEAR(count, n / 5.0, 4.0 * std::sqrt(n * 0.2 * 0.8));
}

TEST(ImaginaryPlay, ResampleReimaginesAnImaginedCollision) {
  // Agent 0 moves right to (0, 1); agent 1's imagined left move from (0, 2)
  // lands on (0, 1) half of the time (slip 0.5): an imagined collision.
  Team team({{0, 0}, {2, 2}}, {{0, 2}, {2, 0}}, 0.5);
  team.SetDeterministicPolicy(kRight, kLeft);
  int imagined_collisions = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    int imagined[2];
    for (BelievedEnd end : {BelievedEnd::kUniform, BelievedEnd::kResample}) {
      ImaginaryPlay play = team.Play(end);
      play.Reset(std::array<int, 2>{Cell(0, 0), Cell(0, 2)});
      RandomStream random = RandomStream::For(seed, 1);
      Step(play, {Cell(0, 0), Cell(0, 2)}, true, random);
      Step(play, {Cell(0, 1), Cell(0, 2)}, false, random);
      imagined[end == BelievedEnd::kResample] = play.imagined_joint_state(0);
    }
    if (team.analysis.state_class[imagined[0]] != StateClass::kDeadEnd) {
      EXPECT_EQ(imagined[1], imagined[0]) << "no dead end, nothing to re-imagine";
      continue;
    }
    ++imagined_collisions;
    EXPECT_NE(team.analysis.state_class[imagined[1]], StateClass::kDeadEnd);
    EXPECT_EQ(team.game.LocalState(imagined[1], 0), Cell(0, 1));
  }
  EXPECT_GT(imagined_collisions, 50);
}

}  // namespace
}  // namespace hush
