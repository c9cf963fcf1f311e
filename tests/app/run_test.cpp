// `hush run` and `hush render` end to end on a tiny world with few episodes:
// every promised file, report.json's fields, and an index.html that refers
// only to files that exist.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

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

// The tiny world drawn as geometry, its physics without disturbances (a slip
// of its own, 0) beside the abstraction's slip 0.05: the run must warn of the
// noise-free physics.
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
                          "physics: {disturbances: {slip_probability: 0.0}}\n"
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
  const std::regex reference("(?:src|href|poster)=\"([^\"]+)\"");
  int references = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference);
       it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    EXPECT_EQ(target.find("://"), std::string::npos) << target << ": no network";
    EXPECT_TRUE(fs::is_regular_file(run_ / target)) << target;
    ++references;
  }
  EXPECT_GE(references, 2 * 4 + 2 + 8);  // videos and their posters, plots, heatmaps
  // Each video has a poster, and a box taller than its frame (320 x 180 shown
  // 640 wide: 360 px) so that the controls sit below the world.
  const std::regex video("<video src=\"[^\"]+\" poster=\"[^\"]+\\.png\"[^>]* height=\"456\"");
  EXPECT_EQ(
      std::distance(std::sregex_iterator(html.begin(), html.end(), video), std::sregex_iterator()),
      4);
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

// The fix the warning names is one `hush run` takes too: the constrained
// pi_MD, with v_full at least the fraction of the maximum.
TEST(RunWarnings, RunTakesTheMinReachFix) {
  testing::TempDir dir;
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(Hush("run " + testing::WorldPath("long_valley").string() + " --out " + run.string() +
                     " --min-reach-fraction 0.8 --episodes 200 --physics-episodes 10"
                     " --videos none --quiet",
                 dir.path() / "run.log"),
            0)
      << Text(dir.path() / "run.log");
  const auto report = nlohmann::json::parse(std::ifstream(run / "report.json"));
  const auto& md = report["policies"]["min_dependency"];
  ASSERT_TRUE(md.contains("constraint")) << md.dump().substr(0, 400);
  const double level = md["constraint"]["min_reach"].get<double>();
  EXPECT_NEAR(level, 0.8 * report["game"]["max_reach_avoid"].get<double>(), 1e-12);
  EXPECT_TRUE(md["constraint"]["met"].get<bool>());
  EXPECT_GE(md["reach_avoid_full"].get<double>(), level);
}

