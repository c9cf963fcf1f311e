#include "planning/reach_avoid.h"

#include <gtest/gtest.h>

#include "planning/gridworld.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// 1 x 4 corridor:  S . W G  (water between start and goal) for one agent.
TEST(ReachAvoid, WaterCutsTheCorridor) {
  GridMap map{1, 4, {Terrain::kFree, Terrain::kFree, Terrain::kWater, Terrain::kFree}};
  const MarkovGame game = MakeGridGame(map, {{{0, 0}, {0, 3}}}, 0.1, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  // Every cell left of the water is in D'; the goal is T; water is D'.
  EXPECT_FALSE(analysis.can_reach_target[0]);
  EXPECT_FALSE(analysis.can_reach_target[1]);
  EXPECT_FALSE(analysis.can_reach_target[2]);
  EXPECT_TRUE(analysis.can_reach_target[3]);
  EXPECT_EQ(analysis.state_class[0], StateClass::kDeadEnd);
  EXPECT_TRUE(analysis.transient.empty());
}

// 2 x 3 grid, goal in a pocket behind a mountain reachable only from above.
TEST(ReachAvoid, MountainPocket) {
  // row 0: S . .
  // row 1: M G M    -> G reachable from (0,1) only
  GridMap map{2,
              3,
              {Terrain::kFree, Terrain::kFree, Terrain::kFree, Terrain::kMountain, Terrain::kFree,
               Terrain::kMountain}};
  const MarkovGame game = MakeGridGame(map, {{{0, 0}, {1, 1}}}, 0.05, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  EXPECT_EQ(analysis.state_class[0], StateClass::kTransient);
  EXPECT_EQ(analysis.state_class[1], StateClass::kTransient);
  EXPECT_EQ(analysis.state_class[2], StateClass::kTransient);
  EXPECT_EQ(analysis.state_class[4], StateClass::kTarget);
  EXPECT_EQ(analysis.state_class[3], StateClass::kUnreachable);  // mountain
  EXPECT_EQ(analysis.transient.size(), 3u);
}

// Two agents in a 1 x 2 corridor that must swap cells: a simultaneous swap is
// not a same-cell collision, so the start can reach T; with the adjacent rule
// the agents already collide.
TEST(ReachAvoid, SwapInCorridorNeedsTheRule) {
  GridMap map{1, 2, {Terrain::kFree, Terrain::kFree}};
  const MarkovGame game =
      MakeGridGame(map, {{{0, 0}, {0, 1}}, {{0, 1}, {0, 0}}}, 0.05, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  EXPECT_EQ(analysis.state_class[game.initial_state()], StateClass::kTransient);
  const MarkovGame strict =
      MakeGridGame(map, {{{0, 0}, {0, 1}}, {{0, 1}, {0, 0}}}, 0.05, CollisionRule::kAdjacent);
  EXPECT_EQ(AnalyzeReachAvoid(strict).state_class[strict.initial_state()], StateClass::kDeadEnd);
}

// 2 x 2 grid, the goal behind water on both sides except through a cell that
// only leads into water: D' contains states outside the avoid set.
TEST(ReachAvoid, DeadEndsOutsideTheAvoidSet) {
  // row 0: S W
  // row 1: W G   -> from S every move is water or staying; G unreachable.
  GridMap map{2, 2, {Terrain::kFree, Terrain::kWater, Terrain::kWater, Terrain::kFree}};
  const MarkovGame game = MakeGridGame(map, {{{0, 0}, {1, 1}}}, 0.05, CollisionRule::kSameCell);
  const ReachAvoidAnalysis analysis = AnalyzeReachAvoid(game);
  EXPECT_FALSE(game.IsAvoid(0));
  EXPECT_EQ(analysis.state_class[0], StateClass::kDeadEnd);
}

TEST(ReachAvoid, PaperMapHasNoDeadEndsBeyondTheAvoidSet) {
  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  for (int s : problem.analysis.absorbing) {
    if (problem.analysis.state_class[s] == StateClass::kDeadEnd) {
      EXPECT_TRUE(problem.game.IsAvoid(s)) << s;
    }
  }
  EXPECT_EQ(problem.analysis.transient.size(), 341u);
}

}  // namespace
}  // namespace hush
