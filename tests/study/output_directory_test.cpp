#include "study/output_directory.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "tests/fixture.h"
#include "tests/fuse_mount.h"

extern char** environ;

namespace hush {
namespace {

namespace fs = std::filesystem;
using testing::FuseMount;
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

// Entries of `parent` named like a staging directory of `name`, of this
// version (.NAME.hush-staging-PID-HEX) or an earlier one (NAME.partial-PID).
std::vector<std::string> StagingDirectories(const fs::path& parent, const std::string& name) {
  std::vector<std::string> found;
  for (const fs::directory_entry& entry : fs::directory_iterator(parent)) {
    const std::string entry_name = entry.path().filename().string();
    if (entry_name.starts_with(name + ".partial-") ||
        entry_name.starts_with("." + name + ".hush-staging-")) {
      found.push_back(entry_name);
    }
  }
  return found;
}

// Every entry of `parent` that hush names after the output `name`: staging,
// a previous output moved aside, the lock file.
std::vector<std::string> Beside(const fs::path& parent, const std::string& name) {
  std::vector<std::string> found = StagingDirectories(parent, name);
  for (const fs::directory_entry& entry : fs::directory_iterator(parent)) {
    const std::string entry_name = entry.path().filename().string();
    if (entry_name.starts_with("." + name + ".hush-") &&
        !entry_name.starts_with("." + name + ".hush-staging-")) {
      found.push_back(entry_name);
    }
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
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
  // With --force the directory is foreign, its manifest included: a commit
  // would replace the manifest, so it is refused at once, before any work.
  EXPECT_THROW(OutputDirectory(out, {"test", true}), OutputError);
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
  EXPECT_TRUE(Beside(temp.path(), "thesis").empty());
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

// A foreign file with the name of one the command always writes: refused
// before any computation (the constructor), not after it at the commit.
TEST(OutputDirectory, ForceRefusesAForeignFileOfAnAlwaysWrittenNameAtOnce) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  std::ofstream(out / "index.html") << "my own page\n";
  const Snapshot before = TakeSnapshot(temp.path());
  try {
    OutputDirectory output(out, {.command = "test", .force = true, .writes = {"index.html"}});
    FAIL() << "the collision was found only at the commit";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("index.html"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("would replace"), std::string::npos) << e.what();
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
  // Names the command does not always write are still merged beside.
  OutputDirectory output(out, {.command = "test", .force = true, .writes = {"report.json"}});
  output.Write("report.json", "{}\n");
  output.Commit();
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_TRUE(fs::exists(out / "index.html"));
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
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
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
  // Staging of an earlier hush version: only marked and unheld is removed.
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
  // An earlier version's staging of this very process, unmarked (killed as it
  // was made): no longer in the way.
  fs::create_directories(parent / ("out.partial-" + std::to_string(::getpid())));
  Snapshot kept = TakeSnapshot(parent);
  // (Exact names: this process's PID may begin with 11.)
  std::erase_if(kept, [](const auto& entry) {
    return entry.first == "out.partial-11" || entry.first.starts_with("out.partial-11/");
  });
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

// Staging named by this version is hush's from the instant it is made: a dead
// one goes, with its marker or without (killed before the marker, or during a
// commit), but only the files hush can tell its own.
TEST(OutputDirectory, RemovesDeadStagingByItsNameAndKeepsForeignFilesInIt) {
  testing::TempDir temp;
  const fs::path parent = temp.path();
  const auto staging = [&](const std::string& suffix) {
    return parent / (".out.hush-staging-" + suffix);
  };
  WriteKilledRunStaging(staging("21-0000abcd"));  // marked, unheld: all goes
  WriteKilledRunStaging(staging("22-0000abcd"));  // marked, held: a live writer
  const int held = ::open((staging("22-0000abcd") / kStagingMarkerName).c_str(), O_RDONLY);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  fs::create_directories(staging("23-0000abcd"));  // killed right after mkdir
  // Killed during a commit: a complete output without its marker.
  fs::create_directories(staging("24-0000abcd"));
  std::ofstream(staging("24-0000abcd") / "report.json") << "{}\n";
  std::ofstream(staging("24-0000abcd") / kManifestName)
      << R"({"format": "hush output manifest 1", "files": ["report.json"]})";
  // Unmarked, with a file no manifest lists: kept whole.
  fs::create_directories(staging("25-0000abcd"));
  std::ofstream(staging("25-0000abcd") / "data.csv") << "1,2\n";
  // Unmarked, an output and a foreign file: hush's file goes, the other stays.
  fs::create_directories(staging("26-0000abcd"));
  std::ofstream(staging("26-0000abcd") / "report.json") << "{}\n";
  std::ofstream(staging("26-0000abcd") / "mine.txt") << "mine\n";
  std::ofstream(staging("26-0000abcd") / kManifestName)
      << R"({"format": "hush output manifest 1", "files": ["report.json"]})";
  WriteKilledRunStaging(parent / ".out.hush-staging-not-a-pid");  // not the pattern
  Snapshot kept = TakeSnapshot(parent);
  std::erase_if(kept, [](const auto& entry) {
    return entry.first.starts_with(".out.hush-staging-21-") ||
           entry.first.starts_with(".out.hush-staging-23-") ||
           entry.first.starts_with(".out.hush-staging-24-") ||
           entry.first.starts_with(".out.hush-staging-26-0000abcd/report.json") ||
           entry.first.starts_with(".out.hush-staging-26-0000abcd/.hush-manifest");
  });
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
}

// ---------------------------------------------------------------------------
// The lock on an output.

std::string ErrorOf(const fs::path& out, const OutputOptions& options) {
  try {
    OutputDirectory output(out, options);
  } catch (const OutputError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputLock, ASecondWriterIsRefusedNamingThePathAndTheHoldersPid) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  OutputDirectory first(out, {"test", false});
  ASSERT_TRUE(fs::exists(temp.path() / ".out.hush-lock"));
  EXPECT_EQ(ReadText(temp.path() / ".out.hush-lock"), std::to_string(::getpid()) + "\n");
  const std::string error = ErrorOf(out, {"test", true});
  EXPECT_NE(error.find("--out " + out.string() + ": " + out.string() +
                       " is being written by hush process " + std::to_string(::getpid())),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("--wait"), std::string::npos) << error;
  // The first writer is undisturbed.
  first.Write("a.txt", "a");
  first.Commit();
  EXPECT_EQ(FilesIn(out), std::set<std::string>{"a.txt"});
}

TEST(OutputLock, ASecondWriterWaitsWithWaitAndTheLastOneWins) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "out";
  auto first = std::make_unique<OutputDirectory>(out, OutputOptions{"test", false});
  first->Write("a.txt", "first");
  std::thread second([&] {
    OutputDirectory output(out, {"test", false, true});
    output.Write("a.txt", "second");
    output.Commit();
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  first->Commit();
  first.reset();
  second.join();
  EXPECT_EQ(ReadText(out / "a.txt"), "second");
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
}

TEST(OutputLock, AKilledHoldersLockFileIsReusedAndRemoved) {
  testing::TempDir temp;
  std::ofstream(temp.path() / ".out.hush-lock") << "99999999\n";
  {
    OutputDirectory output(temp.path() / "out", {"test", false});
    output.Commit();
  }
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
}

TEST(OutputLock, AForeignFileAtTheLockNameIsKept) {
  testing::TempDir temp;
  std::ofstream(temp.path() / ".out.hush-lock") << "my notes\n";
  fs::create_directory(temp.path() / ".dir.hush-lock");
  const Snapshot before = TakeSnapshot(temp.path());
  EXPECT_NE(ErrorOf(temp.path() / "out", {"test", true}).find("is in the way"), std::string::npos);
  EXPECT_NE(ErrorOf(temp.path() / "dir", {"test", true}).find("is in the way"), std::string::npos);
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

TEST(OutputLock, ASweepTreeIsLockedWhileItsTreeLives) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "sweep";
  {
    const OutputTree tree = PrepareOutputTree(out, {"sweep", false}, ".marker", "m\n", {"jobs"});
    EXPECT_EQ(tree.dir, out);
    EXPECT_TRUE(fs::is_directory(out / "jobs"));
    try {
      PrepareOutputTree(out, {"sweep", false}, ".marker", "m\n", {"jobs"});
      FAIL() << "a second sweep into one directory was let in";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find("is being written by hush process"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(Beside(temp.path(), "sweep").empty());
  PrepareOutputTree(out, {"sweep", false}, ".marker", "m\n", {"jobs"});
}

TEST(OutputLock, ScratchNamesAreKnownAsNoOutputs) {
  for (const char* name : {".out.hush-staging-12-0000abcd", ".out.hush-old-7-deadbeef",
                           ".out.hush-lock", "out.partial-12"}) {
    EXPECT_TRUE(IsOutputScratchName(name)) << name;
  }
  for (const char* name : {"out", ".out", "out.partial-x", ".hush-lock", ".out.hush-staging-12"}) {
    EXPECT_FALSE(IsOutputScratchName(name)) << name;
  }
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

// The exit code of a shell whose command was killed with SIGKILL (the shell
// reports 128 + 9, or was replaced by the command).
bool WasKilled(int code) { return code == 128 + SIGKILL || code == 1000 + SIGKILL; }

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

// With --force, a foreign file the command would replace stops it before
// any work: only the --out error is printed, and nothing changes.
TEST(HushOutput, ForceStopsAtOnceOnAForeignFileItWouldReplace) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  std::ofstream(out / "summary.md") << "my own summary\n";
  std::ofstream(out / "tradeoff.csv") << "my own table\n";
  const Snapshot before = TakeSnapshot(temp.path());
  for (const char* command : {"synthesize", "tradeoff"}) {
    const fs::path log = temp.path().parent_path() / (temp.path().filename().string() + ".log");
    EXPECT_EQ(RunShell(Logged(Hush(command, out, "--force"), log)), 2) << command;
    const std::string message = ReadText(log);
    fs::remove(log);
    EXPECT_TRUE(IsOnlyAnOutError(message, out.string())) << message;
    EXPECT_NE(message.find("would replace"), std::string::npos) << message;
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
  EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
    EXPECT_TRUE(Beside(temp.path(), "out").empty());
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
  // Named like staging, not hush's: an earlier version's name without a
  // marker, this version's with a file no manifest lists.
  const fs::path lookalike = temp.path() / "out.partial-99999999";
  fs::create_directories(lookalike);
  std::ofstream(lookalike / "data.csv") << "1,2\n";
  const Snapshot lookalike_before = TakeSnapshot(lookalike);
  const fs::path unlisted = temp.path() / ".out.hush-staging-99999999-0000abcd";
  fs::create_directories(unlisted);
  std::ofstream(unlisted / "data.csv") << "1,2\n";

  ASSERT_EQ(RunShell(Hush("synthesize", out, "2>/dev/null")), 0);
  EXPECT_FALSE(fs::exists(temp.path() / left[0]));
  EXPECT_EQ(TakeSnapshot(lookalike), lookalike_before);
  EXPECT_EQ(TakeSnapshot(unlisted), lookalike_before);
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  // The killed run's lock file was taken over and removed.
  EXPECT_FALSE(fs::exists(temp.path() / ".out.hush-lock"));
}

// The entries of `dir`, sorted.
std::vector<std::string> EntriesOf(const fs::path& dir) {
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(dir)) {
    entries.push_back(entry.path().filename().string());
  }
  std::sort(entries.begin(), entries.end());
  return entries;
}

// Writers started together: one holds the lock at a time; the others are
// refused (exit 2, naming the holder), or wait with --wait; the output is
// one writer's, whole.
TEST(HushOutput, ConcurrentWritersAreRefusedOrWaitAndLeaveOneCompleteOutput) {
  for (const std::string wait : {"", "--wait"}) {
    SCOPED_TRACE(wait);
    testing::TempDir temp;
    const fs::path out = temp.path() / "out";
    std::vector<pid_t> writers;
    std::vector<fs::path> logs;
    for (int seed = 1; seed <= 4; ++seed) {
      logs.push_back(temp.path().parent_path() /
                     (temp.path().filename().string() + "-" + std::to_string(seed) + ".log"));
      writers.push_back(Spawn(Logged(
          Hush("synthesize", out, "--seed " + std::to_string(seed) + " " + wait), logs.back())));
    }
    int done = 0;
    for (size_t k = 0; k < writers.size(); ++k) {
      const int code = Wait(writers[k]);
      const std::string log = ReadText(logs[k]);
      fs::remove(logs[k]);
      if (code == 0) {
        ++done;
        continue;
      }
      EXPECT_TRUE(wait.empty()) << log;
      EXPECT_EQ(code, 2) << log;
      EXPECT_TRUE(IsOnlyAnOutError(log, out.string())) << log;
      EXPECT_NE(log.find("is being written by hush process"), std::string::npos) << log;
    }
    EXPECT_GE(done, 1);
    if (!wait.empty()) {
      EXPECT_EQ(done, 4);
    }
    EXPECT_EQ(ManifestFiles(out), FilesIn(out));
    EXPECT_EQ(FilesIn(out).size(), 9u);
    // report.json and summary.md come from the same writer.
    const nlohmann::json report = nlohmann::json::parse(ReadText(out / "report.json"));
    const std::string seed = std::to_string(report["evaluation"]["seed"].get<long long>());
    EXPECT_NE(ReadText(out / "summary.md").find("Monte Carlo seed " + seed + ","),
              std::string::npos);
    EXPECT_EQ(EntriesOf(temp.path()), std::vector<std::string>{"out"});
  }
}

// ---------------------------------------------------------------------------
// Kills at each step of a commit (HUSH_TEST_KILL_AT), on a local filesystem
// and on a FUSE mount without RENAME_EXCHANGE, then the repair.

// Where the kill tests write: a local temporary directory, or the FUSE mount.
class Place {
 public:
  explicit Place(bool fuse) : fuse_(fuse) {}
  bool usable() const { return !fuse_ || mount_.mounted(); }
  fs::path path() const { return fuse_ ? mount_.path() : temp_.path(); }

 private:
  bool fuse_;
  testing::TempDir temp_;
  FuseMount mount_;
};

#define SKIP_WITHOUT_FUSE(place) \
  if (!(place).usable()) GTEST_SKIP() << "skipped: no FUSE"

// Writes `names`, each holding `text`, as one committed output.
void WriteOutput(const fs::path& out, const std::vector<std::string>& names,
                 const std::string& text, bool force = false) {
  OutputDirectory output(out, {"test", force});
  for (const std::string& name : names) output.Write(name, text);
  output.Commit();
}

// WriteOutput in a forked child with HUSH_TEST_KILL_AT=step; returns its
// exit code, or 1000 + the signal that ended it.
int WriteOutputKilledAt(const std::string& step, const fs::path& out,
                        const std::vector<std::string>& names, const std::string& text,
                        bool force = false) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("HUSH_TEST_KILL_AT", step.c_str(), 1);
    try {
      WriteOutput(out, names, text, force);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  return Wait(pid);
}

// True if `out` is a whole output: its manifest lists exactly its hush
// files `names`, each holding `text`.
void ExpectOutput(const fs::path& out, const std::set<std::string>& names,
                  const std::string& text) {
  std::set<std::string> hush_files = ManifestFiles(out);
  EXPECT_EQ(hush_files, names);
  for (const std::string& name : hush_files) EXPECT_EQ(ReadText(out / name), text) << name;
}

// Complete or absent: after the kill, DIR is absent, or all old, or all new.
void ExpectWholeOrAbsent(const fs::path& out) {
  if (!fs::exists(out)) return;
  const std::set<std::string> files = ManifestFiles(out);
  const std::string text = ReadText(out / *files.begin());
  EXPECT_TRUE(files == (std::set<std::string>{"a.txt", "b.txt"}) ||
              files == (std::set<std::string>{"a.txt", "c.txt"}))
      << files.size();
  for (const std::string& name : files) EXPECT_EQ(ReadText(out / name), text) << name;
}

TEST(FuseOutput, TheMountCannotExchangeDirectories) {
  FuseMount mount;
  if (!mount.mounted()) GTEST_SKIP() << "skipped: no FUSE";
  fs::create_directory(mount.path() / "a");
  fs::create_directory(mount.path() / "b");
  const fs::path a = mount.path() / "a", b = mount.path() / "b";
  EXPECT_NE(::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE), 0);
  EXPECT_TRUE(errno == EINVAL || errno == ENOSYS || errno == EOPNOTSUPP) << errno;
}

TEST(FuseOutput, AFreshOutputThenAReplacementThenAForcedMerge) {
  FuseMount mount;
  if (!mount.mounted()) GTEST_SKIP() << "skipped: no FUSE";
  const fs::path out = mount.path() / "out";
  WriteOutput(out, {"a.txt", "b.txt"}, "first");
  ExpectOutput(out, {"a.txt", "b.txt"}, "first");
  WriteOutput(out, {"a.txt", "c.txt"}, "second");
  ExpectOutput(out, {"a.txt", "c.txt"}, "second");
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"a.txt", "c.txt"}));
  EXPECT_EQ(EntriesOf(mount.path()), std::vector<std::string>{"out"});
  // A foreign file: refused without --force, kept with it.
  std::ofstream(out / "notes.txt") << "keep me\n";
  EXPECT_THROW(WriteOutput(out, {"a.txt"}, "third"), OutputError);
  WriteOutput(out, {"a.txt", "d.txt"}, "third", true);
  ExpectOutput(out, {"a.txt", "d.txt"}, "third");
  EXPECT_EQ(ReadText(out / "notes.txt"), "keep me\n");
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"a.txt", "d.txt", "notes.txt"}));
  EXPECT_EQ(EntriesOf(mount.path()), std::vector<std::string>{"out"});
}

// A replacement killed at `step`, then the next run's repair: `repaired_new`
// whether the repair leaves the killed run's output (else the earlier one).
void KillAReplacement(bool fuse, const char* step, bool repaired_new) {
  SCOPED_TRACE(std::string(fuse ? "FUSE, " : "local, ") + step);
  Place place(fuse);
  const fs::path out = place.path() / "out";
  WriteOutput(out, {"a.txt", "b.txt"}, "old");
  ASSERT_EQ(WriteOutputKilledAt(step, out, {"a.txt", "c.txt"}, "new"), 1000 + SIGKILL);
  ExpectWholeOrAbsent(out);
  { OutputDirectory repair(out, {"test", false}); }
  if (repaired_new) {
    ExpectOutput(out, {"a.txt", "c.txt"}, "new");
  } else {
    ExpectOutput(out, {"a.txt", "b.txt"}, "old");
  }
  EXPECT_TRUE(Beside(place.path(), "out").empty());
  WriteOutput(out, {"d.txt"}, "rerun");
  ExpectOutput(out, {"d.txt"}, "rerun");
  EXPECT_EQ(EntriesOf(place.path()), std::vector<std::string>{"out"});
}

TEST(KilledCommit, AReplacementByExchangeIsWholeAndRepaired) {
  KillAReplacement(false, "swap-exchanged", true);
  KillAReplacement(false, "swap-old-removing", true);
}

TEST(KilledCommit, AReplacementByMovingAsideIsWholeOrAbsentAndRepaired) {
  if (!Place(true).usable()) GTEST_SKIP() << "skipped: no FUSE";
  // Moved aside, DIR absent: the earlier output is put back.
  KillAReplacement(true, "swap-aside", false);
  KillAReplacement(true, "swap-moved-in", true);
  KillAReplacement(true, "swap-old-removing", true);
}

// A merge under --force killed at `step`: the foreign files are untouched
// throughout, and the repair finishes the merge.
void KillAMerge(bool fuse, const char* step) {
  SCOPED_TRACE(std::string(fuse ? "FUSE, " : "local, ") + step);
  Place place(fuse);
  const fs::path out = place.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  WriteOutput(out, {"a.txt", "b.txt"}, "old", true);
  ASSERT_EQ(WriteOutputKilledAt(step, out, {"a.txt", "c.txt"}, "new", true), 1000 + SIGKILL);
  Snapshot after = TakeSnapshot(out);
  for (const auto& [name, content] : foreign) EXPECT_EQ(after[name], content) << name;
  { OutputDirectory repair(out, {"test", true}); }
  ExpectOutput(out, {"a.txt", "c.txt"}, "new");
  after = TakeSnapshot(out);
  for (const char* name : {"a.txt", "c.txt", kManifestName}) EXPECT_EQ(after.erase(name), 1u);
  EXPECT_EQ(after, foreign);
  EXPECT_EQ(Beside(place.path(), "thesis"), std::vector<std::string>{});
}

TEST(KilledCommit, AMergeIsFinishedFromItsJournal) {
  for (const char* step : {"merge-journal", "merge-moving", "merge-moved", "merge-manifest"}) {
    KillAMerge(false, step);
  }
}

TEST(KilledCommit, AMergeOnFuseIsFinishedFromItsJournal) {
  if (!Place(true).usable()) GTEST_SKIP() << "skipped: no FUSE";
  for (const char* step : {"merge-journal", "merge-moving", "merge-moved", "merge-manifest"}) {
    KillAMerge(true, step);
  }
}

TEST(KilledCommit, AMergeWhoseStagedFilesAreGoneLeavesNoHushFileAndEveryForeignOne) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  WriteOutput(out, {"a.txt", "b.txt"}, "old", true);
  ASSERT_EQ(WriteOutputKilledAt("merge-moving", out, {"a.txt", "c.txt"}, "new", true),
            1000 + SIGKILL);
  for (const std::string& staging : StagingDirectories(temp.path(), "thesis")) {
    fs::remove_all(temp.path() / staging);
  }
  { OutputDirectory repair(out, {"test", true}); }
  EXPECT_EQ(TakeSnapshot(out), foreign);
}

TEST(KilledCommit, AMergeWithEveryFileInIsFinishedWithoutItsStagingDirectory) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  WriteOutput(out, {"a.txt", "b.txt"}, "old", true);
  ASSERT_EQ(WriteOutputKilledAt("merge-moved", out, {"a.txt", "c.txt"}, "new", true),
            1000 + SIGKILL);
  for (const std::string& staging : StagingDirectories(temp.path(), "thesis")) {
    fs::remove_all(temp.path() / staging);
  }
  { OutputDirectory repair(out, {"test", true}); }
  ExpectOutput(out, {"a.txt", "c.txt"}, "new");
  Snapshot after = TakeSnapshot(out);
  for (const char* name : {"a.txt", "c.txt", kManifestName}) EXPECT_EQ(after.erase(name), 1u);
  EXPECT_EQ(after, foreign);
  EXPECT_TRUE(Beside(temp.path(), "thesis").empty());
}

