#include "sim/world_file.h"

#include <gtest/gtest.h>

#include "tests/fixture.h"

namespace hush {
namespace {

constexpr const char* kGood = R"(name: tiny
grid:
  layout: |
    S1 .  G2
    .  M  .
    G1 .  S2
  slip: 0.05
)";

// Parses `text`; returns the error message or "".
std::string ErrorOf(const std::string& text) {
  testing::TempDir dir;
  const auto path = dir.Write("world.yaml", text);
  try {
    LoadWorld(path);
  } catch (const WorldError& e) {
    return std::string(e.what()).substr(e.file().string().size());
  }
  return "";
}

TEST(WorldSpec, ParsesTheLayout) {
  testing::TempDir dir;
  const WorldSpec world = LoadWorld(dir.Write("world.yaml", kGood));
  EXPECT_EQ(world.grid.rows, 3);
  EXPECT_EQ(world.grid.cols, 3);
  ASSERT_EQ(world.grid.agents.size(), 2u);
  EXPECT_EQ(world.grid.agents[0].start_row, 0);
  EXPECT_EQ(world.grid.agents[0].goal_row, 2);
  EXPECT_EQ(world.grid.agents[1].start_col, 2);
  EXPECT_EQ(world.grid.terrain[4], 'M');
  EXPECT_EQ(world.synthesis.correlation_weight, 0.4);
  EXPECT_EQ(world.evaluation.believed_end, BelievedEndSetting::kResample);
  EXPECT_EQ(ErrorOf(kGood), "");
}

TEST(WorldSpec, UnknownKeyNamesLineAndKey) {
  std::string text = kGood;
  text += "synthesis:\n  betta: 0.4\n";
  EXPECT_EQ(ErrorOf(text),
            ":9: unknown key `betta` in synthesis (allowed: baseline, "
            "correlation_weight, initial_guess, iterations, length_weight, "
            "max_length, multistart, reach_weight, seed, solver, starts)");
}

TEST(WorldSpec, MissingGoal) {
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 . .\n    . . S2\n    . G1 .\n"),
            ":2: grid.layout: agent 2 has no goal G2");
}

TEST(WorldSpec, BadProbability) {
  std::string text = kGood;
  text.replace(text.find("slip: 0.05"), 10, "slip: 1.5");
  EXPECT_EQ(ErrorOf(text), ":7: grid.slip must be a probability below 1, in [0, 1), not `1.5`");
  std::string q = kGood;
  q += "evaluation:\n  q: [0.0, 0.5, 2]\n";
  EXPECT_EQ(ErrorOf(q), ":9: evaluation.q entry must be a probability in [0, 1]");
}

TEST(WorldSpec, OtherMistakes) {
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 X G1\n"),
            ":3: grid.layout: unknown cell `X` (use `.`, `M`, `W`, or markers like S1, G2, S2G1)");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 . G1\n    . .\n"),
            ":4: grid.layout: row has 2 cells, expected 3");
  EXPECT_EQ(ErrorOf("name: a\ngrid: [1, 2\nsynthesis: {}\n").substr(0, 22),
            ":3: YAML syntax error:");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 G2 S2 G1\n  collision: swap\n"),
            ":4: grid.collision must be one of adjacent, same_cell, same_cell_or_swap, not `swap`");
}

}  // namespace
}  // namespace hush
