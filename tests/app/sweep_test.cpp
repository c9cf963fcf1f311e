// `hush sweep` as a user runs it: the table, resumption after a kill or a
// lost job, the same table whatever the threads and MPI ranks, dry runs,
// failed jobs, and bad input that writes nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "study/output_directory.h"
#include "tests/fixture.h"
#include "tests/fuse_mount.h"

namespace hush {
namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;  // stdout then stderr
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `prefix hush sweep arguments` in `dir`.
Result Sweep(const testing::TempDir& dir, const std::string& arguments,
             const std::string& prefix = "") {
  const fs::path out = dir.path() / "stdout.txt", err = dir.path() / "stderr.txt";
  const std::string command = "cd " + dir.path().string() + " && " + prefix + " " + HUSH_BINARY +
                              " sweep " + arguments + " > " + out.string() + " 2> " + err.string();
  Result r;
  const int status = std::system(command.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadFile(out) + ReadFile(err);
  return r;
}

// A sweep of four small jobs on a copy of paper_two_agent.
class SweepCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::copy_file(testing::WorldPath("paper_two_agent"), dir_.path() / "world.yaml");
    dir_.Write("small.yaml",
               "name: small\n"
               "worlds: [world.yaml]\n"
               "vary:\n"
               "  policy: [baseline, min_dependency]\n"
               "  comm: [none, \"bernoulli:0.5\"]\n"
               "episodes: 40\n");
  }
  fs::path Out(const std::string& name) const { return dir_.path() / name; }
  std::string Table(const std::string& out, const char* file = "results.csv") const {
    return ReadFile(Out(out) / "results" / file);
  }
  testing::TempDir dir_;
};

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST_F(SweepCommand, WritesOneRowPerJobAndACompleteDirectoryEach) {
  const Result r = Sweep(dir_, "small.yaml --out a --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string table = Table("a");
  EXPECT_EQ(Lines(table), 5) << table;  // header and 4 jobs
  EXPECT_TRUE(table.starts_with("job,id,world,world_file,policy,"));
  EXPECT_NE(table.find(",baseline,,none,"), std::string::npos) << table;
  EXPECT_NE(table.find(",min_dependency,0.4,bernoulli:0.5,"), std::string::npos) << table;
  EXPECT_EQ(Lines(Table("a", "results.dat")), 5);
  int jobs = 0;
  for (const auto& entry : fs::directory_iterator(Out("a") / "jobs")) {
    ++jobs;
    for (const char* file : {"report.json", "summary.md", "policy.csv", "result.json"}) {
      EXPECT_TRUE(fs::exists(entry.path() / file)) << entry.path() << " " << file;
    }
  }
  EXPECT_EQ(jobs, 4);
  // q = 1 (none) and 0.5 for each policy: a plot of success against q.
  EXPECT_TRUE(fs::exists(Out("a") / "results" / "success_vs_q_world.png"));
  EXPECT_TRUE(fs::exists(Out("a") / "results" / "success_vs_q_world.dat"));
}

TEST_F(SweepCommand, TheTableDoesNotDependOnTheThreads) {
  ASSERT_EQ(Sweep(dir_, "small.yaml --out one --threads 1 --quiet").code, 0);
  ASSERT_EQ(Sweep(dir_, "small.yaml --out two --threads 2 --quiet").code, 0);
  EXPECT_EQ(Table("one"), Table("two"));
  EXPECT_EQ(Table("one", "results.dat"), Table("two", "results.dat"));
}

TEST_F(SweepCommand, ARerunSkipsCompleteJobsAndRedoesLostOnes) {
  ASSERT_EQ(Sweep(dir_, "small.yaml --out a --quiet").code, 0);
  const std::string before = Table("a");
  fs::path lost;
  for (const auto& entry : fs::directory_iterator(Out("a") / "jobs")) lost = entry.path();
  fs::remove_all(lost);
  // What a killed run leaves: a staging directory whose writer is gone.
  fs::create_directories(lost.string() + ".partial-999999");
  std::ofstream(lost.string() + ".partial-999999/.hush-staging");
  const Result r = Sweep(dir_, "small.yaml --out a");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 complete from an earlier run, 1 to run"), std::string::npos) << r.out;
  EXPECT_EQ(Table("a"), before);
  EXPECT_TRUE(fs::exists(lost / "result.json"));
  EXPECT_FALSE(fs::exists(lost.string() + ".partial-999999"));
}

TEST_F(SweepCommand, AKilledSweepResumesToTheSameTable) {
  ASSERT_EQ(Sweep(dir_, "small.yaml --out whole --threads 1 --quiet").code, 0);
  // Kill a run with SIGTERM as soon as its first job is complete.
  const std::string hush = std::string(HUSH_BINARY);
  const std::string script =
      "cd " + dir_.path().string() + " && (" + hush +
      " sweep small.yaml --out cut --threads 1 --quiet 2>/dev/null & pid=$!; "
      "until [ -n \"$(ls cut/jobs 2>/dev/null | grep -v partial)\" ]; do sleep 0.02; done; "
      "kill -TERM $pid; wait $pid; echo $? > killed.txt)";
  std::system(script.c_str());
  const std::string killed = ReadFile(dir_.path() / "killed.txt");
  // Either the signal ended it (143) or it had just finished (0).
  EXPECT_TRUE(killed == "143\n" || killed == "0\n") << killed;
  for (const auto& entry : fs::directory_iterator(Out("cut") / "jobs")) {
    EXPECT_FALSE(IsOutputScratchName(entry.path().filename().string())) << entry.path();
    EXPECT_TRUE(fs::exists(entry.path() / "result.json")) << entry.path();
  }
  ASSERT_EQ(Sweep(dir_, "small.yaml --out cut --threads 1 --quiet").code, 0);
  EXPECT_EQ(Table("cut"), Table("whole"));
}

TEST_F(SweepCommand, ADryRunListsTheJobsAndWritesNothing) {
  const Result r = Sweep(dir_, "small.yaml --out a --dry-run");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 jobs, 0 done"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("to run"), std::string::npos);
  EXPECT_NE(r.out.find("a first estimate, from the games' sizes"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Out("a")));
  ASSERT_EQ(Sweep(dir_, "small.yaml --out a --quiet").code, 0);
  EXPECT_NE(Sweep(dir_, "small.yaml --out a --dry-run").out.find("4 jobs, 4 done"),
            std::string::npos);
  // Two jobs lost: the estimate of the other two comes from what those took.
  int lost = 0;
  for (const auto& entry : fs::directory_iterator(Out("a") / "jobs")) {
    if (lost++ < 2) fs::remove_all(entry.path());
  }
  const Result resumed = Sweep(dir_, "small.yaml --out a --dry-run");
  EXPECT_NE(resumed.out.find("4 jobs, 2 done"), std::string::npos) << resumed.out;
  EXPECT_NE(resumed.out.find("estimates scaled by the times of 2 completed jobs"),
            std::string::npos)
      << resumed.out;
}

TEST_F(SweepCommand, ADryRunNeedsNoRunsDirectory) {
  const Result r = Sweep(dir_, "small.yaml --dry-run");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 jobs, 0 done"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir_.path() / "runs"));
}

TEST_F(SweepCommand, AFailedJobIsReportedTheOthersKeptAndARerunRetriesIt) {
  dir_.Write("bad_policy.csv", "state,action,probability\n0,0,2\n");
  dir_.Write("mixed.yaml",
             "worlds: [world.yaml]\n"
             "vary: {policy: [baseline, bad_policy.csv]}\n"
             "episodes: 30\n");
  const Result r = Sweep(dir_, "mixed.yaml --out m --quiet");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("job 1"), std::string::npos) << r.out;
  EXPECT_EQ(Lines(Table("m")), 2);  // header and the baseline
  EXPECT_NE(ReadFile(Out("m") / "results" / "summary.md").find("Failed jobs"), std::string::npos);
  const Result again = Sweep(dir_, "mixed.yaml --out m");
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.out.find("1 complete from an earlier run, 1 to run"), std::string::npos)
      << again.out;
}

