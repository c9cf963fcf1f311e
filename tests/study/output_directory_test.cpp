#include "study/output_directory.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "tests/fixture.h"

extern char** environ;

namespace hush {
namespace {

namespace fs = std::filesystem;
using Snapshot = std::map<std::string, std::string>;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every entry under `root` by relative path: a file's bytes, "dir", or a
// symlink's target.
Snapshot TakeSnapshot(const fs::path& root) {
  Snapshot snapshot;
  for (const fs::directory_entry& entry : fs::recursive_directory_iterator(root)) {
    const std::string name = fs::relative(entry.path(), root).string();
    if (entry.is_symlink()) {
      snapshot[name] = "symlink:" + fs::read_symlink(entry.path()).string();
    } else if (entry.is_directory()) {
      snapshot[name] = "dir";
    } else {
      snapshot[name] = "file:" + ReadText(entry.path());
    }
  }
  return snapshot;
}

// A directory tree hush did not write: a nested file, a plain one.
void WriteForeignTree(const fs::path& dir) {
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "thesis.tex") << "\\chapter{Results}\n";
  std::ofstream(dir / "notes.txt") << "keep me\n";
}

// The files the manifest of `dir` lists, sorted.
std::set<std::string> ManifestFiles(const fs::path& dir) {
  const nlohmann::json manifest = nlohmann::json::parse(ReadText(dir / kManifestName));
  return manifest["files"].get<std::set<std::string>>();
}

// The regular files of `dir` besides the manifest.
std::set<std::string> FilesIn(const fs::path& dir) {
  std::set<std::string> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && name != kManifestName) files.insert(name);
  }
  return files;
}

// Entries of `parent` named like a staging directory of `name`.
std::vector<std::string> StagingDirectories(const fs::path& parent, const std::string& name) {
  std::vector<std::string> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(parent)) {
    const std::string entry_name = entry.path().filename().string();
    if (entry_name.rfind(name + ".partial-", 0) == 0) found.push_back(entry_name);
  }
  return found;
}

// A staging directory as a killed run leaves it: hush's marker, nobody
// holding its lock, a half-written file.
void WriteKilledRunStaging(const fs::path& staging) {
  fs::create_directories(staging);
  std::ofstream(staging / kStagingMarkerName) << "hush staging directory of process 1\n";
  std::ofstream(staging / "report.json") << "{\"half";
}

bool IsRoot() { return ::geteuid() == 0; }

// ---------------------------------------------------------------------------
// The OutputDirectory class.

TEST(OutputDirectory, CommitWritesEveryStagedFileAndAManifestListingExactlyThem) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  {
    OutputDirectory output(out, {"test", false});
    ASSERT_TRUE(fs::is_directory(output.path()));
    EXPECT_FALSE(fs::exists(out));
    output.Write("a.txt", "alpha\n");
    // A writer other than Write() uses the staging path directly.
    std::ofstream(output.path() / "b.csv") << "x,y\n";
    output.Commit();
  }
  EXPECT_EQ(ReadText(out / "a.txt"), "alpha\n");
  EXPECT_EQ(ReadText(out / "b.csv"), "x,y\n");
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"a.txt", "b.csv"}));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  const nlohmann::json manifest = nlohmann::json::parse(ReadText(out / kManifestName));
  EXPECT_EQ(manifest["command"], "test");
  EXPECT_FALSE(manifest["hush_version"].get<std::string>().empty());
  EXPECT_FALSE(fs::exists(out / kStagingMarkerName));
  EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
}

TEST(OutputDirectory, WithoutCommitTheStagingGoesAndTheEarlierOutputStays) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  {
    OutputDirectory first(out, {"test", false});
    first.Write("a.txt", "first\n");
    first.Commit();
  }
  const Snapshot before = TakeSnapshot(out);
  {
    OutputDirectory second(out, {"test", false});
    second.Write("a.txt", "second\n");
    second.Write("b.txt", "second\n");
  }
  EXPECT_EQ(TakeSnapshot(out), before);
  EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
}

TEST(OutputDirectory, ReplacesAnEarlierOutputAndDropsItsFilesThisRunDoesNotWrite) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{"a.txt", "b.txt"}, std::vector<std::string>{"a.txt", "c.txt"}}) {
    OutputDirectory output(out, {"test", false});
    for (const std::string& name : names) output.Write(name, names.back());
    output.Commit();
  }
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"a.txt", "c.txt"}));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  EXPECT_EQ(ReadText(out / "a.txt"), "c.txt");
  EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
}

