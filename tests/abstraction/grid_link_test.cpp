#include "abstraction/grid_link.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "sim/world_file.h"

namespace hush {
namespace {

// 1 m cells, row 0 at the top: a mountain between the starts' row ends.
constexpr const char* kRock = R"(grid:
  layout: |
    S1 M  G1
    S2 .  G2
)";

// Whether the grid's model has the link up with agent 0 in cell `a` and
// agent 1 in cell `b` (cells numbered row * 3 + col).
bool Up(const CommunicationModel& model, const GridAbstraction& problem, int a, int b) {
  const std::vector<int> cells = {a, b};
  const std::vector<int> states = {problem.game.EncodeState(cells)};
  return model.availability(states, {});
}

TEST(GridCommunication, LineOfSightIsBetweenTheCellCentres) {
  const GridAbstraction problem = BuildGridAbstraction(ParseWorld(kRock, "rock.yaml"));
  const CommunicationModel far = GridCommunication(LinkModel::LineOfSight(10.0), problem);
  ASSERT_EQ(far.kind, CommunicationModel::Kind::kCustom);
  EXPECT_TRUE(Up(far, problem, 0, 3));   // one above the other
  EXPECT_FALSE(Up(far, problem, 0, 2));  // the mountain between
  EXPECT_TRUE(Up(far, problem, 3, 5));   // along the open bottom row
  const CommunicationModel near = GridCommunication(LinkModel::LineOfSight(1.2), problem);
  EXPECT_TRUE(Up(near, problem, 0, 3));   // 1 m apart
  EXPECT_FALSE(Up(near, problem, 0, 4));  // sqrt(2) m apart
}

TEST(GridCommunication, TheOtherModelsAreThemselves) {
  const GridAbstraction problem = BuildGridAbstraction(ParseWorld(kRock, "rock.yaml"));
  EXPECT_EQ(GridCommunication(LinkModel::Perfect(), problem).kind, CommunicationModel::Kind::kFull);
  EXPECT_EQ(GridCommunication(LinkModel::Never(), problem).kind, CommunicationModel::Kind::kNever);
  const CommunicationModel q = GridCommunication(LinkModel::Bernoulli(0.3), problem);
  EXPECT_EQ(q.kind, CommunicationModel::Kind::kBernoulli);
  EXPECT_EQ(q.probability, 0.3);
  const CommunicationModel p = GridCommunication(LinkModel::GeometricLoss(0.2), problem);
  EXPECT_EQ(p.kind, CommunicationModel::Kind::kGeometricLoss);
  EXPECT_EQ(p.probability, 0.2);
  EXPECT_THROW(GridCommunication(LinkModel::LineOfSight(0.0), problem), std::invalid_argument);
}

}  // namespace
}  // namespace hush