TEST(KilledCommit, AForeignFileInTheWayOfAKilledMergeStopsTheRepair) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  ASSERT_EQ(WriteOutputKilledAt("merge-journal", out, {"a.txt", "c.txt"}, "new", true),
            1000 + SIGKILL);
  std::ofstream(out / "c.txt") << "mine\n";
  // The killed run's lock file, which the repair takes over and removes.
  fs::remove(temp.path() / ".thesis.hush-lock");
  const Snapshot before = TakeSnapshot(temp.path());
  try {
    OutputDirectory repair(out, {"test", true});
    FAIL() << "the repair replaced a foreign file";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.txt"), std::string::npos) << e.what();
  }
  EXPECT_EQ(TakeSnapshot(temp.path()), before);
}

// The hush binary on the FUSE mount: fresh, rerun, --force, and a rerun
// killed with DIR moved aside, which the next run repairs.
TEST(FuseOutput, HushRunsReplacesMergesAndRepairsOnTheMount) {
  FuseMount mount;
  if (!mount.mounted()) GTEST_SKIP() << "skipped: no FUSE";
  const fs::path out = mount.path() / "out";
  ASSERT_EQ(RunShell(Hush("synthesize", out, "2>/dev/null")), 0);
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  ASSERT_EQ(RunShell(Hush("tradeoff", out, "2>/dev/null")), 0);
  EXPECT_EQ(FilesIn(out), (std::set<std::string>{"tradeoff.csv", "tradeoff.dat", "tradeoff.png"}));
  EXPECT_TRUE(WasKilled(
      RunShell("HUSH_TEST_KILL_AT=swap-aside " + Hush("synthesize", out, "2>/dev/null"))));
  EXPECT_FALSE(fs::exists(out));
  ASSERT_EQ(RunShell(Hush("synthesize", out, "2>/dev/null")), 0);
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_EQ(ManifestFiles(out), FilesIn(out));
  std::ofstream(out / "notes.txt") << "keep me\n";
  ASSERT_EQ(RunShell(Hush("tradeoff", out, "--force 2>/dev/null")), 0);
  EXPECT_EQ(ReadText(out / "notes.txt"), "keep me\n");
  EXPECT_EQ(ManifestFiles(out),
            (std::set<std::string>{"tradeoff.csv", "tradeoff.dat", "tradeoff.png"}));
  EXPECT_EQ(EntriesOf(mount.path()), std::vector<std::string>{"out"});
}

// `hush synthesize --force` killed while it moves its files in among the
// user's: the rerun finishes the merge; the user's files never change.
TEST(HushOutput, AKilledForcedRunIsFinishedByTheNextAndKeepsForeignFiles) {
  testing::TempDir temp;
  const fs::path out = temp.path() / "thesis";
  WriteForeignTree(out);
  const Snapshot foreign = TakeSnapshot(out);
  EXPECT_TRUE(WasKilled(RunShell("HUSH_TEST_KILL_AT=merge-moving " +
                                 Hush("synthesize", out, "--force 2>/dev/null"))));
  ASSERT_EQ(RunShell(Hush("tradeoff", out, "--force 2>/dev/null")), 0);
  Snapshot after = TakeSnapshot(out);
  EXPECT_EQ(ManifestFiles(out),
            (std::set<std::string>{"tradeoff.csv", "tradeoff.dat", "tradeoff.png"}));
  for (const std::string& name : ManifestFiles(out)) after.erase(name);
  after.erase(kManifestName);
  EXPECT_EQ(after, foreign);
  EXPECT_EQ(EntriesOf(temp.path()), std::vector<std::string>{"thesis"});
}

}  // namespace
}  // namespace hush