TEST_F(RunCommand, RenderDrawsTheSavedRecordsAgain) {
  ASSERT_EQ(code_, 0);
  const fs::path again = dir_->path() / "again";
  ASSERT_EQ(Hush("render " + run_.string() + " --out " + again.string() +
                     " --episode 1 --video-width 320 --video-height 180",
                 dir_->path() / "render.log"),
            0)
      << Text(dir_->path() / "render.log");
  // Named as the run named them: record 1 is pi_base without communication.
  EXPECT_TRUE(fs::is_regular_file(again / "video_pi_base_none.mp4"));
  EXPECT_TRUE(fs::is_regular_file(run_ / "video_pi_base_none.mp4"));
  EXPECT_FALSE(fs::exists(again / "video_pi_base_full.mp4"));
  const fs::path still = dir_->path() / "still";
  ASSERT_EQ(Hush("render " + run_.string() + " --out " + still.string() +
                     " --episode 0 --frame 3 --video-width 320 --video-height 180",
                 dir_->path() / "still.log"),
            0)
      << Text(dir_->path() / "still.log");
  EXPECT_TRUE(fs::is_regular_file(still / "video_pi_base_full_frame3.png"));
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

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// The files of `run` whose names start with video_.
std::vector<std::string> VideoFiles(const fs::path& run) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(run)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video_", 0) == 0) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

// The fixture's run (tiny.yaml in `dir`) again with `flags` into dir/name; its report.
nlohmann::json RunAgain(const fs::path& dir, const std::string& name, const std::string& flags) {
  const fs::path run = dir / name;
  EXPECT_EQ(Hush("run " + (dir / "tiny.yaml").string() + " --out " + run.string() +
                     " --physics-episodes 20 --video-width 320 --video-height 180 --quiet " + flags,
                 dir / (name + ".log")),
            0)
      << Text(dir / (name + ".log"));
  return nlohmann::json::parse(std::ifstream(run / "report.json"));
}

TEST_F(RunCommand, TheVideosAreTheSameBytesOnOneThread) {
  ASSERT_EQ(code_, 0);
  RunAgain(dir_->path(), "one_thread", "--threads 1");
  const std::vector<std::string> videos = VideoFiles(run_);
  ASSERT_EQ(videos.size(), 8u);  // 4 videos, 4 stills
  EXPECT_EQ(VideoFiles(dir_->path() / "one_thread"), videos);
  for (const std::string& name : videos) {
    EXPECT_EQ(Bytes(dir_->path() / "one_thread" / name), Bytes(run_ / name)) << name;
  }
}

TEST_F(RunCommand, VideosNoneWritesNoVideoAndSaysSo) {
  ASSERT_EQ(code_, 0);
  const auto report = RunAgain(dir_->path(), "no_videos", "--videos none");
  const fs::path run = dir_->path() / "no_videos";
  EXPECT_TRUE(VideoFiles(run).empty());
  EXPECT_TRUE(report["files"]["videos"].empty());
  EXPECT_TRUE(report["files"]["stills"].empty());
  EXPECT_TRUE(report["files"]["video_codec"].is_null());
  EXPECT_EQ(report["files"]["video_selection"], "none");
  // The records stay, for `hush render`.
  EXPECT_EQ(report["files"]["records"].size(), 4u);
  for (const auto& record : report["files"]["records"]) {
    EXPECT_TRUE(fs::is_regular_file(run / record["path"].get<std::string>())) << record;
  }
  const std::string html = Text(run / "index.html");
  EXPECT_EQ(html.find("<video"), std::string::npos);
  EXPECT_NE(html.find("No videos were written (--videos none)"), std::string::npos) << html;
}

TEST_F(RunCommand, VideosOneWritesPiMdWithoutCommunication) {
  ASSERT_EQ(code_, 0);
  const auto report = RunAgain(dir_->path(), "one_video", "--videos one");
  const fs::path run = dir_->path() / "one_video";
  EXPECT_EQ(VideoFiles(run),
            (std::vector<std::string>{"video_pi_MD_none.mp4", "video_pi_MD_none.png"}));
  ASSERT_EQ(report["files"]["videos"].size(), 1u);
  EXPECT_EQ(report["files"]["videos"][0]["path"], "video_pi_MD_none.mp4");
  EXPECT_EQ(report["files"]["stills"][0]["path"], "video_pi_MD_none.png");
  EXPECT_EQ(report["files"]["video_selection"], "one");
  EXPECT_EQ(report["files"]["records"].size(), 4u);
  // The same video as the full run's, and the only one on the page.
  EXPECT_EQ(Bytes(run / "video_pi_MD_none.mp4"), Bytes(run_ / "video_pi_MD_none.mp4"));
  const std::string html = Text(run / "index.html");
  EXPECT_NE(html.find("<video src=\"video_pi_MD_none.mp4\""), std::string::npos) << html;
  EXPECT_EQ(html.find("<video"), html.rfind("<video"));
  EXPECT_NE(html.find("One video (--videos one)"), std::string::npos);
  EXPECT_EQ(Hush("run " + (dir_->path() / "tiny.yaml").string() + " --out " +
                     (dir_->path() / "bad").string() + " --videos some",
                 dir_->path() / "bad_videos.log"),
            2);
}

// Without --quiet, stderr as a log file: every stage's line, the video
// frames' with the count the videos have.
TEST_F(RunCommand, ShowsTheProgressOfEveryStageInALogFile) {
  ASSERT_EQ(code_, 0);
  const fs::path log = dir_->path() / "progress.log";
  ASSERT_EQ(Hush("run " + (dir_->path() / "tiny.yaml").string() + " --out " +
                     (dir_->path() / "progress").string() +
                     " --physics-episodes 20 --video-width 320 --video-height 180 --videos one",
                 log),
            0);
  const std::string text = Text(log);
  EXPECT_NE(text.find("] physics episodes: "), std::string::npos) << text;
  const std::string video = "video 1/1: video_pi_MD_none.mp4, ";
  const auto at = text.find(video);
  ASSERT_NE(at, std::string::npos) << text;
  const int frames = std::atoi(text.c_str() + at + video.size());
  EXPECT_GT(frames, 10);
  EXPECT_NE(text.find("] video frames: " + std::to_string(frames) + " in "), std::string::npos)
      << text;
  // One format for every line: the time, then the message.
  EXPECT_EQ(text.find("[info]"), std::string::npos) << text;
}

// The table's row of `link` in summary.md: its cells after the name.
std::vector<std::string> SummaryRow(const std::string& summary, const std::string& link) {
  const size_t at = summary.find("| " + link + " |");
  if (at == std::string::npos) return {};
  std::stringstream line(summary.substr(at + 1, summary.find('\n', at) - at - 1));
  std::vector<std::string> cells;
  for (std::string cell; std::getline(line, cell, '|');) cells.push_back(cell);
  return cells;
}

// The plot's table: per series column, the value at x, from the .dat.
double PlotValue(const fs::path& dat, const std::string& column, double x) {
  std::ifstream in(dat);
  std::vector<std::string> names;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream words(line);
    std::vector<std::string> row;
    for (std::string word; words >> word;) row.push_back(word);
    if (names.empty()) {
      names = row;
    } else if (std::stod(row[0]) == x) {
      const auto k = std::find(names.begin(), names.end(), column) - names.begin();
      return std::stod(row.at(static_cast<size_t>(k)));
    }
  }
  return -1.0;
}

