// Collision statistics of worlds/paper_two_agent.yaml, written as a user of
// hush writes them: only the public API (api/hush.h), a world file, and
// expectations. 2,000 physics episodes per policy and link; the grid figures
// run on transitions calibrated in the physics (200 trials per cell and
// action), so both sides see the same robots.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "api/hush.h"

namespace {

const std::string kWorld = std::string(HUSH_SOURCE_DIR) + "/worlds/paper_two_agent.yaml";

hush::WorldStatistics Evaluate(const std::string& policy, const std::string& comm) {
  hush::EvaluationRequest request;
  request.policy = policy;
  request.comm = comm;
  request.episodes = 2000;
  request.seed = 1;
  request.calibrate = 200;
  return hush::EvaluateWorld(kWorld, request);
}

class PaperTwoAgent : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    for (const char* policy : {"baseline", "min_dependency"}) {
      for (const char* comm : {"none", "full"}) {
        runs_.emplace(std::string(policy) + "/" + comm, Evaluate(policy, comm));
      }
    }
  }
  static const hush::WorldStatistics& Run(const std::string& policy, const std::string& comm) {
    return runs_.at(policy + "/" + comm);
  }
  static inline std::map<std::string, hush::WorldStatistics> runs_;
};

TEST_F(PaperTwoAgent, WithoutCommunicationTheBaselineFailsAtLeastTwiceAsOftenAsPiMd) {
  const hush::Fraction base = hush::FigureOf(Run("baseline", "none"), "failure_rate");
  const hush::Fraction md = hush::FigureOf(Run("min_dependency", "none"), "failure_rate");
  // Interval against interval: the least the baseline fails is at least twice
  // the most pi_MD fails.
  EXPECT_GE(base.low, 2.0 * md.high) << "baseline " << base.value << ", pi_MD " << md.value;
}

TEST_F(PaperTwoAgent, WithFullCommunicationBothSucceedAtLeast95Percent) {
  const hush::Expectation expectation = hush::ParseExpectation("success>=0.95");
  for (const char* policy : {"baseline", "min_dependency"}) {
    const hush::ExpectationResult result = hush::Check(expectation, Run(policy, "full"));
    EXPECT_TRUE(result.holds) << policy << ": " << hush::Describe(result);
  }
}

TEST_F(PaperTwoAgent, PhysicsSuccessAgreesWithTheCalibratedGridWithin005) {
  for (const char* policy : {"baseline", "min_dependency"}) {
    for (const char* comm : {"none", "full"}) {
      const hush::WorldStatistics& s = Run(policy, comm);
      const double physics = hush::FigureOf(s, "success").value;
      const double grid = hush::FigureOf(s, "success.grid").value;
      EXPECT_LE(std::abs(physics - grid), 0.05)
          << policy << ", comm " << comm << ": physics " << physics << ", grid " << grid;
    }
  }
}

TEST_F(PaperTwoAgent, PiMdKeepsTheRobotsApartWithoutCommunication) {
  const hush::WorldStatistics& s = Run("min_dependency", "none");
  for (const char* text : {"success>=0.9", "collision_rate<=0.02", "swap_rate<0.01"}) {
    const hush::ExpectationResult result = hush::Check(hush::ParseExpectation(text), s);
    EXPECT_TRUE(result.holds) << hush::Describe(result);
  }
  // And the baseline does not: its robots meet in the one valley.
  const hush::ExpectationResult base =
      hush::Check(hush::ParseExpectation("collision_rate<=0.02"), Run("baseline", "none"));
  EXPECT_FALSE(base.holds) << hush::Describe(base);
}

TEST(CollisionStatistics, ASeedGivesTheSameStatisticsOnOneAndTwoThreads) {
  hush::EvaluationRequest request;
  request.policy = "baseline";
  request.comm = "bernoulli:0.5";
  request.episodes = 300;
  request.seed = 11;
  request.threads = 1;
  const hush::WorldStatistics one = hush::EvaluateWorld(kWorld, request);
  request.threads = 2;
  const hush::WorldStatistics two = hush::EvaluateWorld(kWorld, request);
  for (const hush::MetricInfo& metric : hush::ExpectationMetrics()) {
    EXPECT_EQ(hush::FigureOf(one, metric.name).count, hush::FigureOf(two, metric.name).count)
        << metric.name;
  }
  EXPECT_EQ(one.physics.contacts_per_episode, two.physics.contacts_per_episode);
  EXPECT_EQ(one.physics.closest_gap.median, two.physics.closest_gap.median);
  EXPECT_EQ(one.physics.mean_time_to_goal, two.physics.mean_time_to_goal);
  EXPECT_EQ(one.grid.mean_steps, two.grid.mean_steps);
  // Another seed gives other episodes.
  request.seed = 12;
  const hush::WorldStatistics other = hush::EvaluateWorld(kWorld, request);
  EXPECT_NE(other.physics.mean_time_to_goal, one.physics.mean_time_to_goal);
}

}  // namespace
