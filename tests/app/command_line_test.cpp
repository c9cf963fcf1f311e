// The `hush` binary on bad command-line values: exit code 2, the flag named,
// nothing written. Values are read by the world file's rules and limits.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "planning/memory_estimate.h"
#include "tests/fixture.h"

namespace hush {
namespace {

struct Outcome {
  int status = -1;     // exit code
  std::string errors;  // stderr
};

// Runs `hush ARGS --out DIR/out` with stderr captured.
Outcome Hush(const testing::TempDir& dir, const std::string& args) {
  const auto err = dir.path() / "stderr";
  const std::string command = std::string(HUSH_BINARY) + " " + args + " --out " +
                              (dir.path() / "out").string() + " > /dev/null 2> " + err.string();
  const int status = std::system(command.c_str());
  Outcome run;
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  run.errors.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return run;
}

// Nothing but the captured stderr is left in `dir`.
void ExpectNothingWritten(const testing::TempDir& dir) {
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(entry.path().filename(), "stderr") << "hush wrote " << entry.path();
  }
}

TEST(CommandLine, NumbersOutOfRangeNameTheFlag) {
  const std::string two_agent = testing::WorldPath("paper_two_agent").string();
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"--seed -1", "--seed: must be an integer between 0 and 18446744073709551615, not `-1`"},
      {"--iterations 1e10", "--iterations: must be an integer between 0 and 1000000, not `1e10`"},
      {"--episodes 99999999999999999999",
       "--episodes: must be an integer between 1 and 1000000000, not `99999999999999999999`"},
      {"--threads -3", "--threads: must be an integer between 0 and 1024, not `-3`"},
      {"--starts 1.5", "--starts: must be an integer between 0 and 1000, not `1.5`"},
      {"--min-reach nan", "--min-reach: must be a number between 0 and 1, not `nan`"},
  };
  for (const auto& c : cases) {
    testing::TempDir dir;
    const Outcome run = Hush(dir, "synthesize " + two_agent + " " + c.args);
    EXPECT_EQ(run.status, 2) << c.args;
    EXPECT_NE(run.errors.find(c.message), std::string::npos) << c.args << ": " << run.errors;
    ExpectNothingWritten(dir);
  }
  testing::TempDir dir;
  const Outcome run = Hush(dir, "tradeoff " + two_agent + " --betas 0.1,nan");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.errors.find("--betas: must be a number between 1e-06 and 1000000, not `nan`"),
            std::string::npos)
      << run.errors;
  ExpectNothingWritten(dir);
}

TEST(CommandLine, EveryErrorCarriesTheSamePrefix) {
  const std::string two_agent = testing::WorldPath("paper_two_agent").string();
  for (const std::string& args :
       {"synthesize " + two_agent + " --episodes abc", std::string("synthesize"),
        std::string("frobnicate"), "evaluate " + two_agent + " --no-such-flag",
        std::string("synthesize missing_world.yaml")}) {
    testing::TempDir dir;
    const Outcome run = Hush(dir, args);
    EXPECT_EQ(run.status, 2) << args;
    EXPECT_EQ(run.errors.rfind("hush: error: ", 0), 0u) << args << ": " << run.errors;
    ExpectNothingWritten(dir);
  }
}

// --quiet on every command that logs its progress: tradeoff keeps its
// warnings (and writes its files) but not its line per beta.
TEST(CommandLine, TradeoffQuietKeepsTheWarningsOnly) {
  const std::string args = "tradeoff " + testing::WorldPath("paper_two_agent").string() +
                           " --betas 0.4,50 --episodes 100 --iterations 20 --single-start";
  testing::TempDir loud_dir, quiet_dir;
  const Outcome loud = Hush(loud_dir, args);
  const Outcome quiet = Hush(quiet_dir, args + " --quiet");
  ASSERT_EQ(loud.status, 0) << loud.errors;
  ASSERT_EQ(quiet.status, 0) << quiet.errors;
  EXPECT_NE(loud.errors.find("] [1/2] beta 0.4: v_full"), std::string::npos) << loud.errors;
  EXPECT_EQ(quiet.errors.find("v_full 0."), std::string::npos) << quiet.errors;
  // beta 50 fails fast: warned either way.
  EXPECT_NE(quiet.errors.find("warning: beta 50: pi_MD reaches the goals"), std::string::npos)
      << quiet.errors;
  EXPECT_TRUE(std::filesystem::exists(quiet_dir.path() / "out" / "tradeoff.csv"));
}

TEST(CommandLine, RunWithoutAWorldFindsTheDefaultOutsideTheRepository) {
  testing::TempDir dir;
  const std::string command = "cd " + dir.path().string() + " && " + HUSH_BINARY +
                              " run --quiet --physics-episodes 2 --episodes 50 --iterations 2"
                              " --single-start --video-width 160 --video-height 120 --out run"
                              " > log 2>&1";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  std::ifstream log(dir.path() / "log");
  EXPECT_EQ(WEXITSTATUS(status), 0) << std::string(std::istreambuf_iterator<char>(log), {});
  const nlohmann::json report =
      nlohmann::json::parse(std::ifstream(dir.path() / "run" / "report.json"), nullptr, false);
  ASSERT_TRUE(report.is_object());
  EXPECT_EQ(report["world"]["name"], "paper_two_agent");
}

TEST(CommandLine, ExactIntegerFormsAreReadAsInTheWorldFile) {
  testing::TempDir dir;
  const Outcome run = Hush(dir, "synthesize " + testing::WorldPath("paper_two_agent").string() +
                                    " --iterations 1e0 --episodes 2.5e1 --starts 0 --threads 1 "
                                    "--seed 18446744073709551615");
  ASSERT_EQ(run.status, 0) << run.errors;
  std::ifstream in(dir.path() / "out" / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  EXPECT_EQ(report["evaluation"]["episodes"], 25);
  EXPECT_EQ(report["evaluation"]["seed"].get<unsigned long long>(), 18446744073709551615ULL);
  EXPECT_EQ(report["policies"]["min_dependency"]["synthesis"]["iterations"], 1);
}

TEST(CommandLine, WorldTooLargeForMemoryIsRefusedAtOnce) {
  testing::TempDir dir;
  const auto world = dir.Write("five.yaml",
                               "grid:\n  layout: |\n    S1 .  S5 S2\n    .  G1 G2 .\n"
                               "    .  G4 G3 G5\n    S4 .  .  S3\n");
  if (EstimateSynthesisBytes(LoadWorld(world)) <= DefaultMemoryLimit()) {
    GTEST_SKIP() << "this machine has the memory for five robots on 4x4";
  }
  const Outcome run = Hush(dir, "synthesize " + world.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.errors.find("five.yaml:3: the synthesis on this grid game would need about "),
            std::string::npos)
      << run.errors;
  EXPECT_NE(run.errors.find("(3/4 of this machine's memory)"), std::string::npos) << run.errors;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

TEST(CommandLine, WorldPathMustBeUtf8) {
  testing::TempDir dir;
  const auto world = dir.Write("w\xff.yaml", "grid:\n  layout: |\n    S1 . G1\n");
  const Outcome run = Hush(dir, "synthesize " + world.string());
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.errors.find("world: the path is not UTF-8"), std::string::npos) << run.errors;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out"));
}

}  // namespace
}  // namespace hush
