// `hush evaluate` as a user runs it: exit codes, the printed figures and
// expectations, report.json's fields, nothing written on bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "tests/fixture.h"

namespace hush {
namespace {

struct Result {
  int code = -1;
  std::string out;
};

Result Evaluate(const testing::TempDir& dir, const std::string& arguments) {
  const auto stdout_file = dir.path() / "stdout.txt";
  const std::string command = std::string(HUSH_BINARY) + " evaluate " + arguments + " > " +
                              stdout_file.string() + " 2>" + (dir.path() / "stderr.txt").string();
  Result r;
  r.code = WEXITSTATUS(std::system(command.c_str()));
  // Each file on its own: inserting an empty file's buffer fails the stream.
  for (const auto& file : {stdout_file, dir.path() / "stderr.txt"}) {
    std::ifstream in(file);
    r.out.append(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return r;
}

std::string World(const char* name) { return testing::WorldPath(name).string(); }

TEST(EvaluateCommand, AnExpectationThatFailsExitsWith3AndPrintsItsFigure) {
  testing::TempDir dir;
  const Result r = Evaluate(dir, World("paper_two_agent") +
                                     " --policy baseline --comm none --episodes 300 "
                                     "--expect 'success>=0.99' --expect 'success.grid>=0.5'");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("expect success >= 0.99: 0."), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("of 300 episodes: FAILS"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("expect success.grid >= 0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": holds"), std::string::npos) << r.out;
}

TEST(EvaluateCommand, ExpectationsThatHoldExitWith0) {
  testing::TempDir dir;
  const Result r = Evaluate(dir, World("paper_two_agent") +
                                     " --policy baseline --comm full --episodes 300 "
                                     "--expect 'success>=0.9' --expect 'water_rate<0.05'");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("physics"), std::string::npos);
}

TEST(EvaluateCommand, ReportHoldsBothSidesAndTheGrid) {
  testing::TempDir dir;
  const auto out = dir.path() / "run";
  const Result r = Evaluate(dir, World("paper_two_agent_continuous") +
                                     " --policy baseline --comm bernoulli:0.5 --episodes 200"
                                     " --calibrate 5 --out " +
                                     out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  for (const char* side : {"physics", "grid"}) {
    const auto& s = report["success"][side];
    EXPECT_EQ(s["episodes"], 200) << side;
    EXPECT_LE(s["ci95"][0].get<double>(), s["rate"].get<double>()) << side;
    EXPECT_GE(s["ci95"][1].get<double>(), s["rate"].get<double>()) << side;
  }
  EXPECT_EQ(report["request"]["comm"], "bernoulli:0.5");
  EXPECT_TRUE(report["failures"]["physics"].contains("swap_contacts"));
  const auto& grid = report["abstraction"];
  EXPECT_EQ(grid["classes"].size(), 5u);
  EXPECT_EQ(grid["classes"][0], "W  W  M  W  .");
  EXPECT_EQ(grid["coverage"]["mountain"].size(), 5u);
  EXPECT_EQ(grid["local_transitions"]["model"], "slip");
  EXPECT_EQ(report["abstraction_calibrated"]["local_transitions"]["model"], "calibrated");
  const auto& rows = report["abstraction_calibrated"]["local_transitions"]["agents"][0]["rows"];
  int calibrated_rows = 0;  // valid actions of free cells; an invalid one has no trials
  for (const auto& row : rows) {
    int trials = 0;
    for (const auto& count : row["counts"]) trials += count[1].get<int>();
    if (trials == 0) continue;
    ++calibrated_rows;
    EXPECT_EQ(trials, 5) << row;
  }
  EXPECT_GT(calibrated_rows, 40);
  EXPECT_TRUE(std::filesystem::exists(out / "summary.md"));
  EXPECT_TRUE(std::filesystem::exists(out / "policy.csv"));
  // paper_two_agent_continuous has no physics disturbances of its own, so its
  // physics slips as the grid says: no noise-free warning.
  const std::string noise_free = "the physics has no disturbances while the grid plans with slip";
  EXPECT_EQ(r.out.find("warning: " + noise_free), std::string::npos) << r.out;
}

// Steps to goal are means over the successful episodes on both sides; "-"
// (null in report.json) when none succeeded.
TEST(EvaluateCommand, StepsToGoalAreOverSuccessfulEpisodes) {
  testing::TempDir dir;
  const Result ran =
      Evaluate(dir, World("paper_two_agent") + " --policy baseline --comm full --episodes 50");
  ASSERT_EQ(ran.code, 0) << ran.out;
  EXPECT_TRUE(std::regex_search(
      ran.out, std::regex("\nsteps to goal \\(successful episodes\\) +[0-9.]+ +[0-9.]+\n")))
      << ran.out;
  const auto out = dir.path() / "cut";
  const Result cut = Evaluate(dir, World("paper_two_agent") +
                                       " --policy baseline --comm full --episodes 20 "
                                       "--max-epochs 1 --out " +
                                       out.string());
  ASSERT_EQ(cut.code, 0) << cut.out;
  EXPECT_TRUE(
      std::regex_search(cut.out, std::regex("\nsteps to goal \\(successful episodes\\) +- +-\n")))
      << cut.out;
  EXPECT_TRUE(std::regex_search(cut.out, std::regex("\ntime to goal \\(s\\) +- +-\n"))) << cut.out;
  const auto report = nlohmann::json::parse(std::ifstream(out / "report.json"));
  EXPECT_TRUE(report["to_goal"]["grid"]["steps"].is_null()) << report["to_goal"];
  EXPECT_TRUE(report["to_goal"]["physics"]["epochs"].is_null()) << report["to_goal"];
}

// A policy written for one world, evaluated on another: its header names
// the other game, so the command refuses it (exit 2), naming file:line and
// what differs, and writes nothing.
TEST(EvaluateCommand, APolicyOfAnotherWorldExitsWith2) {
  testing::TempDir dir;
  const auto synthesized = dir.path() / "paper";
  const std::string synthesize = std::string(HUSH_BINARY) + " synthesize " +
                                 World("paper_two_agent") + " --episodes 100 --out " +
                                 synthesized.string() + " > /dev/null 2>&1";
  ASSERT_EQ(WEXITSTATUS(std::system(synthesize.c_str())), 0);
  const auto policy = synthesized / "policy_baseline.csv";
  std::ifstream in(policy);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("# hush policy: agents 2, joint states 625, joint actions 25, game ", 0),
            0u)
      << header;
  const auto out = dir.path() / "valley";
  const Result r = Evaluate(dir, World("long_valley") + " --policy " + policy.string() +
                                     " --comm full --episodes 20 --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(policy.string() + ":1: the policy belongs to another game"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("joint states 625 (the world's game: 1296)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("game fingerprint fnv1a64:"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
  // On its own world the same file runs.
  const Result own = Evaluate(dir, World("paper_two_agent") + " --policy " + policy.string() +
                                       " --comm full --episodes 20");
  EXPECT_EQ(own.code, 0) << own.out;
}

TEST(EvaluateCommand, BadInputExitsWith2AndWritesNothing) {
  testing::TempDir dir;
  const auto out = dir.path() / "run";
  for (const std::string arguments :
       {" --comm radio", " --comm bernoulli:2", " --comm los:0", " --comm los:-3",
        " --comm line_of_sight:inf", " --expect 'speed>=1'", " --policy missing.csv",
        " --episodes 0"}) {
    const Result r = Evaluate(dir, World("paper_two_agent") + arguments + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << arguments << ": " << r.out;
    EXPECT_FALSE(std::filesystem::exists(out)) << arguments;
  }
  // A range that is not above 0 says so.
  const Result r = Evaluate(dir, World("ridge_crossing") + " --comm los:0 --out " + out.string());
  EXPECT_NE(r.out.find("--comm `los:0`: the range must be above 0 m"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace hush
