// `hush run` and `hush render` end to end on a tiny world with few episodes:
// every promised file, report.json's fields, and an index.html that refers
// only to files that exist.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>

#include "tests/fixture.h"

namespace hush {
namespace {

namespace fs = std::filesystem;

int Hush(const std::string& arguments, const fs::path& log) {
  const std::string command =
      std::string(HUSH_BINARY) + " " + arguments + " > " + log.string() + " 2>&1";
  return WEXITSTATUS(std::system(command.c_str()));
}

std::string Text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Two agents crossing a 3 x 3 map around a rock.
fs::path TinyWorld(const testing::TempDir& dir) {
  const fs::path world = dir.path() / "tiny.yaml";
  std::ofstream(world) << "name: tiny\n"
                          "grid:\n"
                          "  layout: |\n"
                          "    S1 .  G2\n"
                          "    .  M  .\n"
                          "    S2 .  G1\n"
                          "evaluation: {episodes: 200, q: [0.0, 0.5, 1.0]}\n"
                          "synthesis: {iterations: 5, multistart: false}\n";
  return world;
}

// The tiny world drawn as geometry, without physics disturbances beside the
// abstraction's slip 0.05: the run must warn of the noise-free physics.
fs::path TinyStillWorld(const testing::TempDir& dir) {
  const fs::path world = dir.path() / "tiny_still.yaml";
  std::ofstream(world) << "name: tiny_still\n"
                          "bounds: {min: [0, 0], max: [3, 3]}\n"
                          "terrain:\n"
                          "  - {kind: mountain, box: {min: [1, 1], max: [2, 2]}}\n"
                          "robots:\n"
                          "  - {name: robot1, radius: 0.25, start: [0.5, 2.5],\n"
                          "     goal: {box: {min: [2, 0], max: [3, 1]}}}\n"
                          "  - {name: robot2, radius: 0.25, start: [0.5, 0.5],\n"
                          "     goal: {box: {min: [2, 2], max: [3, 3]}}}\n"
                          "abstraction: {cell_size: 1.0, slip: 0.05}\n"
                          "evaluation: {episodes: 200, q: [0.0, 1.0]}\n"
                          "synthesis: {iterations: 5, multistart: false}\n";
  return world;
}

// As index.html escapes text.
std::string HtmlEscaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    out += c == '<'   ? "&lt;"
           : c == '>' ? "&gt;"
           : c == '&' ? "&amp;"
           : c == '"' ? "&quot;"
                      : std::string(1, c);
  }
  return out;
}

// Every warning of report.json is a `warning:` line of the log, an item of
// summary.md's warnings section and of index.html's box, which comes before
// the figures; without warnings there is neither section nor box.
void ExpectWarningsShown(const fs::path& run, const fs::path& log) {
  const auto report = nlohmann::json::parse(std::ifstream(run / "report.json"));
  const std::string summary = Text(run / "summary.md"), html = Text(run / "index.html");
  const std::string logged = Text(log);
  const std::size_t box = html.find("<div class=\"warnings\"");
  const std::size_t figures = html.find("<h2>Success</h2>");
  ASSERT_NE(figures, std::string::npos);
  if (report["warnings"].empty()) {
    EXPECT_EQ(box, std::string::npos);
    EXPECT_EQ(summary.find("## Warnings"), std::string::npos);
    return;
  }
  ASSERT_NE(box, std::string::npos) << html;
  EXPECT_LT(box, figures);
  EXPECT_LT(summary.find("## Warnings"), summary.find("| link |"));
  for (const auto& item : report["warnings"]) {
    const std::string warning = item.get<std::string>();
    EXPECT_NE(logged.find("warning: " + warning), std::string::npos) << warning;
    EXPECT_NE(summary.find("- **Warning:** " + warning + "\n"), std::string::npos) << warning;
    const std::size_t at = html.find("<li>" + HtmlEscaped(warning) + "</li>");
    EXPECT_TRUE(at > box && at < figures) << warning;
  }
}

class RunCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    run_ = dir_->path() / "run";
    code_ = Hush("run " + TinyWorld(*dir_).string() + " --out " + run_.string() +
                     " --physics-episodes 20 --video-width 320 --video-height 180 --quiet",
                 dir_->path() / "run.log");
  }
  static void TearDownTestSuite() { delete dir_; }
  static inline testing::TempDir* dir_ = nullptr;
  static inline fs::path run_;
  static inline int code_ = -1;
};

TEST_F(RunCommand, WritesEveryPromisedFile) {
  ASSERT_EQ(code_, 0) << Text(dir_->path() / "run.log");
  for (const char* name :
       {"report.json", "timings.json", "summary.md", "index.html", "world.yaml",
        "policy_baseline.csv", "policy_min_dependency.csv", "plot_success_vs_q.png",
        "plot_success_vs_q.dat", "plot_ccp_trace.png", "heatmap_pi_base_robot1_grid.png",
        "heatmap_pi_MD_robot2_physics.png", "video_pi_base_full.mp4", "video_pi_base_none.mp4",
        "video_pi_MD_full.mp4", "video_pi_MD_none.mp4", "video_pi_MD_none.png", "record_0.json",
        "record_3.json"}) {
    EXPECT_TRUE(fs::is_regular_file(run_ / name)) << name;
    EXPECT_GT(fs::file_size(run_ / name), 0u) << name;
  }
}

