#include "abstraction/grid_abstraction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>

#include "planning/memory_estimate.h"
#include "planning/transient_program.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// Five robots on the open 4x4 grid: 3125 joint actions and up to 16 * 15 *
// 14 * 13 * 12 = 524,160 transient joint states.
constexpr const char* kFiveOn4x4 = R"(grid:
  layout: |
    S1 .  S5 S2
    .  G1 G2 .
    .  G4 G3 G5
    S4 .  .  S3
)";

// The estimate in a refusal ("would need about 253 GB of memory"), in bytes.
double NeededBytes(const std::string& message) {
  std::smatch match;
  if (!std::regex_search(message, match, std::regex("would need about ([0-9.e+]+) GB"))) return 0;
  return std::stod(match[1]) * 1e9;
}

TEST(GridAbstraction, GameTooLargeForMemoryIsRefusedWithTheEstimate) {
  const WorldSpec world = ParseWorld(kFiveOn4x4, "five.yaml");
  GridAbstractionOptions options;
  options.memory_limit = 8e9;
  try {
    BuildGridAbstraction(world, options);
    ADD_FAILURE() << "five robots on 4x4 were accepted under an 8 GB limit";
  } catch (const WorldError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("five.yaml:3: the synthesis on this grid game would need about", 0), 0u)
        << message;
    EXPECT_NE(message.find("5 agents: up to 524160 transient joint states x 3125 joint actions"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("the limit is 8 GB"), std::string::npos) << message;
    // At least pi_MD's rows over every joint action and their alias tables
    // (20 bytes a transient state-action pair; the CCP itself streams).
    EXPECT_GE(NeededBytes(message), 20.0 * 524160.0 * 3125.0) << message;
    EXPECT_NEAR(NeededBytes(message), EstimateSynthesisBytes(world), 0.01 * NeededBytes(message));
  }
}

// The open cells a refusal offers ("5 robots on at most 9 open cells"), or 0.
int OfferedOpenCells(const std::string& message) {
  const size_t at = message.find("robots on at most ");
  return at == std::string::npos ? 0 : std::stoi(message.substr(at + 18));
}

TEST(GridAbstraction, ARefusalSaysWhatWouldFitAndItFits) {
  GridAbstractionOptions options;
  options.memory_limit = 8e9;
  std::string message;
  try {
    BuildGridAbstraction(ParseWorld(kFiveOn4x4, "five.yaml"), options);
  } catch (const WorldError& e) {
    message = e.what();
  }
  const std::string fewer = "; what would fit: 4 robots on this map, or 5 robots on at most ";
  ASSERT_NE(message.find(fewer), std::string::npos) << message;
  EXPECT_NE(message.find(" open cells (this map has 16)"), std::string::npos) << message;
  // Four robots on the map fit under the same limit.
  EXPECT_NO_THROW(BuildGridAbstraction(
      ParseWorld("grid:\n  layout: |\n    S1 .  .  S2\n    .  G1 G2 .\n    .  G4 G3 .\n"
                 "    S4 .  .  S3\n",
                 "four.yaml"),
      options));
  // Five robots on the open cells offered fit too, and one more does not.
  const int cells = OfferedOpenCells(message);
  ASSERT_GE(cells, 5) << message;
  ASSERT_LT(cells, 16) << message;
  auto five_on = [](int open) {
    std::string row = "S1G2 S2G3 S3G4 S4G5 S5G1";
    for (int k = 5; k < open; ++k) row += " .";
    return ParseWorld("grid:\n  layout: |\n    " + row + "\n", "row.yaml");
  };
  // One row of open cells has fewer moves than the map, so it fits at least as well.
  EXPECT_NO_THROW(BuildGridAbstraction(five_on(cells), options)) << message;
  EXPECT_GT(EstimateSynthesisBytes(five_on(cells + 2)), EstimateSynthesisBytes(five_on(cells)));
}

