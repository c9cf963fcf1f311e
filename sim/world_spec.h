// WorldSpec: the plain description of a world, parsed from a YAML world file.
// In this version the grid part is complete (layout, slip, collision rule) with
// the synthesis and evaluation settings; continuous geometry comes later and
// will sit beside `grid:` without changing it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hush {

// Limits of the numeric settings, in world files and on the command line
// alike (README "World files"). Integer settings take exact integers only.
namespace limits {
inline constexpr int kAgents = 8;                      // robots in a world
inline constexpr long long kEpisodes = 1'000'000'000;  // evaluation.episodes, --episodes
inline constexpr int kMaxSteps = 1'000'000;            // evaluation.max_steps
inline constexpr int kIterations = 1'000'000;          // synthesis.iterations, --iterations
inline constexpr int kStarts = 1000;                   // synthesis.starts, --starts
inline constexpr int kThreads = 1024;                  // --threads
inline constexpr int kQValues = 1000;                  // entries of evaluation.q, --betas
inline constexpr double kMinWeight = 1e-6;             // every objective weight and beta
inline constexpr double kMaxWeight = 1e6;
inline constexpr double kMaxLength = 1e9;           // max_length caps (>= 1)
inline constexpr std::size_t kFileBytes = 1 << 20;  // size of a world file
inline constexpr int kNesting = 32;                 // YAML nesting depth
}  // namespace limits

// A problem in a world file: what and where. what() reads "file:line: message";
// problems of the whole file (it cannot be read, it is too large) are on line 1.
class WorldError : public std::runtime_error {
 public:
  WorldError(const std::filesystem::path& file, int line, const std::string& message);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }

 private:
  std::filesystem::path file_;
  int line_;
};

struct GridAgentSpec {
  int start_row = -1, start_col = -1;
  int goal_row = -1, goal_col = -1;
  int start_line = 0;  // world-file lines, for messages
  int goal_line = 0;
};

struct GridSpec {
  int rows = 0;
  int cols = 0;
  std::vector<char> terrain;  // row major: '.' free, 'M' mountain, 'W' water
  std::vector<GridAgentSpec> agents;
  double slip = 0.05;                   // probability of slipping to another valid move
  std::string collision = "same_cell";  // same_cell | adjacent
  int line = 0;                         // line of `grid:`
  int layout_line = 0;                  // line of the first layout row
};

struct SynthesisSpec {
  double reach_weight = 1.0;         // weight of v_full
  double length_weight = 0.01;       // delta
  double correlation_weight = 0.4;   // beta
  int iterations = 100;              // CCP iterations
  std::optional<double> max_length;  // optional cap on l in every CCP subproblem
  double initial_length_weight = 0.1;
  double initial_entropy_weight = 0.1;
  double initial_max_length = 20.0;
  std::string baseline = "greedy";  // greedy | lp
  std::string solver = "fast";      // fast | ipopt
  bool multistart = true;           // run the CCP from several starts, keep the best
  int starts = 2;                   // random starts besides entropy, reach and baseline
};

struct EvaluationSpec {
  long long episodes = 10000;
  int max_steps = 200;
  unsigned long long seed = 1;
  std::vector<double> q = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
  double loss_probability = 0.1;          // p of Theorem 2 (geometric loss)
  std::string believed_end = "resample";  // uniform | stay | resample
};

struct WorldSpec {
  std::filesystem::path source;
  std::string name;
  std::string description;
  GridSpec grid;
  SynthesisSpec synthesis;
  EvaluationSpec evaluation;
};

// Parses a world file. Throws WorldError (file, line, what is wrong) on a
// missing or unreadable file, YAML syntax, unknown or duplicate keys, wrong
// types, values out of range, text that is not UTF-8 or has control
// characters, YAML aliases or tags, or more than one YAML document. No other
// exception escapes (but std::bad_alloc).
WorldSpec LoadWorld(const std::filesystem::path& path);

// The same from the text of a world file; `name` is the file named in errors
// and WorldSpec::source.
WorldSpec ParseWorld(std::string_view text, const std::filesystem::path& name);

}  // namespace hush
