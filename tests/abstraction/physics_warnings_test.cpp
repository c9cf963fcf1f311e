// The warnings of a physics evaluation beside its grid: each fires exactly
// past its threshold, names where and suggests its fix.
#include "abstraction/physics_warnings.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/fixture.h"

namespace hush {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

ClosedLoopStatistics Physics(long long episodes, long long successes, long long swaps = 0) {
  ClosedLoopStatistics s;
  s.episodes = episodes;
  s.successes = successes;
  s.rate = static_cast<double>(successes) / static_cast<double>(episodes);
  WilsonInterval(successes, episodes, s.ci_low, s.ci_high);
  s.swap_contacts = swaps;
  s.contact = swaps;
  return s;
}

SuccessEstimate Grid(long long episodes, long long successes) {
  SuccessEstimate g;
  g.episodes = episodes;
  g.successes = successes;
  g.rate = static_cast<double>(successes) / static_cast<double>(episodes);
  WilsonInterval(successes, episodes, g.ci_low, g.ci_high);
  return g;
}

TEST(TooManySwapContacts, AboveOnePercentOfTheEpisodes) {
  EXPECT_FALSE(TooManySwapContacts(Physics(1000, 900, 10)));
  EXPECT_TRUE(TooManySwapContacts(Physics(1000, 900, 11)));
  EXPECT_FALSE(TooManySwapContacts(ClosedLoopStatistics{}));
}

TEST(PhysicsBelowGrid, WhenTheIntervalsDoNotOverlap) {
  const ClosedLoopStatistics physics = Physics(300, 240);  // 0.80 [0.75, 0.84]
  const SuccessEstimate close = Grid(10000, 8300);         // overlaps
  ASSERT_LE(close.ci_low, physics.ci_high);
  EXPECT_FALSE(PhysicsBelowGrid(physics, close));
  const SuccessEstimate far = Grid(10000, 9000);
  ASSERT_GT(far.ci_low, physics.ci_high);
  EXPECT_TRUE(PhysicsBelowGrid(physics, far));
  // The physics above the grid is no warning of this kind.
  EXPECT_FALSE(PhysicsBelowGrid(Physics(10000, 9500), Grid(300, 240)));
}

TEST(PolicyWarnings, OnePerKindListingTheLinksItConcerns) {
  const std::vector<LinkFigures> links = {
      {"full", Physics(300, 290), Grid(10000, 9700)},           // fine
      {"none", Physics(300, 240, 21), Grid(10000, 9000)},       // swaps and below
      {"q = 0.5", Physics(300, 240, 3), Grid(10000, 9000)},     // below only
      {"q = 0.9", Physics(1000, 900, 11), Grid(10000, 9000)}};  // swaps only
  const std::vector<std::string> warnings =
      PolicyWarnings("pi_base", links, /*planned_with_swaps=*/false);
  ASSERT_EQ(warnings.size(), 2u);
  const std::string& swaps = warnings[0];
  EXPECT_TRUE(Contains(swaps, "pi_base: the robots touched while swapping cells")) << swaps;
  EXPECT_TRUE(Contains(swaps, "with link none (21 of 300, 7.0%), q = 0.9 (11 of 1000, 1.1%):"))
      << swaps;
  EXPECT_FALSE(Contains(swaps, "q = 0.5")) << swaps;
  EXPECT_TRUE(Contains(swaps, "`same_cell_or_swap`")) << swaps;
  EXPECT_TRUE(Contains(swaps, "`collision:`")) << swaps;
  const std::string& below = warnings[1];
  EXPECT_TRUE(Contains(below, "pi_base: the physics succeeds less than the grid")) << below;
  EXPECT_TRUE(Contains(below, "with link none (physics 0.800 [")) << below;
  EXPECT_TRUE(Contains(below, "q = 0.5 (physics 0.800 [")) << below;
  EXPECT_TRUE(Contains(below, "grid 0.900 [")) << below;
  EXPECT_FALSE(Contains(below, "full (")) << below;
  EXPECT_FALSE(Contains(below, "q = 0.9")) << below;
  for (const char* named :
       {"collision rule", "slip", "calibration", "--calibrate", "same_cell_or_swap"}) {
    EXPECT_TRUE(Contains(below, named)) << named << ": " << below;
  }
  EXPECT_TRUE(PolicyWarnings("pi_MD", {links[0]}, false).empty());
  // Planned with swaps as collisions: the swaps are in the grid's figures, so
  // they are no warning, and the rule to suggest is a margin.
  const std::vector<std::string> planned = PolicyWarnings("pi_base", links, true);
  ASSERT_EQ(planned.size(), 1u);
  EXPECT_TRUE(Contains(planned[0], "the physics succeeds less than the grid")) << planned[0];
  EXPECT_TRUE(Contains(planned[0], "`no_swap`")) << planned[0];
  EXPECT_FALSE(Contains(planned[0], "same_cell_or_swap")) << planned[0];
}

// Where most failed episodes end in water, the warning says so first and
// points at the terrain the grid does not see; contact failures keep the
// collision rule's sentence alone.
TEST(PolicyWarnings, BelowTheGridNamesTheFailureMostEpisodesEndIn) {
  ClosedLoopStatistics wet = Physics(300, 100);
  wet.water = 190;
  wet.timeout = 10;
  const std::vector<std::string> warnings =
      PolicyWarnings("pi_MD", {{"none", wet, Grid(10000, 9200)}}, true);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(Contains(warnings[0], "Most failed physics episodes end in water (190 of 200)"))
      << warnings[0];
  EXPECT_TRUE(Contains(warnings[0], "coverage_threshold")) << warnings[0];
  EXPECT_TRUE(Contains(warnings[0], "Other causes")) << warnings[0];
  ClosedLoopStatistics stuck = Physics(300, 100);
  stuck.stuck = 150;
  stuck.water = 50;
  EXPECT_TRUE(Contains(PolicyWarnings("pi_MD", {{"none", stuck, Grid(10000, 9200)}}, true)[0],
                       "end stuck or out of time (150 of 200)"));
  const ClosedLoopStatistics bumped = Physics(300, 240, 60);  // every failure a contact
  const std::string contact =
      PolicyWarnings("pi_MD", {{"none", bumped, Grid(10000, 9200)}}, true)[0];
  EXPECT_FALSE(Contains(contact, "Most failed")) << contact;
  EXPECT_TRUE(Contains(contact, "Likely causes")) << contact;
}

TEST(NoiseFreePhysicsWarning, ContinuousWorldWithoutDisturbancesBesideSlip) {
  // paper_two_agent_continuous with a physics slip of its own, 0, and no
  // other disturbance, beside the abstraction's slip 0.05.
  WorldSpec world = LoadWorld(testing::WorldPath("paper_two_agent_continuous"));
  world.continuous->own_slip = true;
  const GridAbstraction still = BuildGridAbstraction(world);
  ASSERT_GT(still.slip, 0.0);
  const auto warning = NoiseFreePhysicsWarning(still);
  ASSERT_TRUE(warning);
  EXPECT_TRUE(Contains(*warning, "slip 0.05")) << *warning;
  EXPECT_TRUE(Contains(*warning, "disturbances:")) << *warning;
  EXPECT_TRUE(Contains(*warning, "`slip: 0`")) << *warning;
  // Without a slip of its own the physics slips as the grid says.
  EXPECT_FALSE(NoiseFreePhysicsWarning(testing::LoadAbstraction("paper_two_agent_continuous")));
  // ridge_crossing has disturbances; a grid world's physics gets its slip.
  EXPECT_FALSE(NoiseFreePhysicsWarning(testing::LoadAbstraction("ridge_crossing")));
  EXPECT_FALSE(NoiseFreePhysicsWarning(testing::LoadAbstraction("paper_two_agent")));
  // A slip of 0 on both sides is consistent.
  WorldSpec exact = LoadWorld(testing::WorldPath("paper_two_agent_continuous"));
  exact.continuous->abstraction.slip = 0.0;
  EXPECT_FALSE(NoiseFreePhysicsWarning(BuildGridAbstraction(exact)));
  // Velocity noise alone is a disturbance.
  WorldSpec noisy = LoadWorld(testing::WorldPath("paper_two_agent_continuous"));
  noisy.continuous->physics.disturbances.velocity_noise = 0.05;
  EXPECT_FALSE(NoiseFreePhysicsWarning(BuildGridAbstraction(noisy)));
}

}  // namespace
}  // namespace hush
