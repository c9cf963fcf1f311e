// ClosedLoopEpisodeRun driven from outside, as the Python environment drives
// it: RunEpisode is its loop, given actions and held velocities move the
// robots, and an ended episode stays ended.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/physics_slip.h"
#include "tests/fixture.h"

namespace hush {
namespace {

class EpisodeRun : public ::testing::Test {
 protected:
  EpisodeRun()
      : problem_(testing::LoadAbstraction("paper_two_agent")),
        policy_(UniformPolicy(problem_.game, problem_.analysis.transient)),
        loop_(problem_.physics.physics, problem_.cells, problem_.map, problem_.game,
              problem_.analysis, policy_, PhysicsGridSlip(problem_.physics)) {}

  GridAbstraction problem_;
  Policy policy_;
  ClosedLoop loop_;
  ClosedLoopOptions options_{.max_epochs = 40, .stuck_epochs = 5};
};

TEST_F(EpisodeRun, StepsLikeRunEpisode) {
  const LinkModel link = LinkModel::Bernoulli(0.5);
  for (std::uint64_t e = 0; e < 5; ++e) {
    ClosedLoopEpisodeRun run(loop_, link, options_, e);
    while (!run.Observe()) {
      run.Decide();
      run.Move();
    }
    EXPECT_EQ(run.Result(), loop_.RunEpisode(link, options_, e)) << "episode " << e;
  }
}

TEST_F(EpisodeRun, HoldingStillIsStuckAfterStuckEpochs) {
  ClosedLoopEpisodeRun run(loop_, LinkModel::Perfect(), options_, 0);
  const std::array<int, 2> stay{kStay, kStay};
  while (!run.Observe()) {
    EXPECT_TRUE(run.ExchangeLinks());
    run.SetActions(stay);
    run.Move();
  }
  // `stay` slips as the grid's slip says, so the cells may change before.
  EXPECT_EQ(run.outcome(), ClosedLoopOutcome::kStuck);
  EXPECT_GE(run.Result().epochs, options_.stuck_epochs);
  EXPECT_LT(run.Result().epochs, options_.max_epochs);
  EXPECT_TRUE(run.Observe());  // stays over
}

TEST_F(EpisodeRun, RefusesActionsThatAreNotGridActions) {
  ClosedLoopEpisodeRun run(loop_, LinkModel::Perfect(), options_, 0);
  ASSERT_FALSE(run.Observe());
  run.ExchangeLinks();
  const std::array<int, 2> bad{kStay, kNumGridActions};
  EXPECT_THROW(run.SetActions(bad), std::invalid_argument);
  EXPECT_THROW(run.SetActions(std::array<int, 1>{kStay}), std::invalid_argument);
}

TEST_F(EpisodeRun, HeldVelocitiesAreClippedToTheSpeedLimit) {
  ClosedLoopEpisodeRun run(loop_, LinkModel::Perfect(), options_, 0);
  ASSERT_FALSE(run.Observe());
  const Vec2 start = run.world().Position(RobotId{0});
  const double v_max = problem_.physics.physics.robots[0].limits.max_speed;
  const std::array<Vec2, 2> velocities{Vec2{0.0, 10.0 * v_max}, Vec2{}};
  run.MoveAtVelocities(velocities);
  EXPECT_NEAR(run.world().Velocity(RobotId{0}).y, v_max, 1e-6);
  EXPECT_NEAR(run.world().Velocity(RobotId{0}).x, 0.0, 1e-6);
  const Vec2 moved = run.world().Position(RobotId{0}) - start;
  EXPECT_LT(moved.y, v_max * run.epoch_duration() + 1e-6);
  EXPECT_GT(moved.y, 0.5 * v_max * run.epoch_duration());
  EXPECT_EQ(Length(run.world().Velocity(RobotId{1})), 0.0);
  EXPECT_EQ(run.epoch(), 1);
}

}  // namespace
}  // namespace hush
