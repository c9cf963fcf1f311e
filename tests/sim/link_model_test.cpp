#include "sim/link_model.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hush {
namespace {

TEST(LinkModel, ParsesEverySpelling) {
  EXPECT_EQ(ParseLinkModel("full"), LinkModel::Perfect());
  EXPECT_EQ(ParseLinkModel("none"), LinkModel::Never());
  EXPECT_EQ(ParseLinkModel("bernoulli:0.3"), LinkModel::Bernoulli(0.3));
  EXPECT_EQ(ParseLinkModel("loss:0.1"), LinkModel::GeometricLoss(0.1));
  EXPECT_EQ(ParseLinkModel("los"), LinkModel::LineOfSight(kDefaultLineOfSightRange));
  EXPECT_EQ(ParseLinkModel("los", 4.0), LinkModel::LineOfSight(4.0));
  EXPECT_EQ(ParseLinkModel("los:2.5", 4.0), LinkModel::LineOfSight(2.5));
  EXPECT_EQ(ParseLinkModel("line_of_sight", 4.0), LinkModel::LineOfSight(4.0));
  EXPECT_EQ(ParseLinkModel("line_of_sight:3"), LinkModel::LineOfSight(3.0));
}

TEST(LinkModel, RefusesWhatIsNotASpelling) {
  for (const char* bad : {"", "radio", "full:1", "none:", "bernoulli", "bernoulli:1.5", "loss:x",
                          "los:", "los:0", "los:-1", "los:inf", "los:nan", "los:1e300"}) {
    EXPECT_THROW(ParseLinkModel(bad), std::invalid_argument) << bad;
  }
}

TEST(LinkModel, AZeroOrNegativeRangeIsRefusedByName) {
  for (const std::string text : {"los:0", "los:-3"}) {
    try {
      ParseLinkModel(text);
      FAIL() << text << " was accepted";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("`" + text + "`: the range must be above 0 m"),
                std::string::npos)
          << error.what();
    }
  }
}

TEST(LinkModel, TheSpellingReadsBackToTheSameModel) {
  for (const LinkModel& model :
       {LinkModel::Perfect(), LinkModel::Never(), LinkModel::Bernoulli(0.1),
        LinkModel::Bernoulli(1.0 / 3.0), LinkModel::GeometricLoss(0.25),
        LinkModel::LineOfSight(8.0), LinkModel::LineOfSight(0.7)}) {
    EXPECT_EQ(ParseLinkModel(LinkSpelling(model), 99.0), model) << LinkSpelling(model);
  }
  // The spellings of tables and keys, as they were before the type.
  EXPECT_EQ(LinkSpelling(LinkModel::Bernoulli(0.5)), "bernoulli:0.5");
  EXPECT_EQ(LinkSpelling(LinkModel::LineOfSight(4.0)), "los:4");
  // The shortest spelling that reads back, as a user writes it.
  EXPECT_EQ(LinkSpelling(LinkModel::Bernoulli(0.3)), "bernoulli:0.3");
  EXPECT_EQ(LinkSpelling(LinkModel::GeometricLoss(0.1)), "loss:0.1");
}

TEST(LinkModel, DescriptionsForPeople) {
  EXPECT_EQ(LinkDescription(LinkModel::Perfect()), "full");
  EXPECT_EQ(LinkDescription(LinkModel::Never()), "none");
  EXPECT_EQ(LinkDescription(LinkModel::Bernoulli(0.5)), "bernoulli q = 0.5");
  EXPECT_EQ(LinkDescription(LinkModel::GeometricLoss(0.1)), "loss p = 0.1");
  EXPECT_EQ(LinkDescription(LinkModel::LineOfSight(10.0)), "los 10 m");
  EXPECT_EQ(LinkKindName(LinkModel::Kind::kLineOfSight), "los");
}

TEST(LinkModel, SimplestNamesTheDegenerateRandomLinks) {
  EXPECT_EQ(Simplest(LinkModel::Bernoulli(0.0)), LinkModel::Perfect());
  EXPECT_EQ(Simplest(LinkModel::Bernoulli(1.0)), LinkModel::Never());
  EXPECT_EQ(Simplest(LinkModel::GeometricLoss(0.0)), LinkModel::Perfect());
  EXPECT_EQ(Simplest(LinkModel::GeometricLoss(1.0)), LinkModel::Never());
  EXPECT_EQ(Simplest(LinkModel::Bernoulli(0.5)), LinkModel::Bernoulli(0.5));
  EXPECT_EQ(Simplest(LinkModel::LineOfSight(3.0)), LinkModel::LineOfSight(3.0));
}

TEST(LinkModel, CheckRefusesProbabilitiesAndRangesOutside) {
  EXPECT_NO_THROW(CheckLinkModel(LinkModel::LineOfSight(1.0)));
  EXPECT_THROW(CheckLinkModel(LinkModel::Bernoulli(1.5)), std::invalid_argument);
  EXPECT_THROW(CheckLinkModel(LinkModel::LineOfSight(0.0)), std::invalid_argument);
  EXPECT_THROW(CheckLinkModel(LinkModel::LineOfSight(-2.0)), std::invalid_argument);
}

}  // namespace
}  // namespace hush
