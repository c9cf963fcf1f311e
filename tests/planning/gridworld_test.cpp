#include "planning/gridworld.h"

#include <gtest/gtest.h>

#include <map>

#include "tests/fixture.h"

namespace hush {
namespace {

GridMap PaperMap() { return testing::LoadAbstraction("paper_two_agent").map; }

double Probability(const LocalMdp& mdp, int s, int a, int next) {
  double p = 0.0;
  for (const Successor& x : mdp.Successors(s, a)) {
    if (x.state == next) p += x.probability;
  }
  return p;
}

TEST(GridMdp, EveryRowSumsToOne) {
  for (double slip : {0.0, 0.05, 0.3}) {
    const LocalMdp mdp = MakeGridMdp(PaperMap(), slip);
    for (int s = 0; s < mdp.num_states(); ++s) {
      for (int a = 0; a < mdp.num_actions(); ++a) {
        double sum = 0.0;
        for (const Successor& x : mdp.Successors(s, a)) sum += x.probability;
        EXPECT_NEAR(sum, 1.0, 1e-12) << "state " << s << " action " << a;
      }
    }
  }
}

TEST(GridMdp, SlipSpreadsOverOtherValidMoves) {
  // Cell (3, 2) in the paper map: up (2, 2) and down (4, 2) are mountains, so
  // the valid moves are right, left and stay.
  const GridMap map = PaperMap();
  const LocalMdp mdp = MakeGridMdp(map, 0.05);
  const int cell = 3 * 5 + 2;
  EXPECT_NEAR(Probability(mdp, cell, kRight, 3 * 5 + 3), 0.95, 1e-15);
  EXPECT_NEAR(Probability(mdp, cell, kRight, 3 * 5 + 1), 0.025, 1e-15);
  EXPECT_NEAR(Probability(mdp, cell, kRight, cell), 0.025, 1e-15);
  EXPECT_NEAR(Probability(mdp, cell, kRight, 4 * 5 + 2), 0.0, 1e-15);
  // Down is into a mountain: not valid, spread uniformly over the 3 valid moves.
  for (int next : {3 * 5 + 3, 3 * 5 + 1, cell}) {
    EXPECT_NEAR(Probability(mdp, cell, kDown, next), 1.0 / 3, 1e-15);
    EXPECT_NEAR(Probability(mdp, cell, kUp, next), 1.0 / 3, 1e-15);
  }
  // Cell (3, 0): valid right, up, down, stay (left is off the map).
  const int edge = 3 * 5;
  EXPECT_NEAR(Probability(mdp, edge, kUp, 2 * 5), 0.95, 1e-15);
  EXPECT_NEAR(Probability(mdp, edge, kUp, edge), 0.05 / 3, 1e-15);
  EXPECT_NEAR(Probability(mdp, edge, kLeft, 4 * 5), 0.25, 1e-15);
  // Corner (4, 4): valid moves up, left, stay.
  const int corner = 4 * 5 + 4;
  EXPECT_NEAR(Probability(mdp, corner, kStay, corner), 0.95, 1e-15);
  EXPECT_NEAR(Probability(mdp, corner, kStay, 3 * 5 + 4), 0.025, 1e-15);
  EXPECT_NEAR(Probability(mdp, corner, kRight, corner), 1.0 / 3, 1e-15);
}

TEST(GridGame, ClassifiesTargetCollisionAndWater) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  const MarkovGame& game = problem.game;
  const int goals[2] = {4 * 5 + 3, 4 * 5 + 1};
  EXPECT_TRUE(game.IsTarget(game.EncodeState(goals)));
  const int same[2] = {7, 7};
  EXPECT_EQ(game.avoid_cause(game.EncodeState(same)), AvoidCause::kCollision);
  const int wet[2] = {0, 12 + 1};
  EXPECT_EQ(game.avoid_cause(game.EncodeState(wet)), AvoidCause::kWater);
  // Mixed radix, agent 0 most significant.
  const int locals[2] = {3, 7};
  EXPECT_EQ(game.EncodeState(locals), 3 * 25 + 7);
  EXPECT_EQ(game.initial_state(), (4 * 5 + 0) * 25 + (4 * 5 + 4));
  EXPECT_EQ(game.LocalAction(3 * 5 + 4, 0), 3);
  EXPECT_EQ(game.LocalAction(3 * 5 + 4, 1), 4);
}

TEST(GridGame, AdjacentRuleAddsNeighbourCollisions) {
  GridMap map{1, 3, {Terrain::kFree, Terrain::kFree, Terrain::kFree}};
  const MarkovGame same =
      MakeGridGame(map, {{{0, 0}, {0, 2}}, {{0, 2}, {0, 0}}}, 0.1, CollisionRule::kSameCell);
  const MarkovGame adjacent =
      MakeGridGame(map, {{{0, 0}, {0, 2}}, {{0, 2}, {0, 0}}}, 0.1, CollisionRule::kAdjacent);
  const int neighbours[2] = {0, 1};
  EXPECT_FALSE(same.IsAvoid(same.EncodeState(neighbours)));
  EXPECT_TRUE(adjacent.IsAvoid(adjacent.EncodeState(neighbours)));
}

}  // namespace
}  // namespace hush