TEST_F(SweepCommand, ResumingDoesNotDependOnTheWorkingDirectory) {
  fs::create_directories(Out("study"));
  fs::rename(dir_.path() / "world.yaml", Out("study") / "world.yaml");
  fs::rename(dir_.path() / "small.yaml", Out("study") / "small.yaml");
  ASSERT_EQ(Sweep(dir_, "study/small.yaml --out out --quiet").code, 0);
  const std::string before = Table("out");
  EXPECT_NE(before.find(",world.yaml,"), std::string::npos) << before;  // as written
  // The same sweep and --out named from inside study/.
  const Result r = Sweep(dir_, "small.yaml --out ../out", "cd study &&");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("4 complete from an earlier run, 0 to run"), std::string::npos) << r.out;
  EXPECT_EQ(Table("out"), before);
}

TEST_F(SweepCommand, AnEditedPolicyFileRunsItsJobAgain) {
  ASSERT_EQ(std::system(("cd " + dir_.path().string() + " && " + HUSH_BINARY +
                         " synthesize world.yaml --out syn > /dev/null 2>&1")
                            .c_str()),
            0);
  fs::copy_file(Out("syn") / "policy_baseline.csv", Out("mine.csv"));
  dir_.Write("mine.yaml", "jobs: [{world: world.yaml, policy: mine.csv}]\nepisodes: 20\n");
  ASSERT_EQ(Sweep(dir_, "mine.yaml --out p --quiet").code, 0);
  EXPECT_NE(Sweep(dir_, "mine.yaml --out p --dry-run").out.find("1 jobs, 1 done"),
            std::string::npos);
  fs::copy_file(Out("syn") / "policy_min_dependency.csv", Out("mine.csv"),
                fs::copy_options::overwrite_existing);
  EXPECT_NE(Sweep(dir_, "mine.yaml --out p --dry-run").out.find("1 jobs, 0 done"),
            std::string::npos);
}