TEST(OutputDirectory, AnEmptyExistingDirectoryIsUsed) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  fs::create_directory(out);
  OutputDirectory output(out, {"test", false});
  output.Write("a.txt", "a");
  output.Commit();
  EXPECT_EQ(FilesIn(out), std::set<std::string>{"a.txt"});
}

TEST(OutputDirectory, AForeignDirectoryIsRefusedAtConstructionAndKept) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot before = TakeSnapshot(temp.path());
  try {
    OutputDirectory output(out, {"test", false});
    FAIL() << "a foreign directory was accepted";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("--out " + out.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--force"), std::string::npos) << e.what();
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputDirectory, AnOutputWithAFileAddedByTheUserIsNoLongerHushsAlone) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  {
    OutputDirectory output(out, {"test", false});
    output.Write("a.txt", "a");
    output.Commit();
  }
  std::ofstream(out / "my_notes.md") << "mine\n";
  const Snapshot before = TakeSnapshot(temp.path());
  EXPECT_THROW(OutputDirectory(out, {"test", false}), OutputError);
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputDirectory, AManifestNamingFilesOutsideItsDirectoryIsNotHushs) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  fs::create_directories(out);
  std::ofstream(temp.path() / "precious.txt") << "precious\n";
  std::ofstream(out / "precious.txt") << "also precious\n";
  std::ofstream(out / kManifestName)
      << R"({"format": "hush output manifest 1", "files": ["../precious.txt", "precious.txt"]})";
  const Snapshot before = TakeSnapshot(temp.path());
  EXPECT_THROW(OutputDirectory(out, {"test", false}), OutputError);
  {
    // With --force the directory is foreign, its manifest included: the
    // commit would replace the manifest, so it is refused as well.
    OutputDirectory output(out, {"test", true});
    output.Write("a.txt", "a");
    EXPECT_THROW(output.Commit(), OutputError);
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputDirectory, ForceKeepsForeignFilesAndReplacesOnlyHushsOwn) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  for (const std::vector<std::string>& names :
       {std::vector<std::string>{"a.txt", "b.txt"}, std::vector<std::string>{"a.txt", "c.txt"}}) {
    OutputDirectory output(out, {"test", true});
    for (const std::string& name : names) output.Write(name, names.back());
    output.Commit();
  }
  Snapshot after = TakeSnapshot(out);
  EXPECT_EQ(after["a.txt"], "file:c.txt");
  EXPECT_EQ(after["c.txt"], "file:c.txt");
  EXPECT_EQ(after.count("b.txt"), 0u);
  EXPECT_EQ(ManifestFiles(out), (std::set<std::string>{"a.txt", "c.txt"}));
  for (const char* name : {"a.txt", "c.txt", kManifestName}) after.erase(name);
  EXPECT_EQ(after, foreign);
  EXPECT_TRUE(StagingDirectories(temp.path(), "thesis").empty());
}