TEST(GridAbstraction, AMapWithTooManyCellsIsOfferedASmallerOneThatFits) {
  // Five robots on an open 7 x 7 map: 49^5 joint states, mountains count.
  std::string layout = "grid:\n  layout: |\n    S1G2 S2G3 S3G4 S4G5 S5G1 . .\n";
  for (int row = 1; row < 7; ++row) layout += "    . . . . . . .\n";
  GridAbstractionOptions options;
  options.memory_limit = 8e9;
  std::string message;
  try {
    BuildGridAbstraction(ParseWorld(layout, "open.yaml"), options);
  } catch (const WorldError& e) {
    message = e.what();
  }
  const std::string offer = "5 robots on a map of at most ";
  const size_t at = message.find(offer);
  ASSERT_NE(at, std::string::npos) << message;
  const int cells = std::stoi(message.substr(at + offer.size()));
  const size_t open_at = message.find("included, at most ", at);
  ASSERT_NE(open_at, std::string::npos) << message;
  const int open = std::stoi(message.substr(open_at + 18));
  EXPECT_NE(message.find("(this map has 49 cells, 49 open)"), std::string::npos) << message;
  ASSERT_GE(open, 5) << message;
  ASSERT_LE(open, cells) << message;
  // A map of that many cells in one row, `open` of them open, is accepted.
  std::string row = "S1G2 S2G3 S3G4 S4G5 S5G1";
  for (int k = 5; k < cells; ++k) row += k < open ? " ." : " M";
  EXPECT_NO_THROW(BuildGridAbstraction(
      ParseWorld("grid:\n  layout: |\n    " + row + "\n", "row.yaml"), options))
      << message;
}

// Four robots on an open 8 m x 6 m world with `abstraction` as given.
WorldSpec FourOnOpenGround(const std::string& abstraction) {
  return ParseWorld(
      "bounds: {min: [0, 0], max: [8, 6]}\n"
      "robots:\n"
      "  - {name: a, radius: 0.25, start: [0.5, 0.5], goal: {box: {min: [7, 5], max: [8, 6]}}}\n"
      "  - {name: b, radius: 0.25, start: [7.5, 0.5], goal: {box: {min: [0, 5], max: [1, 6]}}}\n"
      "  - {name: c, radius: 0.25, start: [0.5, 5.5], goal: {box: {min: [7, 0], max: [8, 1]}}}\n"
      "  - {name: d, radius: 0.25, start: [7.5, 5.5], goal: {box: {min: [0, 0], max: [1, 1]}}}\n"
      "abstraction: " +
          abstraction + "\n",
      "open.yaml");
}

TEST(GridAbstraction, ARefusedContinuousWorldIsOfferedFewerCellsThatFit) {
  GridAbstractionOptions options;
  options.memory_limit = 8e9;
  std::string message;
  try {
    BuildGridAbstraction(FourOnOpenGround("{cell_size: 1.0}"), options);
  } catch (const WorldError& e) {
    message = e.what();
  }
  const std::string offer = "(this map has 48 of 6 x 8 cells: try abstraction rows: ";
  const size_t at = message.find(offer);
  ASSERT_NE(at, std::string::npos) << message;
  const int rows = std::stoi(message.substr(at + offer.size()));
  const size_t cols_at = message.find("cols: ", at);
  ASSERT_NE(cols_at, std::string::npos) << message;
  const int cols = std::stoi(message.substr(cols_at + 6));
  EXPECT_LT(rows * cols, 48) << message;
  const std::string fewer =
      "{rows: " + std::to_string(rows) + ", cols: " + std::to_string(cols) + "}";
  EXPECT_NO_THROW(BuildGridAbstraction(FourOnOpenGround(fewer), options)) << message;
}

