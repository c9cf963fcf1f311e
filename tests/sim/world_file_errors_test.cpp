// Bad world files, one class of mistake per test: each must stop with a
// WorldError naming the file, the right line and what is wrong, never with a
// wrong setting, another exception or a crash.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <limits>
#include <string>

#include "sim/world_file.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// A one-agent world; `extra` is appended from line 4 on.
std::string World(const std::string& extra) { return "grid:\n  layout: |\n    S1 .  G1\n" + extra; }

// "line: message" of the WorldError that parsing `text` throws ("message"
// for a problem of the whole file, which names no line), or "" when it
// parses; fails the test when the error does not name world.yaml.
std::string ErrorOf(const std::string& text) {
  try {
    ParseWorld(text, "world.yaml");
  } catch (const WorldError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("world.yaml:", 0), 0u) << what;
    EXPECT_EQ(e.file(), "world.yaml");
    if (e.line() == WorldError::kWholeFile) return what.substr(std::string("world.yaml: ").size());
    EXPECT_EQ(what.find(":" + std::to_string(e.line()) + ": "), std::string("world.yaml").size())
        << what;
    return what.substr(std::string("world.yaml:").size());
  }
  return "";
}

TEST(WorldFileErrors, IntegersOutOfRangeOrNotIntegers) {
  const std::string iterations = World("synthesis:\n  iterations: ");
  EXPECT_EQ(ErrorOf(iterations + "1e10\n"),
            "5: synthesis.iterations must be an integer between 0 and 1000000, not `1e10`");
  EXPECT_EQ(ErrorOf(iterations + "1.5\n"),
            "5: synthesis.iterations must be an integer between 0 and 1000000, not `1.5`");
  EXPECT_EQ(ErrorOf(iterations + "-1\n"),
            "5: synthesis.iterations must be an integer between 0 and 1000000, not `-1`");
  EXPECT_EQ(ErrorOf(iterations + ".inf\n"),
            "5: synthesis.iterations must be an integer between 0 and 1000000, not `.inf`");
  EXPECT_EQ(ErrorOf(iterations + "0x10\n"),
            "5: synthesis.iterations must be an integer between 0 and 1000000, not `0x10`");
  EXPECT_EQ(ErrorOf(iterations + "\"100\"\n"),
            "5: synthesis.iterations is a quoted string; write the value without quotes");
  EXPECT_EQ(ErrorOf(iterations + "[1]\n"), "5: synthesis.iterations must be a single value");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  starts: 1001\n")),
            "5: synthesis.starts must be an integer between 0 and 1000, not `1001`");

  const std::string evaluation = World("evaluation:\n");
  EXPECT_EQ(ErrorOf(evaluation + "  episodes: 99999999999999999999\n"),
            "5: evaluation.episodes must be an integer between 1 and 1000000000, "
            "not `99999999999999999999`");
  EXPECT_EQ(ErrorOf(evaluation + "  episodes: 0\n"),
            "5: evaluation.episodes must be an integer between 1 and 1000000000, not `0`");
  EXPECT_EQ(ErrorOf(evaluation + "  max_steps: 4294967296\n"),
            "5: evaluation.max_steps must be an integer between 1 and 1000000, not `4294967296`");
  EXPECT_EQ(ErrorOf(evaluation + "  seed: -1\n"),
            "5: evaluation.seed must be an integer between 0 and 18446744073709551615, not `-1`");
  EXPECT_EQ(ErrorOf(evaluation + "  seed: 18446744073709551616\n"),
            "5: evaluation.seed must be an integer between 0 and 18446744073709551615, "
            "not `18446744073709551616`");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    . . .\n  agents:\n"
                    "    - {start: [0, 0], goal: [0, 1e10]}\n"),
            "5: grid.agents[1].goal column must be an integer between 0 and 2147483647, "
            "not `1e10`");
}