TEST(OutputDirectory, ForceNeverReplacesAForeignFileOfTheSameName) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  std::ofstream(out / "summary.md") << "my own summary\n";
  const Snapshot before = TakeSnapshot(temp.path());
  {
    OutputDirectory output(out, {"test", true});
    output.Write("summary.md", "hush's summary\n");
    output.Write("report.json", "{}\n");
    try {
      output.Commit();
      FAIL() << "a foreign file was replaced";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("summary.md"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputDirectory, ForeignFilesAppearingDuringTheRunStopTheCommit) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  Snapshot before;
  {
    OutputDirectory output(out, {"test", false});
    output.Write("a.txt", "a");
    WriteForeignTree(out);
    before = TakeSnapshot(out);
    EXPECT_THROW(output.Commit(), OutputError);
  }
  EXPECT_EQ(TakeSnapshot(out), before);
  EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
}

TEST(OutputDirectory, RefusesPathsItMustNeverReplace) {
  testing::TempDir temp;
  const fs::path file = temp.Write("world.yaml", "grid: {}\n");
  fs::create_symlink(temp.path() / "missing", temp.path() / "dangling");
  fs::create_symlink(file, temp.path() / "to_file");
  const Snapshot before = TakeSnapshot(temp.path());
  for (const fs::path& out :
       {file, temp.path() / "dangling", temp.path() / "to_file", fs::path("/"), fs::current_path(),
        fs::current_path().parent_path(), temp.path() / "no" / "such" / "parent", file / "out"}) {
    EXPECT_THROW(OutputDirectory(out, {"test", true}), OutputError) << out;
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputDirectory, ASymlinkToAnOutputIsFollowed) {
  testing::TempDir temp;
  const fs::path real = temp.path() / "real";
  const fs::path link = temp.path() / "link";
  fs::create_directory(real);
  fs::create_directory_symlink(real, link);
  for (const char* text : {"one", "two"}) {
    OutputDirectory output(link, {"test", false});
    output.Write("a.txt", text);
    output.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(link));
  EXPECT_EQ(ReadText(real / "a.txt"), "two");
}

TEST(OutputDirectory, AParentThatTakesNoDirectoriesIsRefusedAtConstruction) {
  // /proc takes no new directories, whoever asks.
  EXPECT_THROW(OutputDirectory("/proc/hush-output-test", {"test", false}), OutputError);
}

TEST(OutputDirectory, AReadOnlyParentIsRefusedAtConstruction) {
  if (IsRoot()) GTEST_SKIP() << "root writes into a mode-555 directory";
  testing::TempDir temp;
  fs::create_directory(temp.path() / "locked");
  fs::permissions(temp.path() / "locked", fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(OutputDirectory(temp.path() / "locked" / "out", {"test", false}), OutputError);
  fs::permissions(temp.path() / "locked", fs::perms::owner_all);
}

TEST(OutputDirectory, AFailedWriteThrowsNamingTheFile) {
  // /dev/full: every write fails with ENOSPC, even for root.
  try {
    WriteFileChecked("/dev/full", "summary\n");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
  // A directory where the file should go: the create fails, even for root.
  testing::TempDir temp;
  OutputDirectory output(temp.path() / "out", {"test", false});
  fs::create_directory(output.path() / "summary.md");
  try {
    output.Write("summary.md", "text");
    FAIL() << "a write over a directory succeeded";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("summary.md"), std::string::npos) << e.what();
  }
}

TEST(OutputDirectory, AReadOnlyStagingDirectoryFailsTheWrite) {
  if (IsRoot()) GTEST_SKIP() << "root writes into a read-only directory";
  testing::TempDir temp;
  OutputDirectory output(temp.path() / "out", {"test", false});
  fs::permissions(output.path(), fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(output.Write("summary.md", "text"), OutputError);
  fs::permissions(output.path(), fs::perms::owner_all);
}

TEST(OutputDirectory, RemovesStaleStagingOnlyWhenMarkedAndNotHeld) {
  testing::TempDir temp;
  const fs::path parent = temp.path();
  WriteKilledRunStaging(parent / "out.partial-11");
  // A live writer: the marker's lock is held.
  WriteKilledRunStaging(parent / "out.partial-12");
  const int held = ::open((parent / "out.partial-12" / kStagingMarkerName).c_str(), O_RDONLY);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  // Not hush's: no marker, or not a staging name.
  fs::create_directories(parent / "out.partial-13");
  std::ofstream(parent / "out.partial-13" / "data.csv") << "1,2\n";
  WriteKilledRunStaging(parent / "out.partial-mine");
  WriteKilledRunStaging(parent / "other.partial-14");
  Snapshot kept = TakeSnapshot(parent);
  std::erase_if(kept, [](const auto& entry) { return entry.first.starts_with("out.partial-11"); });
  {
    OutputDirectory output(parent / "out", {"test", false});
    output.Write("a.txt", "a");
    output.Commit();
  }
  ::close(held);
  Snapshot after = TakeSnapshot(parent);
  std::erase_if(after, [](const auto& entry) {
    return entry.first == "out" || entry.first.starts_with("out/");
  });
  EXPECT_EQ(after, kept);
  EXPECT_FALSE(fs::exists(parent / "out.partial-11"));
}

// ---------------------------------------------------------------------------
// End to end: the hush binary.

// Runs `command` under /bin/sh without waiting; returns its pid.
pid_t Spawn(const std::string& command) {
  const char* argv[] = {"sh", "-c", command.c_str(), nullptr};
  pid_t pid = 0;
  EXPECT_EQ(::posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return pid;
}

// The exit code of `pid`, or 1000 + the signal that killed it.
int Wait(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

int RunShell(const std::string& command) { return Wait(Spawn(command)); }

// A hush command line on the small paper map, about 0.2 s.
std::string Hush(const std::string& command, const fs::path& out, const std::string& extra = "") {
  return std::string(HUSH_BINARY) + " " + command + " '" +
         testing::WorldPath("paper_two_agent").string() + "' --out '" + out.string() +
         "' --episodes 50 --iterations 1 --single-start --threads 1 " +
         (command == "tradeoff" ? "--betas 0.1 " : "") + extra;
}

// True if `log` is one error line about `--out out`: hush stopped before
// computing anything (computations log).
bool IsOnlyAnOutError(const std::string& log, const std::string& out) {
  return log.starts_with("hush: error: --out " + out + ":") &&
         std::count(log.begin(), log.end(), '\n') == 1;
}

// `command` with stderr sent to `log`.
std::string Logged(const std::string& command, const fs::path& log) {
  return command + " 2> '" + log.string() + "'";
}

TEST(HushOutput, AForeignDirectorySurvivesByteForByteAndExitsTwo) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot before = TakeSnapshot(temp.path());
  for (const char* command : {"synthesize", "tradeoff"}) {
    const fs::path log = temp.path().parent_path() / (temp.path().filename().string() + ".log");
    EXPECT_EQ(RunShell(Logged(Hush(command, out), log)), 2) << command;
    const std::string message = ReadText(log);
    fs::remove(log);
    EXPECT_TRUE(IsOnlyAnOutError(message, out.string())) << message;
    EXPECT_EQ(TakeSnapshot(temp.path()), before) << command;
  }
}

TEST(HushOutput, AnEarlierOutputIsReplacedWhole) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  ASSERT_EQ(RunShell(Hush("synthesize", out, "2>/dev/null")), 0);
  ASSERT_TRUE(fs::exists(out / "policy_min_dependency.csv"));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  ASSERT_EQ(RunShell(Hush("tradeoff", out, "2>/dev/null")), 0);
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"tradeoff.csv", "tradeoff.dat", "tradeoff.png"}));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
}

TEST(HushOutput, ForceKeepsForeignFilesByteForByteAndAddsHushs) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  ASSERT_EQ(RunShell(Hush("synthesize", out, "--force 2>/dev/null")), 0);
  Snapshot after = TakeSnapshot(out);
  const std::set<std::string> hush_files = ManifestFiles(out);
  EXPECT_TRUE(hush_files.count("report.json"));
  EXPECT_TRUE(hush_files.count("summary.md"));
  for (const std::string& name : hush_files) EXPECT_EQ(after.erase(name), 1u) << name;
  after.erase(kManifestName);
  EXPECT_EQ(after, foreign);
}