TEST(GridAbstraction, GameTooLargeForIntIndicesIsRefused) {
  // Eight agents on a free 3x3 grid: 9^8 joint states (below the joint-state
  // limit), but 9! / 1! * 5^8 transient state-action pairs exceed 2^31.
  const WorldSpec world = ParseWorld(
      "grid:\n  layout: |\n    S1G2 S2G3 S3G4\n    S4G5 S5G6 S6G7\n    S7G8 S8G1 .\n", "w.yaml");
  GridAbstractionOptions options;
  options.memory_limit = 8e9;  // what fits instead depends on it
  try {
    BuildGridAbstraction(world, options);
    ADD_FAILURE() << "eight agents on 3x3 were accepted";
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()),
              "w.yaml:3: the grid game is too large for 32-bit indices (8 agents: up to 362880 "
              "transient joint states x 390625 joint actions); what would fit: 5 robots on this "
              "map");
  }
}

TEST(GridAbstraction, TooManyJointStatesAreRefused) {
  // Three agents on 20 x 20: 400^3 = 6.4e7 joint states.
  std::string layout = "grid:\n  layout: |\n";
  for (int row = 0; row < 20; ++row) {
    std::string cells = row == 0 ? "S1 S2 S3 G1 G2 G3" : ". . . . . .";
    for (int col = 6; col < 20; ++col) cells += " .";
    layout += "    " + cells + "\n";
  }
  GridAbstractionOptions options;
  // What fits instead is then bound by the joint states (368^3 < 5e7 < 369^3)
  // and the indices: 259 * 258 * 257 * 5^3 transient state-action pairs are
  // below 2^31, 260 * 259 * 258 * 5^3 not.
  options.memory_limit = 1e15;
  try {
    BuildGridAbstraction(ParseWorld(layout, "w.yaml"), options);
    ADD_FAILURE() << "6.4e7 joint states were accepted";
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()),
              "w.yaml:3: the joint state space has 6.4e+07 states; at most 5e7 are supported; "
              "what would fit: 2 robots on this map, or 3 robots on a map of at most 368 cells, "
              "mountains and water included, at most 259 of them open (this map has 400 cells, "
              "400 open)");
  }
}

TEST(GridAbstraction, ShippedWorldsFitAndTheirTransientStatesAreBounded) {
  for (const auto& entry : std::filesystem::directory_iterator(testing::SourceDir() / "worlds")) {
    const WorldSpec world = LoadWorld(entry.path());
    if (world.grid.rows == 0) continue;  // continuous only: abstracted from its geometry
    const GridAbstraction problem = BuildGridAbstraction(world);
    // The estimate counts at least the tables of the actual transient states
    // (a large game's CCP streams, but pi_MD's rows and their alias tables
    // hold 20 bytes a pair).
    const double per_pair = IsLargeGame(problem.game, problem.analysis) ? 20.0 : 24.0;
    const double tables = per_pair * static_cast<double>(problem.analysis.transient.size()) *
                          problem.game.num_joint_actions();
    EXPECT_GE(EstimateSynthesisBytes(world), tables) << entry.path();
    EXPECT_LE(EstimateSynthesisBytes(world), DefaultMemoryLimit()) << entry.path();
  }
}

TEST(GridAbstraction, EstimateIsAboveTheMeasuredPeakAndNotFarAbove) {
  // Measured maximum resident sets (bench/RESULTS.md), all on two threads:
  // the bench on paper_three_agent_5x5, multi-start included, 111 MB (dense);
  // on four_agent_4x4 (streamed) `hush synthesize` with five starts 751 MB,
  // ccp_bench's one CCP without the report 212 MB (1 MB = 1e6 bytes, from
  // /usr/bin/time's kilobytes of 1024 bytes).
  const double three_agents =
      EstimateSynthesisBytes(LoadWorld(testing::WorldPath("paper_three_agent_5x5")), 2);
  EXPECT_GE(three_agents, 111e6);
  EXPECT_LE(three_agents, 2.0 * 111e6);
  WorldSpec world = LoadWorld(testing::WorldPath("four_agent_4x4"));
  const double all_starts = EstimateSynthesisBytes(world, 2);
  EXPECT_GE(all_starts, 751e6);
  EXPECT_LE(all_starts, 2.0 * 751e6);
  world.synthesis.multistart = false;
  const double one_start = EstimateSynthesisBytes(world, 2);
  EXPECT_GE(one_start, 212e6);
  EXPECT_LE(one_start, all_starts);
  // four_agent_crossing_7x7, `hush synthesize` with five starts: 1.67 GB.
  const double crossing =
      EstimateSynthesisBytes(LoadWorld(testing::WorldPath("four_agent_crossing_7x7")), 2);
  EXPECT_GE(crossing, 1.67e9);
  EXPECT_LE(crossing, 2.0 * 1.67e9);
}