TEST_F(SweepCommand, TheDefaultOutputDirectoryIsMadeAndAnotherSweepsIsRefused) {
  const Result first = Sweep(dir_, "small.yaml --quiet");
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_TRUE(fs::exists(Out("runs") / "sweep-small" / "results" / "results.csv"));
  dir_.Write("other.yaml", "name: other\nworlds: [world.yaml]\nepisodes: 20\n");
  const Result r = Sweep(dir_, "other.yaml --out runs/sweep-small");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("holds the sweep `small`"), std::string::npos) << r.out;
}

// One writer per --out: a sweep into a directory another process is
// writing is refused (exit 2, naming the holder), or waits with --wait.
TEST_F(SweepCommand, ASecondWriterOfTheDirectoryIsRefusedOrWaits) {
  auto held = std::make_unique<OutputLock>(Out("a"), Out("a"), false);
  const Result refused = Sweep(dir_, "small.yaml --out a --quiet");
  EXPECT_EQ(refused.code, 2) << refused.out;
  EXPECT_NE(refused.out.find("is being written by hush process " + std::to_string(::getpid())),
            std::string::npos)
      << refused.out;
  EXPECT_FALSE(fs::exists(Out("a")));
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    held.reset();
  });
  const Result waited = Sweep(dir_, "small.yaml --out a --quiet --wait");
  release.join();
  EXPECT_EQ(waited.code, 0) << waited.out;
  EXPECT_EQ(Lines(Table("a")), 5);
  EXPECT_FALSE(fs::exists(Out(".a.hush-lock")));
}

TEST_F(SweepCommand, MissingFilesAreErrorsOfTheSweepFile) {
  dir_.Write("missing.yaml", "episodes: 20\njobs:\n  - {world: world.yaml, policy: basline}\n");
  Result r = Sweep(dir_, "missing.yaml --out a");
  EXPECT_EQ(r.code, 2);
  // Where the policy is named, in an explicit job and in a vary list.
  EXPECT_NE(r.out.find("missing.yaml:3:33: policy is baseline, min_dependency or a policy CSV"),
            std::string::npos)
      << r.out;
  dir_.Write("varied.yaml", "worlds: [world.yaml]\nvary:\n  policy: [baseline, gone.csv]\n");
  r = Sweep(dir_, "varied.yaml --out a --dry-run");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("varied.yaml:3:22: policy is baseline"), std::string::npos) << r.out;
  dir_.Write("nowhere.yaml", "worlds:\n  - world.yaml\n  - elsewhere.yaml\n");
  r = Sweep(dir_, "nowhere.yaml --out a --dry-run");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nowhere.yaml:3:5: the world file"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Out("a")));
  // --dry-run checks --out as a run would.
  std::ofstream(Out("afile")) << "x\n";
  EXPECT_EQ(Sweep(dir_, "small.yaml --out afile --dry-run").code, 2);
}

