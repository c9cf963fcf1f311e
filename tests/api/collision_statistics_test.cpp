// Collision statistics of worlds/paper_two_agent.yaml, written as a user of
// hush writes them: only the public API (api/hush.h), a world file, and
// expectations. 2,000 physics episodes per policy and link; where the two
// sides are compared, the grid runs on transitions calibrated in the physics,
// so both see the same robots.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "api/hush.h"

namespace {

const std::string kWorld = std::string(HUSH_SOURCE_DIR) + "/worlds/paper_two_agent.yaml";

// 2,000 episodes of `policy` under `comm`; with `calibrate`, the grid side
// moves by transitions calibrated in the physics (200 trials per cell and
// action). Each run once per test program.
const hush::WorldStatistics& Episodes(const std::string& policy, const std::string& comm,
                                      bool calibrate = false) {
  static std::map<std::string, hush::WorldStatistics> runs;
  const std::string key = policy + "/" + comm + (calibrate ? "/calibrated" : "");
  if (!runs.contains(key)) {
    hush::EvaluationRequest request;
    request.policy = policy;
    request.comm = comm;
    request.episodes = 2000;
    request.seed = 1;
    if (calibrate) request.calibrate = 200;
    runs.emplace(key, hush::EvaluateWorld(kWorld, request));
  }
  return runs.at(key);
}

TEST(PaperTwoAgent, WithoutCommunicationTheBaselineFailsAtLeastTwiceAsOftenAsPiMd) {
  const hush::Fraction base = hush::FigureOf(Episodes("baseline", "none"), "failure_rate");
  const hush::Fraction md = hush::FigureOf(Episodes("min_dependency", "none"), "failure_rate");
  // Interval against interval: the least the baseline fails is at least twice
  // the most pi_MD fails.
  EXPECT_GE(base.low, 2.0 * md.high) << "baseline " << base.value << ", pi_MD " << md.value;
}

TEST(PaperTwoAgent, WithFullCommunicationBothSucceedAtLeast95Percent) {
  const hush::Expectation expectation = hush::ParseExpectation("success>=0.95");
  for (const char* policy : {"baseline", "min_dependency"}) {
    const hush::ExpectationResult result = hush::Check(expectation, Episodes(policy, "full"));
    EXPECT_TRUE(result.holds) << policy << ": " << hush::Describe(result);
  }
}

TEST(PaperTwoAgent, PhysicsSuccessAgreesWithTheCalibratedGridWithin005) {
  for (const char* policy : {"baseline", "min_dependency"}) {
    for (const char* comm : {"none", "full"}) {
      const hush::WorldStatistics& s = Episodes(policy, comm, true);
      const double physics = hush::FigureOf(s, "success").value;
      const double grid = hush::FigureOf(s, "success.grid").value;
      EXPECT_LE(std::abs(physics - grid), 0.05)
          << policy << ", comm " << comm << ": physics " << physics << ", grid " << grid;
    }
  }
}

TEST(PaperTwoAgent, PiMdKeepsTheRobotsApartWithoutCommunication) {
  // The physics slips as the grid does (to another valid move), so pi_MD's
  // robots collide about as often as on the grid, whose own figure is 0.0135
  // [0.0093, 0.0196] of 2,000 episodes: 0.03 is above that interval.
  const hush::WorldStatistics& s = Episodes("min_dependency", "none");
  for (const char* text : {"success>=0.9", "collision_rate<=0.03", "swap_rate<0.01"}) {
    const hush::ExpectationResult result = hush::Check(hush::ParseExpectation(text), s);
    EXPECT_TRUE(result.holds) << hush::Describe(result);
  }
  // And the baseline does not: its robots meet in the one valley.
  const hush::ExpectationResult base =
      hush::Check(hush::ParseExpectation("collision_rate<=0.03"), Episodes("baseline", "none"));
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
