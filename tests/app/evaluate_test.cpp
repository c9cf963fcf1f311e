// `hush evaluate` as a user runs it: exit codes, the printed figures and
// expectations, report.json's fields, nothing written on bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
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
