#include "study/abstract.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "study/output_directory.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// The printed grid, parsed back as a world file.
WorldSpec Reparsed(const std::string& world) {
  const std::string text = AbstractGridText(LoadWorld(testing::WorldPath(world)), true);
  return ParseWorld(text, "abstract.yaml");
}

void ExpectSameGrid(const GridSpec& a, const GridSpec& b) {
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.terrain, b.terrain);
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (size_t k = 0; k < a.agents.size(); ++k) {
    EXPECT_EQ(a.agents[k].start_row, b.agents[k].start_row) << "agent " << k + 1;
    EXPECT_EQ(a.agents[k].start_col, b.agents[k].start_col) << "agent " << k + 1;
    EXPECT_EQ(a.agents[k].goal_row, b.agents[k].goal_row) << "agent " << k + 1;
    EXPECT_EQ(a.agents[k].goal_col, b.agents[k].goal_col) << "agent " << k + 1;
  }
  EXPECT_EQ(a.slip, b.slip);
}

TEST(Abstract, ContinuousPaperWorldAbstractsToThePapersGrid) {
  ExpectSameGrid(Reparsed("paper_two_agent_continuous").grid,
                 LoadWorld(testing::WorldPath("paper_two_agent")).grid);
}

TEST(Abstract, GridWorldsRoundTrip) {
  for (const char* name : {"paper_two_agent", "paper_three_agent", "long_valley"}) {
    SCOPED_TRACE(name);
    ExpectSameGrid(Reparsed(name).grid, LoadWorld(testing::WorldPath(name)).grid);
  }
}

TEST(Abstract, CoverageFractionsArePrintedPerCell) {
  const std::string text =
      AbstractGridText(LoadWorld(testing::WorldPath("paper_two_agent_continuous")), true);
  EXPECT_NE(text.find("# coverage per cell"), std::string::npos);
  // Row 2's middle rock covers 65% of its cell: a mountain at threshold 0.5.
  EXPECT_NE(text.find("0.65/0.00"), std::string::npos) << text;
}

TEST(Abstract, CommandPrintsTheGridAndRefusesABadWorld) {
  testing::TempDir dir;
  const auto out = dir.path() / "grid.yaml";
  const std::string ok = std::string(HUSH_BINARY) + " abstract " +
                         testing::WorldPath("lake_bridge").string() + " > " + out.string();
  EXPECT_EQ(WEXITSTATUS(std::system(ok.c_str())), 0);
  const WorldSpec printed = LoadWorld(out);
  EXPECT_EQ(printed.grid.agents.size(), 2u);
  const auto bad = dir.Write("bad.yaml", "bounds: {min: [0, 0], max: [1, 1]}\nrobots: []\n");
  const std::string refused = std::string(HUSH_BINARY) + " abstract " + bad.string() +
                              " > /dev/null 2> " + (dir.path() / "err").string();
  EXPECT_EQ(WEXITSTATUS(std::system(refused.c_str())), 2);
  // A full disk (/dev/full) is a failed run that says why.
  const std::string full = std::string(HUSH_BINARY) + " abstract " +
                           testing::WorldPath("lake_bridge").string() + " > /dev/full 2> " +
                           (dir.path() / "full").string();
  EXPECT_EQ(WEXITSTATUS(std::system(full.c_str())), 1);
  EXPECT_NE(ReadFileText(dir.path() / "full").find("No space left on device"), std::string::npos)
      << ReadFileText(dir.path() / "full");
}

// The world of issue 19: 10,000 x 10,000 cells of 0.5 mm on a 5 m map, refused
// at its cell_size (exit 2) before any grid is built, not with bad_alloc.
TEST(Abstract, AHugeGridIsRefusedAtItsCellSize) {
  testing::TempDir dir;
  std::string text = ReadFileText(testing::WorldPath("paper_two_agent_continuous"));
  const std::string from = "cell_size: 1.0";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "cell_size: 0.0005");
  const auto world = dir.Write("huge.yaml", text);
  const auto err = dir.path() / "err";
  const std::string command =
      std::string(HUSH_BINARY) + " abstract " + world.string() + " > /dev/null 2> " + err.string();
  EXPECT_EQ(WEXITSTATUS(std::system(command.c_str())), 2);
  const std::string message = ReadFileText(err);
  EXPECT_NE(message.find("huge.yaml:"), std::string::npos) << message;
  EXPECT_NE(message.find("abstraction.cell_size 0.0005 m makes a grid of 10000 x 10000"),
            std::string::npos)
      << message;
  EXPECT_EQ(message.find("bad_alloc"), std::string::npos) << message;
}

}  // namespace
}  // namespace hush
