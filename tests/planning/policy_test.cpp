// Policy CSV files: the header naming the game, refused for another game
// with file:line and what differs; header-less files (the reference
// policies) read by their shape.
#include "planning/policy.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "planning/game_fingerprint.h"
#include "tests/fixture.h"

namespace hush {
namespace {

std::string FirstLine(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// The message ReadPolicyCsv throws, "" when it reads the file.
std::string ReadError(const std::filesystem::path& path, const MarkovGame& game) {
  try {
    ReadPolicyCsv(path, game);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

class PolicyCsvFile : public ::testing::Test {
 protected:
  PolicyCsvFile()
      : paper_(testing::LoadAbstraction("paper_two_agent")),
        valley_(testing::LoadAbstraction("long_valley")),
        policy_(UniformPolicy(paper_.game, paper_.analysis.transient)) {}
  GridAbstraction paper_, valley_;
  Policy policy_;
  testing::TempDir dir_;
};

TEST_F(PolicyCsvFile, NamesTheGameOnACommentLine) {
  const auto path = dir_.path() / "p.csv";
  WritePolicyCsv(policy_, paper_.game, path);
  const std::string header = FirstLine(path);
  EXPECT_EQ(header, "# hush policy: agents 2, joint states 625, joint actions 25, game " +
                        FingerprintText(GameFingerprint(paper_.game)));
  const Policy back = ReadPolicyCsv(path, paper_.game);
  for (int s : paper_.analysis.transient) EXPECT_EQ(back.Row(s).size(), 25u);
}

// A full disk (/dev/full: every write fails with ENOSPC) is an error that
// says why.
TEST_F(PolicyCsvFile, AFailedWriteNamesTheFileAndTheReason) {
  try {
    WritePolicyCsv(policy_, paper_.game, "/dev/full");
    FAIL() << "a write to /dev/full succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /dev/full: No space left on device");
  }
}

TEST_F(PolicyCsvFile, AnotherGameIsRefusedWithWhatDiffers) {
  const auto path = dir_.path() / "p.csv";
  WritePolicyCsv(policy_, paper_.game, path);
  const std::string error = ReadError(path, valley_.game);
  EXPECT_NE(error.find("p.csv:1: the policy belongs to another game"), std::string::npos) << error;
  EXPECT_NE(error.find("joint states 625 (the world's game: 1296)"), std::string::npos) << error;
  EXPECT_NE(error.find("game fingerprint " + FingerprintText(GameFingerprint(paper_.game))),
            std::string::npos)
      << error;
  EXPECT_EQ(error.find("agents"), std::string::npos) << "agents do not differ: " << error;
  // The same shape with another slip: only the fingerprint differs.
  const GridAbstraction slippery = testing::LoadAbstraction("paper_two_agent", 0.2);
  const std::string slip_error = ReadError(path, slippery.game);
  EXPECT_NE(slip_error.find("p.csv:1: the policy belongs to another game: game fingerprint"),
            std::string::npos)
      << slip_error;
  EXPECT_NE(slip_error.find("delete this line"), std::string::npos) << slip_error;
}

TEST_F(PolicyCsvFile, MalformedOrLateHeadersAreRefused) {
  const std::string columns = "state,action,probability\n";
  const std::string header = PolicyCsvHeader(paper_.game) + "\n";
  auto error = [&](const std::string& text) {
    return ReadError(dir_.Write("bad.csv", text), paper_.game);
  };
  EXPECT_NE(error("# hush policy: agents two\n" + columns).find("bad.csv:1: malformed header"),
            std::string::npos);
  EXPECT_NE(error(columns + "0,0,1\n" + header).find("bad.csv:3: the `# hush policy:` header"),
            std::string::npos);
  // Other comment lines are skipped wherever they are.
  const int initial = paper_.game.initial_state();
  EXPECT_EQ(
      error("# made by hand\n" + header + columns + std::to_string(initial) + ",0,1\n# end\n"), "");
}

TEST_F(PolicyCsvFile, HeaderlessFilesAreCheckedForShape) {
  // The shipped reference policies have no header and still load.
  EXPECT_EQ(FirstLine(testing::ReferencePolicy("paper_two_agent")).rfind("state", 0), 0u);
  EXPECT_EQ(ReadError(testing::ReferencePolicy("paper_two_agent"), paper_.game), "");
  // paper_two_agent's policy without its header on long_valley: its states
  // are in range, but it has no row where long_valley's episodes begin.
  std::ifstream in(testing::ReferencePolicy("paper_two_agent"));
  std::stringstream text;
  text << in.rdbuf();
  const auto path = dir_.Write("old.csv", text.str());
  const std::string error = ReadError(path, valley_.game);
  EXPECT_NE(error.find("old.csv: no row for the world's initial joint state " +
                       std::to_string(valley_.game.initial_state())),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("1296 joint states"), std::string::npos) << error;
  EXPECT_NE(ReadError(testing::ReferencePolicy("paper_three_agent"), paper_.game), "");
}

}  // namespace
}  // namespace hush