TEST(HushOutput, RefusedPathsExitTwoAndChangeNothing) {
  testing::TempDir temp;
  const fs::path home = temp.path() / "home";
  const fs::path work = temp.path() / "work";
  fs::create_directories(home);
  fs::create_directories(work);
  std::ofstream(home / ".bashrc") << "export PATH\n";
  const fs::path world = work / "world.yaml";
  fs::copy_file(testing::WorldPath("paper_two_agent"), world);
  const Snapshot before = TakeSnapshot(temp.path());
  // `~` expands to $HOME, here a directory of the test's.
  const std::string prefix =
      "cd '" + work.string() + "' && export HOME='" + home.string() + "' && ";
  const std::string args = " --episodes 50 --iterations 1 --single-start --threads 1";
  const std::string hush = std::string(HUSH_BINARY) + " synthesize world.yaml --out ";
  for (const std::string& out :
       {std::string("world.yaml"), world.string(), std::string("/"), std::string("."),
        std::string(".."), std::string("./"), std::string("~"), home.string() + "/"}) {
    const fs::path log = temp.path().parent_path() / (temp.path().filename().string() + ".log");
    EXPECT_EQ(RunShell(Logged(prefix + hush + out + args, log)), 2) << out;
    const std::string message = ReadText(log);
    fs::remove(log);
    EXPECT_TRUE(IsOnlyAnOutError(message, out == "~" ? home.string() : out)) << message;
    EXPECT_EQ(TakeSnapshot(temp.path()), before) << out;
  }
}

TEST(HushOutput, AnUnwritableParentIsRefusedBeforeAnyComputation) {
  testing::TempDir temp;
  const fs::path log = temp.path() / "log";
  EXPECT_EQ(RunShell(Logged(Hush("synthesize", "/proc/hush-output-test"), log)), 2);
  EXPECT_TRUE(IsOnlyAnOutError(ReadText(log), "/proc/hush-output-test")) << ReadText(log);
}