TEST(WorldFileErrors, IntegersAtTheLimitsAndExactFormsAreRead) {
  const WorldSpec world =
      ParseWorld(World("synthesis:\n  iterations: 1e3\n  starts: 1000\nevaluation:\n"
                       "  episodes: 1000000000\n  max_steps: 2.5e1\n"
                       "  seed: 18446744073709551615\n"),
                 "world.yaml");
  EXPECT_EQ(world.synthesis.iterations, 1000);
  EXPECT_EQ(world.synthesis.starts, 1000);
  EXPECT_EQ(world.evaluation.episodes, 1000000000LL);
  EXPECT_EQ(world.evaluation.max_steps, 25);
  EXPECT_EQ(world.evaluation.seed, std::numeric_limits<unsigned long long>::max());
  EXPECT_EQ(ErrorOf(World("evaluation:\n  episodes: 1000000001\n")),
            "5: evaluation.episodes must be an integer between 1 and 1000000000, "
            "not `1000000001`");
}

TEST(WorldFileErrors, RealsOutOfRangeNanAndInfinity) {
  EXPECT_EQ(ErrorOf(World("  slip: .nan\n")),
            "4: grid.slip must be a probability below 1, in [0, 1), not `.nan`");
  EXPECT_EQ(ErrorOf(World("  slip: 1\n")),
            "4: grid.slip must be a probability below 1, in [0, 1), not `1`");
  EXPECT_EQ(ErrorOf(World("  slip: 1.5\n")),
            "4: grid.slip must be a probability below 1, in [0, 1), not `1.5`");
  EXPECT_EQ(ErrorOf(World("evaluation:\n  q: [0.5, .inf]\n")),
            "5: evaluation.q entry must be a probability in [0, 1]");
  EXPECT_EQ(ErrorOf(World("evaluation:\n  loss_probability: -0.1\n")),
            "5: evaluation.loss_probability must be a probability in [0, 1]");
  const std::string synthesis = World("synthesis:\n");
  EXPECT_EQ(ErrorOf(synthesis + "  correlation_weight: 0\n"),
            "5: synthesis.correlation_weight must be a number between 1e-06 and 1000000, not `0`");
  EXPECT_EQ(ErrorOf(synthesis + "  reach_weight: 1e400\n"),
            "5: synthesis.reach_weight must be a number between 1e-06 and 1000000, not `1e400`");
  EXPECT_EQ(ErrorOf(synthesis + "  length_weight: .nan\n"),
            "5: synthesis.length_weight must be a number between 1e-06 and 1000000, not `.nan`");
  EXPECT_EQ(ErrorOf(synthesis + "  max_length: 0.5\n"),
            "5: synthesis.max_length must be a number between 1 and 1000000000, not `0.5`");
  EXPECT_EQ(ErrorOf(synthesis + "  initial_guess: {entropy_weight: -1}\n"),
            "5: synthesis.initial_guess.entropy_weight must be a number between 1e-06 and 1000000, "
            "not `-1`");
  std::string many = "evaluation:\n  q: [0";
  for (int k = 0; k < 1000; ++k) many += ", 0";
  EXPECT_EQ(ErrorOf(World(many + "]\n")), "5: evaluation.q has more than 1000 values");
}

TEST(WorldFileErrors, DuplicateKeysNameBothLines) {
  EXPECT_EQ(ErrorOf(World("  slip: 0.1\n  slip: 0.2\n")),
            "5: duplicate key `slip` in grid (first on line 4)");
  EXPECT_EQ(ErrorOf(World("grid:\n  slip: 0.1\n")),
            "4: duplicate key `grid` in the world (first on line 1)");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  initial_guess: {max_length: 5, max_length: 6}\n")),
            "5: duplicate key `max_length` in synthesis.initial_guess (first on line 5)");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    . . .\n  agents:\n    - start: [0, 0]\n"
                    "      goal: [0, 2]\n      start: [0, 1]\n"),
            "7: duplicate key `start` in grid.agents[1] (first on line 5)");
  // Agents placed twice, by the layout's markers and by grid.agents.
  EXPECT_EQ(ErrorOf(World("  agents:\n    - {start: [0, 2], goal: [0, 0]}\n")),
            "4: grid.agents and the S/G markers of grid.layout both place the agents; keep one "
            "of them");
}