// The world-file error BuildGridAbstraction gives for `text`, without the
// file name, or "".
std::string CheckError(const std::string& text) {
  try {
    BuildGridAbstraction(ParseWorld(text, "world.yaml"));
  } catch (const WorldError& e) {
    return std::string(e.what()).substr(e.file().string().size());
  }
  return "";
}

TEST(GridAbstractionChecks, ShippedWorldsLoad) {
  for (const char* name : {"paper_two_agent", "paper_three_agent"}) {
    const GridAbstraction problem = testing::LoadAbstraction(name);
    EXPECT_GE(problem.game.num_agents(), 2);
  }
}

TEST(GridAbstractionChecks, StartInAMountain) {
  EXPECT_EQ(CheckError("grid:\n  layout: |\n    . M .\n    . . .\n  agents:\n"
                       "    - {start: [0, 1], goal: [1, 1]}\n"),
            ":6: agent 1 starts in a mountain");
  EXPECT_EQ(CheckError("grid:\n  layout: |\n    . W .\n    . . .\n  agents:\n"
                       "    - {start: [0, 0], goal: [0, 1]}\n"),
            ":6: agent 1 has its goal in water");
  EXPECT_EQ(
      CheckError("grid:\n  layout: |\n    . . .\n  agents:\n    - {start: [0, 0], goal: [3, 1]}\n"),
      ":5: grid.agents[1].goal [3, 1] is outside the 1 x 3 grid");
}

TEST(GridAbstractionChecks, StartWalledInByMountains) {
  EXPECT_EQ(CheckError("grid:\n  layout: |\n    S1 M  G2\n    M  .  .\n    G1 .  S2\n"),
            ":5: agent 1's goal is unreachable from its start (mountains and water block it)");
}

TEST(GridAbstractionChecks, GoalUnreachableBehindWater) {
  EXPECT_EQ(CheckError("grid:\n  layout: |\n    S1 W  G1\n    W  W  .\n    G2 .  S2\n"),
            ":3: agent 1's goal is unreachable from its start (mountains and water block it)");
}

TEST(GridAbstractionChecks, TwoAgentsWithOneGoal) {
  EXPECT_EQ(CheckError("grid:\n  layout: |\n    S1 G1G2 S2\n"),
            ":3: agent 2 has the same goal as agent 1");
}

TEST(GridAbstractionChecks, AContinuousWorldOfThePaperMapGivesThePaperGame) {
  // paper_two_agent_continuous: the paper's map as polygons, same cells,
  // slip and rule; its game is the grid world's, state for state.
  const GridAbstraction grid = testing::LoadAbstraction("paper_two_agent");
  const GridAbstraction drawn =
      BuildGridAbstraction(LoadWorld(testing::WorldPath("paper_two_agent_continuous")));
  ASSERT_EQ(drawn.game.num_joint_states(), grid.game.num_joint_states());
  EXPECT_EQ(drawn.map.terrain, grid.map.terrain);
  EXPECT_EQ(drawn.game.initial_state(), grid.game.initial_state());
  for (int s = 0; s < grid.game.num_joint_states(); ++s) {
    ASSERT_EQ(drawn.game.IsTarget(s), grid.game.IsTarget(s)) << s;
    ASSERT_EQ(drawn.game.avoid_cause(s), grid.game.avoid_cause(s)) << s;
  }
  EXPECT_EQ(drawn.analysis.state_class, grid.analysis.state_class);
  // The coverage behind the classes: every cell on its side of 0.5.
  for (size_t c = 0; c < drawn.map.terrain.size(); ++c) {
    EXPECT_EQ(drawn.map.terrain[c] == Terrain::kMountain, drawn.mountain_coverage[c] >= 0.5) << c;
  }
}