TEST_F(RunCommand, ReportHasTheDocumentedFields) {
  ASSERT_EQ(code_, 0);
  const auto report = nlohmann::json::parse(std::ifstream(run_ / "report.json"));
  EXPECT_EQ(report["command"], "run");
  EXPECT_NE(report["hush_version"].get<std::string>().find("commit"), std::string::npos);
  ASSERT_EQ(report["physics"].size(), 2u);
  for (const auto& policy : report["physics"]) {
    // full, none, and q = 0.5 (0 and 1 are full and none)
    ASSERT_EQ(policy["points"].size(), 3u) << policy["policy"];
    for (const auto& point : policy["points"]) {
      EXPECT_EQ(point["episodes"], 20);
      for (const char* side : {"physics", "grid"}) {
        const double rate = point["success"][side]["rate"];
        EXPECT_GE(rate, point["success"][side]["ci95"][0].get<double>());
        EXPECT_LE(rate, point["success"][side]["ci95"][1].get<double>());
      }
    }
  }
  EXPECT_TRUE(report["abstraction"].contains("local_transitions"));
  EXPECT_EQ(report["files"]["videos"].size(), 4u);
  EXPECT_FALSE(report["files"]["video_codec"].get<std::string>().empty());
}

TEST_F(RunCommand, IndexRefersOnlyToFilesThatExist) {
  ASSERT_EQ(code_, 0);
  const std::string html = Text(run_ / "index.html");
  const std::regex reference("(?:src|href)=\"([^\"]+)\"");
  int references = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    EXPECT_EQ(target.find("://"), std::string::npos) << target << ": no network";
    EXPECT_TRUE(fs::is_regular_file(run_ / target)) << target;
    ++references;
  }
  EXPECT_GE(references, 4 + 2 + 8);  // videos, plots, heatmaps
  EXPECT_NE(html.find("<video"), std::string::npos);
}

TEST_F(RunCommand, ShowsEveryWarningWhereTheUserLooks) {
  ASSERT_EQ(code_, 0);
  ExpectWarningsShown(run_, dir_->path() / "run.log");
}

TEST(RunWarnings, NoiseFreePhysicsBesideASlippingGridIsShown) {
  testing::TempDir dir;
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(Hush("run " + TinyStillWorld(dir).string() + " --out " + run.string() +
                     " --physics-episodes 20 --video-width 320 --video-height 180 --quiet",
                 dir.path() / "run.log"),
            0)
      << Text(dir.path() / "run.log");
  const auto report = nlohmann::json::parse(std::ifstream(run / "report.json"));
  bool noise_free = false;
  for (const auto& w : report["warnings"]) {
    noise_free =
        noise_free || w.get<std::string>().rfind("the physics has no disturbances", 0) == 0;
  }
  EXPECT_TRUE(noise_free) << report["warnings"];
  ExpectWarningsShown(run, dir.path() / "run.log");
}

// long_valley from the paper's single start lands in the fail-fast optimum.
TEST(RunWarnings, FailFastOptimumIsShownWithItsFixes) {
  testing::TempDir dir;
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(Hush("run " + testing::WorldPath("long_valley").string() + " --out " + run.string() +
                     " --single-start --episodes 200 --physics-episodes 10 --video-width 320"
                     " --video-height 180 --quiet",
                 dir.path() / "run.log"),
            0)
      << Text(dir.path() / "run.log");
  const auto report = nlohmann::json::parse(std::ifstream(run / "report.json"));
  bool fail_fast = false;
  for (const auto& item : report["warnings"]) {
    const std::string w = item.get<std::string>();
    if (w.find("'fail fast' optimum") == std::string::npos) continue;
    fail_fast = true;
    EXPECT_NE(w.find("--starts"), std::string::npos) << w;
    EXPECT_NE(w.find("--min-reach-fraction"), std::string::npos) << w;
  }
  EXPECT_TRUE(fail_fast) << report["warnings"];
  ExpectWarningsShown(run, dir.path() / "run.log");
}

TEST_F(RunCommand, RenderDrawsTheSavedRecordsAgain) {
  ASSERT_EQ(code_, 0);
  const fs::path again = dir_->path() / "again";
  ASSERT_EQ(Hush("render " + run_.string() + " --out " + again.string() +
                     " --episode 1 --video-width 320 --video-height 180",
                 dir_->path() / "render.log"),
            0)
      << Text(dir_->path() / "render.log");
  EXPECT_TRUE(fs::is_regular_file(again / "video_1.mp4"));
  EXPECT_FALSE(fs::exists(again / "video_0.mp4"));
  const fs::path still = dir_->path() / "still";
  ASSERT_EQ(Hush("render " + run_.string() + " --out " + still.string() +
                     " --episode 0 --frame 3 --video-width 320 --video-height 180",
                 dir_->path() / "still.log"),
            0)
      << Text(dir_->path() / "still.log");
  EXPECT_TRUE(fs::is_regular_file(still / "still_0_3.png"));
  // A directory that is not a run, and an episode it does not have.
  EXPECT_EQ(Hush("render " + dir_->path().string() + " --out " + (dir_->path() / "x").string(),
                 dir_->path() / "bad.log"),
            2);
  EXPECT_EQ(
      Hush("render " + run_.string() + " --out " + (dir_->path() / "y").string() + " --episode 9",
           dir_->path() / "bad.log"),
      2);
  EXPECT_FALSE(fs::exists(dir_->path() / "x"));
  EXPECT_FALSE(fs::exists(dir_->path() / "y"));
}

}  // namespace
}  // namespace hush