TEST(WorldFileErrors, LayoutMarkersAndLinesAfterBlankLines) {
  // A number too large for an int, and one beyond the agent limit.
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S99999999999 . G1\n"),
            "3: grid.layout: agents are numbered 1 to 8, not `S99999999999`");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 G9 G1\n"),
            "3: grid.layout: agents are numbered 1 to 8, not `G9`");
  // Blank lines inside the layout count as lines of the file.
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 .  G1\n\n    .  X  .\n"),
            "5: grid.layout: unknown cell `X` (use `.`, `M`, `W`, or markers like S1, G2, S2G1)");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 .  G1\n\n\n    .  .\n"),
            "6: grid.layout: row has 2 cells, expected 3");
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n\n    S1 .  G1\n\n    G1 .  .\n"),
            "6: grid.layout: agent 1 has two goals (the other on line 4)");
  const WorldSpec world =
      ParseWorld("grid:\n  layout: |\n    S1 .  .\n\n    .  .  G1\n", "world.yaml");
  EXPECT_EQ(world.grid.rows, 2);
  EXPECT_EQ(world.grid.agents[0].goal_line, 5);
  // Folded and plain scalars would join the rows into one.
  EXPECT_EQ(ErrorOf("grid:\n  layout: >\n    S1 . G1\n    . . .\n"),
            "2: grid.layout must be a block of text rows (use `layout: |`)");
  EXPECT_EQ(ErrorOf("grid:\n  layout:\n    S1 . G1\n    . . .\n"),
            "3: grid.layout must be a block of text rows (use `layout: |`)");
}

TEST(WorldFileErrors, TextFieldsAreUtf8WithoutControlCharacters) {
  EXPECT_EQ(ErrorOf("name: ok\ndescription: caf\xff\n" + World("")),
            "2: world file is not UTF-8 text (byte 0xff)");
  EXPECT_EQ(ErrorOf("name: \"\\x01\"\n" + World("")),
            "1: name contains the control character U+0001");
  EXPECT_EQ(ErrorOf("name: \"a\\u0085b\"\n" + World("")),
            "1: name contains the control character U+0085");
  EXPECT_EQ(ErrorOf("name: \"a\\nb\"\n" + World("")),
            "1: name contains the control character U+000A");
  EXPECT_EQ(ErrorOf("description: \"\\0\"\n" + World("")),
            "1: description contains the control character U+0000");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  baseline: gr\x01\n")),
            "5: world file holds the control character U+0001 (world files are plain text)");
  // Escapes of UTF-16 surrogates are YAML errors.
  EXPECT_EQ(ErrorOf("name: \"\\ud800\"\n" + World("")).substr(0, 21), "1: YAML syntax error:");
  const WorldSpec world = ParseWorld(
      "name: \"caf\\u00e9\"\ndescription: \"two\\nlines\\tand a tab\"\n" + World(""), "world.yaml");
  EXPECT_EQ(world.name, "caf\xc3\xa9");
  EXPECT_EQ(world.description, "two\nlines\tand a tab");
  // The name falls back to the file's stem, which must be UTF-8 as well.
  try {
    ParseWorld(World(""), "w\xff.yaml");
    ADD_FAILURE() << "a non-UTF-8 file name was accepted";
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), WorldError::kWholeFile);
    EXPECT_NE(std::string(e.what()).find("the file name is not UTF-8"), std::string::npos);
  }
}

TEST(WorldFileErrors, DocumentsThatAreNotOneMapping) {
  EXPECT_EQ(ErrorOf(""), "1: world file is empty");
  EXPECT_EQ(ErrorOf("# only a comment\n"), "1: world file is empty");
  EXPECT_EQ(ErrorOf("- grid\n- name\n"), "1: the world must be a mapping");
  EXPECT_EQ(ErrorOf("hello\n"), "1: the world must be a mapping");
  EXPECT_EQ(ErrorOf(World("---\nname: second\n")),
            "4: a world file holds one YAML document; a second one starts here");
  EXPECT_EQ(ErrorOf("grid: [1, 2\nname: a\n").substr(0, 21), "2: YAML syntax error:");
  // A tab in the indentation is named (yaml-cpp's own message does not).
  const std::string tabbed = ErrorOf(World("synthesis:\n\titerations: 3\n"));
  EXPECT_EQ(tabbed.substr(0, 21), "5: YAML syntax error:") << tabbed;
  EXPECT_NE(tabbed.find("line 5 is indented with a tab"), std::string::npos) << tabbed;
  EXPECT_EQ(ErrorOf("grid: [1, 2\nname: a\n").find("tab"), std::string::npos);
  EXPECT_EQ(ErrorOf("grid:\nsynthesis: {}\n"), "1: grid must be a mapping");
  // Empty values are on the line of their key or dash, not of the next token.
  EXPECT_EQ(ErrorOf(World("evaluation:\n  q:\n    -\n\n    - 0.5\n")),
            "6: evaluation.q entry has no value");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  iterations:\n\n  starts: 1\n")),
            "5: synthesis.iterations has no value");
}

