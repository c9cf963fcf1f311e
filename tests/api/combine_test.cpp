// An evaluation split into episode ranges and joined by Combine gives the
// figures of one run: the way `mpirun hush evaluate` and sweeps split work.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "api/hush.h"

namespace {

const std::string kWorld = std::string(HUSH_SOURCE_DIR) + "/worlds/paper_two_agent.yaml";

hush::WorldStatistics Range(long long first, long long episodes, const std::string& comm) {
  hush::EvaluationRequest request;
  request.policy = "baseline";
  request.comm = comm;
  request.first_episode = first;
  request.episodes = episodes;
  request.seed = 3;
  request.threads = 2;
  return hush::EvaluateWorld(kWorld, request);
}

TEST(Combine, RangesJoinedGiveTheFiguresOfOneRun) {
  for (const std::string comm : {"none", "bernoulli:0.5"}) {
    const hush::WorldStatistics whole = Range(0, 150, comm);
    std::vector<hush::WorldStatistics> parts;
    parts.push_back(Range(0, 40, comm));
    parts.push_back(Range(40, 1, comm));
    parts.push_back(Range(41, 109, comm));
    const hush::WorldStatistics joined = hush::Combine(std::move(parts));
    EXPECT_EQ(joined.episodes, 150);
    EXPECT_EQ(joined.first_episode, 0);
    EXPECT_EQ(joined.physics_episodes, whole.physics_episodes) << comm;
    EXPECT_EQ(joined.physics, whole.physics) << comm;
    EXPECT_EQ(joined.grid, whole.grid) << comm;
    // Not trivially equal: the episodes differ in outcome.
    EXPECT_GT(whole.physics.successes, 0);
    EXPECT_LT(whole.physics.successes, whole.episodes);
  }
}

TEST(Combine, ALaterRangeIsNotTheFirstOneAgain) {
  const hush::WorldStatistics first = Range(0, 60, "none");
  const hush::WorldStatistics later = Range(60, 60, "none");
  EXPECT_NE(first.physics_episodes, later.physics_episodes);
}

TEST(Combine, RefusesPartsThatDoNotFit) {
  EXPECT_THROW(hush::Combine({}), std::invalid_argument);
  std::vector<hush::WorldStatistics> gap;
  gap.push_back(Range(0, 5, "none"));
  gap.push_back(Range(6, 5, "none"));
  EXPECT_THROW(hush::Combine(std::move(gap)), std::invalid_argument);
  std::vector<hush::WorldStatistics> other;
  other.push_back(Range(0, 5, "none"));
  other.push_back(Range(5, 5, "full"));
  EXPECT_THROW(hush::Combine(std::move(other)), std::invalid_argument);
}

}  // namespace
