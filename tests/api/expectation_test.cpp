#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "api/hush.h"

namespace hush {
namespace {

// Statistics with `successes` of `episodes` physics successes and the rest
// robot contacts; the grid the other way round.
WorldStatistics Made(long long successes, long long episodes) {
  WorldStatistics s;
  s.episodes = episodes;
  s.physics.episodes = episodes;
  s.physics.successes = successes;
  s.physics.contact = episodes - successes;
  s.grid.episodes = episodes;
  s.grid.successes = episodes - successes;
  s.grid.collisions = successes;
  return s;
}

TEST(ParseExpectation, ReadsMetricOperatorAndThreshold) {
  const Expectation e = ParseExpectation("success>=0.9");
  EXPECT_EQ(e.metric, "success");
  EXPECT_EQ(e.op, Expectation::Op::kAtLeast);
  EXPECT_EQ(e.threshold, 0.9);
  EXPECT_EQ(ParseExpectation(" collision_rate <= 0.02 ").op, Expectation::Op::kAtMost);
  EXPECT_EQ(ParseExpectation("collision_rate<0.02").op, Expectation::Op::kBelow);
  EXPECT_EQ(ParseExpectation("success.grid>0.5").op, Expectation::Op::kAbove);
  EXPECT_EQ(ParseExpectation("success.grid>0.5").metric, "success.grid");
}

TEST(ParseExpectation, RefusesWhatItCannotRead) {
  auto message = [](const char* text) {
    try {
      ParseExpectation(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("success=0.9").find("METRIC OP VALUE"), std::string::npos);
  EXPECT_NE(message("speed>=0.9").find("unknown metric `speed`; the metrics are success"),
            std::string::npos);
  EXPECT_NE(message("success>=1.5").find("between 0 and 1"), std::string::npos);
  EXPECT_NE(message("success>=nan").find("must be a number"), std::string::npos);
  EXPECT_NE(message("success>=").find("must be a number"), std::string::npos);
}

TEST(CheckExpectation, HoldsOnlyWhenTheWholeIntervalIsOnTheRightSide) {
  // 950 of 1000: Wilson 95% interval about [0.9347, 0.9619] (by hand: centre
  // (p + z^2 / 2n) / (1 + z^2 / n) = 0.94828, half-width 0.01352).
  const WorldStatistics s = Made(950, 1000);
  const Fraction f = FigureOf(s, "success");
  EXPECT_DOUBLE_EQ(f.value, 0.95);
  EXPECT_LT(f.low, 0.935);
  EXPECT_GT(f.low, 0.934);
  EXPECT_TRUE(Check(ParseExpectation("success>=0.93"), s).holds);
  EXPECT_FALSE(Check(ParseExpectation("success>=0.94"), s).holds);  // the estimate is above
  EXPECT_TRUE(Check(ParseExpectation("collision_rate<=0.07"), s).holds);
  EXPECT_FALSE(Check(ParseExpectation("collision_rate<=0.06"), s).holds);
  // The grid side of the same statistics is the mirror image.
  EXPECT_TRUE(Check(ParseExpectation("success.grid<=0.07"), s).holds);
  EXPECT_FALSE(Check(ParseExpectation("success.grid>=0.9"), s).holds);
  // Few episodes cannot show a tight bound, whatever their rate.
  EXPECT_FALSE(Check(ParseExpectation("success>=0.9"), Made(10, 10)).holds);
  EXPECT_TRUE(Check(ParseExpectation("success>=0.6"), Made(10, 10)).holds);
}

TEST(CheckExpectation, DescribesTheFigureAndTheVerdict) {
  const std::string text = Describe(Check(ParseExpectation("success>=0.94"), Made(950, 1000)));
  EXPECT_EQ(text, "success >= 0.94: 0.9500 [0.9347, 0.9619] of 1000 episodes: FAILS");
}

TEST(ParseComm, ReadsEveryModel) {
  EXPECT_EQ(ParseComm("full").link.kind, LinkModel::Kind::kPerfect);
  EXPECT_EQ(ParseComm("none").link.kind, LinkModel::Kind::kNever);
  const CommSetting b = ParseComm("bernoulli:0.3");
  EXPECT_EQ(b.link.kind, LinkModel::Kind::kBernoulli);
  EXPECT_EQ(b.link.probability, 0.3);
  EXPECT_EQ(ParseComm("loss:0.1").link.kind, LinkModel::Kind::kGeometricLoss);
  EXPECT_EQ(ParseComm("los", 4.0).link.range, 4.0);
  EXPECT_EQ(ParseComm("los:2.5", 4.0).link.range, 2.5);
  EXPECT_EQ(ParseComm("line_of_sight", 4.0).link, LinkModel::LineOfSight(4.0));
  for (const char* bad :
       {"", "radio", "full:1", "bernoulli", "bernoulli:1.5", "loss:x", "los:-1", "los:0"}) {
    EXPECT_THROW(ParseComm(bad), std::invalid_argument) << bad;
  }
}

// The world's own link keeps the spelling that tables and keys had.
TEST(WorldComm, SpellsTheWorldsLinkAsBefore) {
  WorldSpec world;
  EXPECT_EQ(WorldComm(world).text, "full");
  world.continuous.emplace();
  world.continuous->communication = LinkModel::LineOfSight(8.0);
  const CommSetting comm = WorldComm(world);
  EXPECT_EQ(comm.text, "los:8");
  EXPECT_EQ(comm.link, LinkModel::LineOfSight(8.0));
  world.continuous->communication = LinkModel::Bernoulli(0.25);
  EXPECT_EQ(WorldComm(world).text, "bernoulli:0.25");
}

}  // namespace
}  // namespace hush