TEST_F(RunCommand, TheWorldsOwnLinkIsMarkedAndThePlotIsTheTable) {
  ASSERT_EQ(code_, 0);
  const auto report = nlohmann::json::parse(std::ifstream(run_ / "report.json"));
  // A grid world's link is full: that row is the world's, and no row is added.
  for (const auto& policy : report["physics"]) {
    for (const auto& point : policy["points"]) {
      EXPECT_EQ(point["world_link"].get<bool>(), point["link"] == "full") << point["link"];
    }
  }
  const std::string summary = Text(run_ / "summary.md");
  EXPECT_FALSE(SummaryRow(summary, "full (the world's link)").empty()) << summary;
  // The plot's q = 0 and q = 1 points are the full and none rows' figures.
  for (const auto& policy : report["physics"]) {
    const std::string name = policy["policy"];
    for (const auto& point : policy["points"]) {
      if (point["q"].is_null()) continue;
      const double q = point["q"];
      for (const char* side : {"grid", "physics"}) {
        EXPECT_NEAR(PlotValue(run_ / "plot_success_vs_q.dat", name + "_" + side, q),
                    point["success"][side]["rate"].get<double>(), 1e-6)
            << name << " " << side << " at q = " << q;
      }
    }
  }
}

// A continuous world whose own link is line of sight, which no other row is.
TEST(RunCommandWorldLink, ALineOfSightWorldGetsItsRowAndVideos) {
  testing::TempDir dir;
  const fs::path world = dir.path() / "sight.yaml";
  std::ofstream(world)
      << "name: sight\n"
         "bounds: {min: [0, 0], max: [3, 3]}\n"
         "terrain:\n"
         "  - {kind: mountain, box: {min: [1, 1], max: [2, 2]}}\n"
         "robots:\n"
         "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [2, 2], max: [3, 3]}}}\n"
         "  - {name: b, start: [2.5, 0.5], goal: {box: {min: [0, 2], max: [1, 3]}}}\n"
         "communication: los:5\n"
         "evaluation: {episodes: 200, q: [0.0, 0.5, 1.0]}\n"
         "synthesis: {iterations: 5, multistart: false}\n";
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(Hush("run " + world.string() + " --out " + run.string() +
                     " --physics-episodes 10 --video-width 320 --video-height 180 --quiet",
                 dir.path() / "run.log"),
            0)
      << Text(dir.path() / "run.log");
  for (const char* name : {"video_pi_base_los.mp4", "video_pi_MD_los.mp4", "video_pi_MD_los.png"}) {
    EXPECT_TRUE(fs::is_regular_file(run / name)) << name;
  }
  const auto report = nlohmann::json::parse(std::ifstream(run / "report.json"));
  for (const auto& policy : report["physics"]) {
    ASSERT_EQ(policy["points"].size(), 4u) << policy["policy"];  // full, none, q = 0.5, los
    const auto& own = policy["points"][3];
    EXPECT_EQ(own["link"], "los 5 m");
    EXPECT_EQ(own["comm"], "los:5");
    EXPECT_TRUE(own["q"].is_null());
    EXPECT_TRUE(own["world_link"].get<bool>());
    EXPECT_FALSE(policy["points"][0]["world_link"].get<bool>());
  }
  EXPECT_EQ(report["files"]["videos"].size(), 6u);
  const std::vector<std::string> row =
      SummaryRow(Text(run / "summary.md"), "los 5 m (the world's link)");
  EXPECT_EQ(row.size(), 5u);  // the name and, per policy, grid and physics
}

}  // namespace
}  // namespace hush
