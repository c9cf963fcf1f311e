#include "abstraction/physics_slip.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "planning/gridworld.h"
#include "sim/world_file.h"

namespace hush {
namespace {

// A 1 x 3 continuous corridor with `extra` lines appended.
ContinuousSpec Corridor(const std::string& extra) {
  const std::string text =
      "bounds: {min: [0, 0], max: [3, 1]}\n"
      "robots:\n"
      "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [2, 0], max: [3, 1]}}}\n" +
      extra;
  return *ParseWorld(text, "w.yaml").continuous;
}

TEST(PhysicsGridSlip, IsTheGivenSlipUnlessThePhysicsHasItsOwnOrTheGridIsCalibrated) {
  const WorldSpec grid = ParseWorld("grid:\n  layout: |\n    S1 .  G1\n  slip: 0.2\n", "g.yaml");
  EXPECT_EQ(PhysicsGridSlip(ContinuousForm(grid)), 0.2);
  EXPECT_EQ(PhysicsGridSlip(Corridor("abstraction: {slip: 0.1}\n")), 0.1);
  EXPECT_EQ(PhysicsGridSlip(Corridor("abstraction: {slip: 0.1}\n"
                                     "physics: {disturbances: {velocity_noise: 0.1}}\n")),
            0.1);
  EXPECT_EQ(PhysicsGridSlip(Corridor("abstraction: {slip: 0.1}\n"
                                     "physics: {disturbances: {slip_probability: 0.1,"
                                     " slip_distance: 1}}\n")),
            0.0);
  EXPECT_EQ(PhysicsGridSlip(Corridor("")), 0.05);  // the default slip, given
  EXPECT_EQ(PhysicsGridSlip(Corridor("abstraction: {calibrate: {samples: 5}}\n")), 0.0);
}

TEST(PhysicsIsNoiseFree, DetectsAPhysicsWithoutTheSlipItsGridPlansFor) {
  // The condition to warn about: a given grid slip, a physics without any.
  const ContinuousSpec silent =
      Corridor("abstraction: {slip: 0.05}\nphysics: {disturbances: {slip_probability: 0}}\n");
  EXPECT_TRUE(PhysicsIsNoiseFree(silent));
  EXPECT_GT(silent.abstraction.slip, 0.0);
  // A given slip without a slip of the physics' own is the physics' too.
  EXPECT_FALSE(PhysicsIsNoiseFree(Corridor("abstraction: {slip: 0.05}\n")));
  EXPECT_TRUE(PhysicsIsNoiseFree(Corridor("abstraction: {slip: 0}\n")));
  // Each disturbance counts; a displacement needs a probability and a distance.
  const std::string given = "abstraction: {slip: 0.05}\nphysics: {disturbances: ";
  EXPECT_FALSE(PhysicsIsNoiseFree(Corridor(given + "{slip_probability: 0, velocity_noise: 0.1}}")));
  EXPECT_FALSE(PhysicsIsNoiseFree(
      Corridor(given + "{slip_probability: 0, push_probability: 0.1, push_speed: 0.1}}")));
  EXPECT_TRUE(
      PhysicsIsNoiseFree(Corridor(given + "{slip_probability: 0, push_probability: 0.1}}")));
  EXPECT_FALSE(PhysicsIsNoiseFree(Corridor(given + "{slip_probability: 0.1, slip_distance: 1}}")));
  EXPECT_TRUE(PhysicsIsNoiseFree(Corridor(given + "{slip_probability: 0.1}}")));
  // A calibrated world: noise-free physics, and a grid that knows it.
  EXPECT_TRUE(PhysicsIsNoiseFree(Corridor("abstraction: {calibrate: {samples: 5}}\n")));
  // The default slip is given, so the physics slips with it.
  EXPECT_FALSE(PhysicsIsNoiseFree(Corridor("")));
}

TEST(DrawTargetCell, DrawsTheGridsSlipOverTheOtherValidMoves) {
  // 2 x 3 map, a mountain at (0, 1): cell (0, 0) is a dead end (valid: down,
  // stay), cell (1, 1) has right, left, stay (up is the mountain).
  GridMap map{2,
              3,
              {Terrain::kFree, Terrain::kMountain, Terrain::kFree, Terrain::kFree, Terrain::kFree,
               Terrain::kFree}};
  const double slip = 0.3;
  const LocalMdp targets = MakeGridMdp(map, slip);
  RandomStream stream = RandomStream::For(9, 0);
  const int draws = 20000;
  for (const auto& [cell, action] :
       {std::pair{0, kDown}, std::pair{0, kRight}, std::pair{4, kRight}, std::pair{4, kStay}}) {
    std::map<int, int> seen;
    for (int k = 0; k < draws; ++k) ++seen[DrawTargetCell(targets, cell, action, stream)];
    double total = 0.0;
    for (const Successor& next : targets.Successors(cell, action)) {
      total += next.probability;
      const double p = next.probability;
      EXPECT_NEAR(static_cast<double>(seen[next.state]) / draws, p,
                  4.0 * std::sqrt(p * (1.0 - p) / draws))
          << "cell " << cell << " action " << action << " next " << next.state;
      seen.erase(next.state);
    }
    EXPECT_TRUE(seen.empty()) << "a draw outside the row's successors";
    EXPECT_NEAR(total, 1.0, 1e-12);
  }
  // The dead end: the slip keeps the robot in place, never into a wall.
  EXPECT_EQ(targets.Successors(0, kDown).size(), 2u);
}

TEST(DrawTargetCell, ARowOfOneSuccessorDrawsNothing) {
  GridMap map{1, 3, {Terrain::kFree, Terrain::kFree, Terrain::kFree}};
  const LocalMdp targets = MakeGridMdp(map, 0.0);
  RandomStream stream = RandomStream::For(1, 2);
  const RandomStream before = stream;
  EXPECT_EQ(DrawTargetCell(targets, 1, kRight, stream), 2);
  EXPECT_EQ(DrawTargetCell(targets, 1, kStay, stream), 1);
  RandomStream copy = before;
  EXPECT_EQ(stream.Uniform(), copy.Uniform());
  // An invalid action is a valid destination drawn uniformly: a draw.
  const int end = DrawTargetCell(targets, 0, kLeft, stream);
  EXPECT_TRUE(end == 0 || end == 1);
}

}  // namespace
}  // namespace hush