TEST(GridAbstractionChecks, CalibratedSlipGivesEachBodyItsOwnMatrix) {
  // lake_bridge with ridge_crossing's robots added: three robots, two bodies
  // (lake_bridge's two differ in radius and limits; the third is like the first).
  WorldSpec world = LoadWorld(testing::WorldPath("lake_bridge"));
  RobotSpec third = world.continuous->physics.robots[0];
  third.name = "third";
  third.start = {5.5, 0.5};
  world.continuous->physics.robots.push_back(third);
  world.continuous->goals.push_back(Circle{{0.5, 3.5}, 0.3});
  world.continuous->robot_marks.push_back(world.continuous->robot_marks[0]);
  GridAbstractionOptions options;
  options.calibrate = CalibrationOptions{.trials = 8, .seed = 3};
  const GridAbstraction problem = BuildGridAbstraction(world, options);
  ASSERT_EQ(problem.calibration.size(), 3u);
  EXPECT_TRUE(std::isnan(problem.slip));
  EXPECT_EQ(problem.calibration[0].trials, 8);
  EXPECT_EQ(problem.collision.rule, CollisionRule::kSameCellOrSwap);
  EXPECT_EQ(problem.collision.radius, (std::vector<double>{0.25, 0.2, 0.25}));
  // The shared body's calibration is the same run.
  auto flat = [](const SlipCalibration& c) {
    std::vector<int> numbers;
    for (const auto& row : c.counts) {
      for (const CellCount& n : row) numbers.insert(numbers.end(), {n.cell, n.count});
    }
    return numbers;
  };
  EXPECT_EQ(flat(problem.calibration[2]), flat(problem.calibration[0]));
  EXPECT_NE(flat(problem.calibration[1]), flat(problem.calibration[0]));
  // The game's local transitions are the calibrated ones.
  for (int i = 0; i < 3; ++i) {
    const LocalMdp& mdp = problem.game.agent(i);
    const LocalMdp& calibrated = problem.calibration[i].mdp;
    for (int cell = 0; cell < mdp.num_states(); ++cell) {
      for (int a = 0; a < kNumGridActions; ++a) {
        const auto x = mdp.Successors(cell, a), y = calibrated.Successors(cell, a);
        ASSERT_EQ(x.size(), y.size());
        for (size_t k = 0; k < x.size(); ++k) {
          EXPECT_EQ(x[k].state, y[k].state);
          EXPECT_EQ(x[k].probability, y[k].probability);
        }
      }
    }
  }
}

TEST(GridAbstractionChecks, ContinuousWorldErrorsPointAtTheRobot) {
  // A goal region centred in the lake: the robot's line and column.
  const char* text =
      "name: t\n"
      "bounds: {min: [0, 0], max: [3, 1]}\n"
      "terrain:\n"
      "  - {kind: water, box: {min: [2, 0], max: [3, 1]}}\n"
      "robots:\n"
      "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [2, 0], max: [3, 1]}}}\n";
  try {
    BuildGridAbstraction(ParseWorld(text, "t.yaml"));
    ADD_FAILURE() << "a goal in water was accepted";
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), 6);
    EXPECT_GT(e.column(), 0);
    EXPECT_NE(std::string(e.what()).find("robot 'a' has its goal in a cell of water"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hush