TEST(WorldFileErrors, AliasesAnchorsTagsAndOddKeys) {
  EXPECT_EQ(ErrorOf(World("synthesis: &s {iterations: 3}\nevaluation: *s\n")),
            "4: YAML anchors (&name) are not supported in world files");
  EXPECT_EQ(ErrorOf("x: *undefined\n").substr(0, 2), "1:");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  iterations: !!int 5\n")),
            "5: YAML tags (`tag:yaml.org,2002:int`) are not supported in world files");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  ? [a, b]\n  : 1\n")), "5: mapping keys must be names");
  EXPECT_EQ(ErrorOf(World("synthesis:\n  multistart: maybe\n")),
            "5: synthesis.multistart must be true or false, not `maybe`");
}

TEST(WorldFileErrors, DeepNestingLongLinesAndGarbage) {
  EXPECT_EQ(ErrorOf("grid: " + std::string(100000, '[')), "1: nested deeper than 32 levels");
  std::string nested_maps;
  for (int depth = 0; depth < 40; ++depth) nested_maps += std::string(depth, ' ') + "a:\n";
  EXPECT_EQ(ErrorOf(nested_maps), "33: nested deeper than 32 levels");
  // A long line within the size limit is read; beyond it the file is refused.
  const std::string long_name(500000, 'n');
  EXPECT_EQ(ParseWorld("name: " + long_name + "\n" + World(""), "world.yaml").name, long_name);
  EXPECT_EQ(ErrorOf("name: " + std::string(2 << 20, 'n') + "\n"),
            "world file is larger than 1 MiB");
  EXPECT_EQ(ErrorOf(std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)),
            "1: world file is not UTF-8 text (byte 0x89)");
  EXPECT_EQ(ErrorOf(std::string("grid:\n  layout: |\n    S1 \0 G1\n", 29)),
            "3: world file holds the control character U+0000 (world files are plain text)");
  EXPECT_EQ(ErrorOf("grid: 1\rname: a\n"),
            "1: world file holds the control character U+000D (world files are plain text)");
  // CR LF line ends and a byte-order mark are fine.
  EXPECT_EQ(ErrorOf("\xEF\xBB\xBFgrid:\r\n  layout: |\r\n    S1 . G1\r\n\r\n    . X .\r\n"),
            "5: grid.layout: unknown cell `X` (use `.`, `M`, `W`, or markers like S1, G2, S2G1)");
}

TEST(WorldFileErrors, FilesThatCannotBeRead) {
  testing::TempDir dir;
  auto error_of = [](const std::filesystem::path& path) {
    try {
      LoadWorld(path);
    } catch (const WorldError& e) {
      EXPECT_EQ(e.file(), path);
      return std::string(e.what()).substr(path.string().size());
    }
    return std::string();
  };
  // Problems of the whole file name no line: "FILE: ...", not "FILE:1: ...".
  EXPECT_EQ(error_of(dir.path()), ": cannot read the world file: it is a directory");
  EXPECT_EQ(error_of(dir.path() / "missing.yaml"),
            ": cannot open the world file: No such file or directory");
  const auto big = dir.Write("big.yaml", "name: " + std::string(3 << 20, 'n') + "\n");
  EXPECT_EQ(error_of(big), ": world file is larger than 1 MiB");
  const auto locked = dir.Write("locked.yaml", World(""));
  EXPECT_EQ(error_of(locked / "inside.yaml"), ": cannot open the world file: Not a directory");
  ::chmod(locked.c_str(), 0);
  if (::access(locked.c_str(), R_OK) != 0) {  // root reads it anyway
    EXPECT_EQ(error_of(locked), ": cannot open the world file: Permission denied");
  }
}

}  // namespace
}  // namespace hush