TEST_F(SweepCommand, BadInputExitsWith2AndWritesNothing) {
  dir_.Write("typo.yaml", "worlds: [world.yaml]\nvary:\n  sead: [1]\n");
  Result r = Sweep(dir_, "typo.yaml --out a");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("typo.yaml:3:3: unknown key `sead`"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Out("a")));
  dir_.Write("missing.yaml", "worlds: [nowhere.yaml]\n");
  r = Sweep(dir_, "missing.yaml --out a");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nowhere.yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(Out("a")));
  // A directory of someone else's files is not a sweep's.
  fs::create_directories(Out("theirs"));
  std::ofstream(Out("theirs") / "notes.txt") << "mine\n";
  r = Sweep(dir_, "small.yaml --out theirs");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("holds files hush did not write"), std::string::npos) << r.out;
  EXPECT_EQ(ReadFile(Out("theirs") / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(Out("theirs") / "jobs"));
}

// What each job would find when it builds the world's game is found when
// the sweep is planned: nothing runs, nothing is written.
TEST_F(SweepCommand, AGoalNoJobCanReachStopsTheSweepBeforeAnyJob) {
  dir_.Write("walled.yaml",
             "name: walled\ngrid:\n  layout: |\n    S1 M  G1\n    S2 M  G2\n  slip: 0.05\n");
  dir_.Write("walled_sweep.yaml",
             "worlds: [world.yaml, walled.yaml]\nvary: {policy: [baseline, min_dependency]}\n");
  for (const char* flags : {" --dry-run", ""}) {
    const Result r = Sweep(dir_, std::string("walled_sweep.yaml --out w") + flags);
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(r.out.find("walled.yaml:"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("goal is unreachable from its start"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(Out("w"))) << flags;
  }
}

TEST_F(SweepCommand, FullOutputsAddHeatmapsAndAVideo) {
  dir_.Write("full.yaml", "worlds: [world.yaml]\nepisodes: 20\noutputs: full\ncomm: none\n");
  ASSERT_EQ(Sweep(dir_, "full.yaml --out f --quiet").code, 0);
  int jobs = 0;
  for (const auto& entry : fs::directory_iterator(Out("f") / "jobs")) {
    ++jobs;
    // Named as `hush run` names them: policy and robot names.
    for (const char* file : {"heatmap_pi_MD_robot1_grid.png", "heatmap_pi_MD_robot2_grid.png",
                             "video.mp4", "video.png"}) {
      EXPECT_GT(fs::file_size(entry.path() / file), 1000u) << file;
    }
  }
  EXPECT_EQ(jobs, 1);
}

// Rows of results/index.html's table in `html`, by their job numbers.
std::vector<int> JobOrder(const std::string& html) {
  std::vector<int> order;
  const std::string mark = "<tr><td data-sort=\"";
  for (auto at = html.find(mark); at != std::string::npos; at = html.find(mark, at + 1)) {
    order.push_back(std::atoi(html.c_str() + at + mark.size()));
  }
  return order;
}

TEST_F(SweepCommand, ThePageHasTheTableTheWarningsOfEachJobAndItsLinks) {
  // beta 30 makes pi_MD fail fast: a warning of job 2 alone.
  dir_.Write("page.yaml",
             "name: page\nworlds: [world.yaml]\nepisodes: 40\ncomm: none\n"
             "vary:\n  policy: [baseline, min_dependency]\n  correlation_weight: [0.4, 30]\n");
  const Result r = Sweep(dir_, "page.yaml --out p --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  // Printed as it happens, named by its job.
  EXPECT_NE(r.out.find("warning: job 2 (world min_dependency beta=30 comm=none episodes=40): "
                       "pi_MD reaches the goals with probability 0.000"),
            std::string::npos)
      << r.out;
  const std::string html = ReadFile(Out("p") / "results" / "index.html");
  const std::string summary = ReadFile(Out("p") / "results" / "summary.md");
  EXPECT_EQ(JobOrder(html), (std::vector<int>{0, 1, 2}));
  for (const auto& entry : fs::directory_iterator(Out("p") / "jobs")) {
    const std::string link = "../jobs/" + entry.path().filename().string() + "/";
    EXPECT_NE(html.find("<a href=\"" + link + "\">"), std::string::npos) << link;
    EXPECT_NE(summary.find("](" + link + ")"), std::string::npos) << link;
  }
  for (const std::string* page : {&html, &summary}) {
    EXPECT_NE(page->find("job 2 (world min_dependency beta=30 comm=none episodes=40): pi_MD "
                         "reaches the goals with probability 0.000"),
              std::string::npos);
    EXPECT_NE(page->find("success_vs_beta_world.png"), std::string::npos);
    EXPECT_NE(page->find("0.000 [0.000, 0.088]"), std::string::npos);  // 0 of 40, Wilson
  }
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing from a network
  EXPECT_NE(html.find("<script>"), std::string::npos);
}

// The table's script, run by a browser: a click on a header sorts by that
// column, a second click reverses. Skipped where Chromium is not installed.
TEST_F(SweepCommand, ThePagesTableSortsByAClickedColumn) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "skipped: no /usr/bin/chromium";
  dir_.Write("page.yaml",
             "name: page\nworlds: [world.yaml]\nepisodes: 40\ncomm: none\n"
             "vary:\n  policy: [baseline, min_dependency]\n  correlation_weight: [0.4, 30]\n");
  ASSERT_EQ(Sweep(dir_, "page.yaml --out p --quiet").code, 0);
  const std::string html = ReadFile(Out("p") / "results" / "index.html");
  const std::size_t column = 4;  // job, id, policy, beta, success (one world: no world column)
  auto order_after = [&](int clicks) {
    std::string clicked = html;
    std::string script = "<script>var h = document.querySelectorAll('th');";
    for (int k = 0; k < clicks; ++k) script += "h[" + std::to_string(column) + "].click();";
    clicked.insert(clicked.rfind("</body>"), script + "</script>");
    const fs::path page = Out("p") / "results" / "clicked.html";
    std::ofstream(page) << clicked;
    const fs::path dom = dir_.path() / "dom.html";
    const std::string command =
        "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu "
        "--user-data-dir=" +
        (dir_.path() / "chrome").string() + " --dump-dom file://" + page.string() + " > " +
        dom.string() + " 2>/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0);
    return JobOrder(ReadFile(dom));
  };
  // Success: job 2 fails fast (0.000), then pi_base, then pi_MD at beta 0.4.
  const std::vector<int> up = order_after(1);
  ASSERT_EQ(up.size(), 3u);
  EXPECT_EQ(up.front(), 2);
  EXPECT_EQ(order_after(2), (std::vector<int>(up.rbegin(), up.rend())));
}

// MPI comes in only under mpirun, from libhush_mpi.so: the binary itself
// needs no MPI library, so it runs where none is installed.
TEST(SweepBinary, LinksNoMpiLibrary) {
  testing::TempDir dir;
  const fs::path libraries = dir.path() / "ldd.txt";
  ASSERT_EQ(std::system(("ldd " + std::string(HUSH_BINARY) + " > " + libraries.string()).c_str()),
            0);
  const std::string text = ReadFile(libraries);
  EXPECT_NE(text.find("libc.so"), std::string::npos) << text;  // ldd did list them
  EXPECT_EQ(text.find("libmpi"), std::string::npos) << text;
}

#ifdef HUSH_MPIEXEC
// mpirun as the tests launch it (tests/CMakeLists.txt): root allowed, no
// single-copy shared memory, oversubscribed.
std::string Mpirun(int ranks) {
  return "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
         "OMPI_MCA_btl_vader_single_copy_mechanism=none " HUSH_MPIEXEC " --oversubscribe -n " +
         std::to_string(ranks);
}

TEST_F(SweepCommand, OneAndTwoMpiRanksGiveTheTableOfOneProcess) {
  ASSERT_EQ(Sweep(dir_, "small.yaml --out local --quiet").code, 0);
  const Result one = Sweep(dir_, "small.yaml --out rank1 --quiet --threads 1", Mpirun(1));
  ASSERT_EQ(one.code, 0) << one.out;
  const Result two = Sweep(dir_, "small.yaml --out rank2 --quiet --threads 1", Mpirun(2));
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_EQ(Table("rank1"), Table("local"));
  EXPECT_EQ(Table("rank2"), Table("local"));
  EXPECT_EQ(Table("rank2", "results.dat"), Table("local", "results.dat"));
  const nlohmann::json timings =
      nlohmann::json::parse(ReadFile(Out("rank2") / "results" / "timings.json"));
  EXPECT_EQ(timings["ranks"], 2);
  // Rank 0 alone prints the sweep's lines.
  EXPECT_EQ(two.out.find("jobs complete"), two.out.rfind("jobs complete")) << two.out;
}

// The shared filesystem of a cluster is often one without RENAME_EXCHANGE
// (NFS, FUSE): two ranks write their jobs there, the table is a local run's.
TEST_F(SweepCommand, TwoRanksOnAFuseMountGiveTheTableOfALocalRun) {
  const testing::FuseMount mount;
  if (!mount.mounted()) GTEST_SKIP() << "skipped: no FUSE";
  ASSERT_EQ(Sweep(dir_, "small.yaml --out local --quiet").code, 0);
  const fs::path shared = mount.path() / "sweep";
  const Result two =
      Sweep(dir_, "small.yaml --out " + shared.string() + " --quiet --threads 1", Mpirun(2));
  ASSERT_EQ(two.code, 0) << two.out;
  EXPECT_EQ(ReadFile(shared / "results" / "results.csv"), Table("local"));
  int jobs = 0;
  for (const auto& entry : fs::directory_iterator(shared / "jobs")) {
    ++jobs;
    EXPECT_TRUE(fs::exists(entry.path() / "result.json")) << entry.path();
  }
  EXPECT_EQ(jobs, 4);
  // A rerun there finds every job complete.
  const Result again = Sweep(dir_, "small.yaml --out " + shared.string(), Mpirun(2));
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("4 complete from an earlier run, 0 to run"), std::string::npos)
      << again.out;
}

TEST_F(SweepCommand, OtherCommandsRefuseSeveralRanksOnce) {
  const std::string cd = "cd " + dir_.path().string() + " && ";
  const int status = std::system(
      (cd + Mpirun(2) + " " + HUSH_BINARY + " abstract world.yaml > refused.txt 2>&1").c_str());
  EXPECT_NE(status, 0);
  const std::string printed = ReadFile(dir_.path() / "refused.txt");
  const std::string message = "only `hush sweep` and `hush evaluate` share their work";
  EXPECT_NE(printed.find(message), std::string::npos) << printed;
  EXPECT_EQ(printed.find(message), printed.rfind(message)) << printed;
}

TEST_F(SweepCommand, EvaluateOverTwoRanksGivesTheReportOfOneProcess) {
  const std::string args =
      " evaluate world.yaml --policy baseline --comm bernoulli:0.5 "
      "--episodes 101 --quiet --out ";
  const std::string hush = std::string(HUSH_BINARY);
  const std::string cd = "cd " + dir_.path().string() + " && ";
  ASSERT_EQ(std::system((cd + hush + args + "e1 > /dev/null 2>&1").c_str()), 0);
  ASSERT_EQ(std::system((cd + Mpirun(2) + " " + hush + args + "e2 > mpi.txt 2>&1").c_str()), 0)
      << ReadFile(dir_.path() / "mpi.txt");
  EXPECT_EQ(ReadFile(Out("e1") / "report.json"), ReadFile(Out("e2") / "report.json"));
  const std::string printed = ReadFile(dir_.path() / "mpi.txt");
  EXPECT_EQ(printed.find("101 episodes"), printed.rfind("101 episodes")) << printed;
}
#endif

}  // namespace
}  // namespace hush
