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

TEST(GridGame, CentreDistanceRuleFollowsTheDiscs) {
  // 3 x 3 open grid of 1 m x 2 m cells (width x height); agents of radius
  // 0.3 and 0.45 m, 0.3 m margin: threshold 1.05 m. A column neighbour is
  // 1 m away (collides), a row neighbour 2 m (does not), a diagonal sqrt(5).
  const GridMap map{3, 3, std::vector<Terrain>(9, Terrain::kFree)};
  const std::vector<GridAgent> agents = {{{0, 0}, {2, 2}}, {{2, 2}, {0, 0}}};
  const CollisionModel model{.rule = CollisionRule::kCentreDistance,
                             .cell_width = 1.0,
                             .cell_height = 2.0,
                             .radius = {0.3, 0.45},
                             .min_separation = 0.3};
  const MarkovGame game =
      MakeGridGame(map, agents, {MakeGridMdp(map, 0.1), MakeGridMdp(map, 0.1)}, model);
  auto cause = [&](int a, int b) {
    const int locals[2] = {a, b};
    return game.avoid_cause(game.EncodeState(locals));
  };
  EXPECT_EQ(cause(4, 4), AvoidCause::kCollision);  // same cell
  EXPECT_EQ(cause(4, 5), AvoidCause::kCollision);  // next column, 1 m
  EXPECT_EQ(cause(4, 3), AvoidCause::kCollision);
  EXPECT_EQ(cause(4, 1), AvoidCause::kNone);  // next row, 2 m
  EXPECT_EQ(cause(4, 8), AvoidCause::kNone);  // diagonal
  // A smaller margin keeps only the same cell: 0.3 + 0.45 + 0.2 = 0.95 m < 1 m.
  CollisionModel narrow = model;
  narrow.min_separation = 0.2;
  const MarkovGame loose =
      MakeGridGame(map, agents, {MakeGridMdp(map, 0.1), MakeGridMdp(map, 0.1)}, narrow);
  const int next_column[2] = {4, 5};
  EXPECT_FALSE(loose.IsAvoid(loose.EncodeState(next_column)));
  const int same_cell[2] = {4, 4};
  EXPECT_TRUE(loose.IsAvoid(loose.EncodeState(same_cell)));
}

TEST(GridGame, NoSwapRuleAddsTheNeighboursWhereASwapBegins) {
  // The geometry of CentreDistanceRuleFollowsTheDiscs with the 0.2 m margin,
  // under which centre distance alone sees the same cell only.
  const GridMap map{3, 3, std::vector<Terrain>(9, Terrain::kFree)};
  const std::vector<GridAgent> agents = {{{0, 0}, {2, 2}}, {{2, 2}, {0, 0}}};
  CollisionModel model{.rule = CollisionRule::kNoSwap,
                       .cell_width = 1.0,
                       .cell_height = 2.0,
                       .radius = {0.3, 0.45},
                       .min_separation = 0.2};
  const LocalMdp mdp = MakeGridMdp(map, 0.1);
  const MarkovGame game = MakeGridGame(map, agents, {mdp, mdp}, model);
  auto collide = [&](int a, int b) {
    const int locals[2] = {a, b};
    return game.avoid_cause(game.EncodeState(locals)) == AvoidCause::kCollision;
  };
  EXPECT_TRUE(collide(4, 4));
  EXPECT_TRUE(collide(4, 5));   // next column
  EXPECT_TRUE(collide(4, 1));   // next row, 2 m away: a swap could begin here
  EXPECT_FALSE(collide(4, 8));  // diagonal: no single step swaps it
  EXPECT_FALSE(collide(0, 2));  // two columns apart
  // A margin that reaches two columns (2 m): centre distance adds what it adds.
  model.min_separation = 1.3;
  const MarkovGame wide = MakeGridGame(map, agents, {mdp, mdp}, model);
  const int two_columns[2] = {0, 2};
  EXPECT_TRUE(wide.IsAvoid(wide.EncodeState(two_columns)));
  EXPECT_THROW(MakeGridGame(map, agents, 0.1, CollisionRule::kNoSwap), std::invalid_argument);
}

TEST(GridGame, CentreDistanceRuleNeedsItsGeometry) {
  const GridMap map{1, 3, std::vector<Terrain>(3, Terrain::kFree)};
  const std::vector<GridAgent> agents = {{{0, 0}, {0, 2}}, {{0, 2}, {0, 0}}};
  EXPECT_THROW(MakeGridGame(map, agents, 0.1, CollisionRule::kCentreDistance),
               std::invalid_argument);
  const LocalMdp mdp = MakeGridMdp(map, 0.1);
  CollisionModel model{.rule = CollisionRule::kCentreDistance, .radius = {0.25}};
  EXPECT_THROW(MakeGridGame(map, agents, {mdp, mdp}, model), std::invalid_argument);
  model.radius = {0.25, 0.25};
  model.cell_width = 0.0;
  EXPECT_THROW(MakeGridGame(map, agents, {mdp, mdp}, model), std::invalid_argument);
  EXPECT_THROW(MakeGridGame(map, agents, {mdp}, CollisionModel{}), std::invalid_argument);
  const LocalMdp small = MakeGridMdp(GridMap{1, 2, std::vector<Terrain>(2, Terrain::kFree)}, 0.1);
  EXPECT_THROW(MakeGridGame(map, agents, {mdp, small}, CollisionModel{}), std::invalid_argument);
}

TEST(GridGame, PrebuiltMdpsGiveTheSameGameAsTheSlip) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  const LocalMdp local = MakeGridMdp(problem.map, 0.05);
  for (CollisionRule rule : {CollisionRule::kSameCell, CollisionRule::kAdjacent}) {
    const MarkovGame a = MakeGridGame(problem.map, problem.agents, 0.05, rule);
    const MarkovGame b =
        MakeGridGame(problem.map, problem.agents, {local, local}, CollisionModel{.rule = rule});
    ASSERT_EQ(a.num_joint_states(), b.num_joint_states());
    EXPECT_EQ(a.initial_state(), b.initial_state());
    for (int s = 0; s < a.num_joint_states(); ++s) {
      ASSERT_EQ(a.IsTarget(s), b.IsTarget(s)) << s;
      ASSERT_EQ(a.avoid_cause(s), b.avoid_cause(s)) << s;
    }
  }
}

TEST(GridDestination, MovesStayOnTheMapAndOffMountains) {
  // Paper map: (3, 2) has mountains above and below; (3, 0) is on the left edge.
  const GridMap map = PaperMap();
  EXPECT_EQ(GridDestination(map, 3 * 5 + 2, kRight), 3 * 5 + 3);
  EXPECT_EQ(GridDestination(map, 3 * 5 + 2, kUp), -1);
  EXPECT_EQ(GridDestination(map, 3 * 5 + 2, kDown), -1);
  EXPECT_EQ(GridDestination(map, 3 * 5 + 2, kStay), 3 * 5 + 2);
  EXPECT_EQ(GridDestination(map, 3 * 5 + 0, kLeft), -1);
  EXPECT_EQ(GridDestination(map, 3 * 5 + 0, kUp), 2 * 5 + 0);
  EXPECT_EQ(GridDestination(map, 0 * 5 + 4, kUp), -1);
}

}  // namespace
}  // namespace hush