TEST(HushOutput, ATrailingSlashNamesTheSameDirectory) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  const std::string slashed = out.string() + "/";
  ASSERT_EQ(RunShell(Hush("tradeoff", slashed, "2>/dev/null")), 0);
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"tradeoff.csv", "tradeoff.dat", "tradeoff.png"}));
  ASSERT_EQ(RunShell(Hush("synthesize", slashed, "2>/dev/null")), 0);
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(temp.path())) {
    entries.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(entries, std::vector<std::string>{"out"});
}

// Starts a run of a few seconds and waits until it computes (its log shows
// the game); returns its pid.
pid_t StartLongRun(const fs::path& out, const fs::path& log) {
  const std::string command =
      "exec " + std::string(HUSH_BINARY) + " synthesize '" +
      testing::WorldPath("paper_three_agent").string() + "' --out '" + out.string() +
      "' --episodes 100 --iterations 1000 --single-start --threads 1 2> '" + log.string() + "'";
  const pid_t pid = Spawn(command);
  for (int poll = 0; poll < 6000 && ReadText(log).find("synthesizing") == std::string::npos;
       ++poll) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return pid;
}

TEST(HushOutput, AnInterruptedRunLeavesNeitherOutputNorStaging) {
  for (int signal_number : {SIGINT, SIGTERM}) {
    testing::TempDir temp;
    const fs::path out = temp.path() / "out";
    const fs::path log = temp.path() / "log";
    const pid_t pid = StartLongRun(out, log);
    ASSERT_EQ(StagingDirectories(temp.path(), "out").size(), 1u) << ReadText(log);
    ::kill(pid, signal_number);
    EXPECT_EQ(Wait(pid), 128 + signal_number) << ReadText(log);
    EXPECT_FALSE(fs::exists(out));
    EXPECT_TRUE(StagingDirectories(temp.path(), "out").empty());
  }
}

TEST(HushOutput, AKilledRunsStagingIsCleanedAndALookalikeIsKept) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  const fs::path log = temp.path() / "log";
  const pid_t pid = StartLongRun(out, log);
  ::kill(pid, SIGKILL);
  ASSERT_EQ(Wait(pid), 1000 + SIGKILL);
  const std::vector<std::string> left = StagingDirectories(temp.path(), "out");
  ASSERT_EQ(left.size(), 1u);
  ASSERT_TRUE(fs::exists(temp.path() / left[0] / kStagingMarkerName));
  // Named like staging, not hush's.
  const fs::path lookalike = temp.path() / "out.partial-99999999";
  fs::create_directories(lookalike);
  std::ofstream(lookalike / "data.csv") << "1,2\n";
  const Snapshot lookalike_before = TakeSnapshot(lookalike);

  ASSERT_EQ(RunShell(Hush("synthesize", out, "2>/dev/null")), 0);
  EXPECT_FALSE(fs::exists(temp.path() / left[0]));
  EXPECT_EQ(TakeSnapshot(lookalike), lookalike_before);
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
}

TEST(HushOutput, ConcurrentWritersLeaveOneCompleteOutput) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  std::vector<pid_t> writers;
  std::vector<fs::path> logs;
  for (int seed = 1; seed <= 4; ++seed) {
    logs.push_back(temp.path().parent_path() /
                   (temp.path().filename().string() + "-" + std::to_string(seed) + ".log"));
    writers.push_back(
        Spawn(Logged(Hush("synthesize", out, "--seed " + std::to_string(seed)), logs.back())));
  }
  for (size_t k = 0; k < writers.size(); ++k) {
    EXPECT_EQ(Wait(writers[k]), 0) << ReadText(logs[k]);
    fs::remove(logs[k]);
  }
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  EXPECT_EQ(FilesIn(out).size(), 9u);
  // report.json and summary.md come from the same writer.
  const nlohmann::json report = nlohmann::json::parse(ReadText(out / "report.json"));
  const std::string seed = std::to_string(report["evaluation"]["seed"].get<long long>());
  EXPECT_NE(ReadText(out / "summary.md").find("Monte Carlo seed " + seed + ","), std::string::npos);
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(temp.path())) {
    entries.push_back(entry.path().filename().string());
  }
  EXPECT_EQ(entries, std::vector<std::string>{"out"});
}

}  // namespace
}  // namespace hush
