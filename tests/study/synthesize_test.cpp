#include "study/synthesize.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/fixture.h"

namespace hush {
namespace {

// Reach-avoid probability of a CSV policy, recomputed from scratch: a dense
// joint chain built by enumerating every joint successor, then value iteration
// on it. Shares no code with occupancy.cpp or policy.cpp.
double IndependentReachAvoid(const MarkovGame& game, const std::filesystem::path& csv) {
  const int states = game.num_joint_states();
  std::vector<std::map<int, double>> policy(states);
  std::ifstream in(csv);
  std::string line;
  while (std::getline(in, line)) {
    // The `# hush policy:` header and the column names.
    if (line.empty() || line[0] == '#' || line.rfind("state", 0) == 0) continue;
    std::istringstream fields(line);
    std::string s, a, p;
    std::getline(fields, s, ',');
    std::getline(fields, a, ',');
    std::getline(fields, p, ',');
    policy[std::stoi(s)][std::stoi(a)] = std::stod(p);
  }
  std::vector<double> value(states, 0.0), next(states, 0.0);
  for (int s = 0; s < states; ++s) value[s] = game.IsTarget(s) ? 1.0 : 0.0;
  std::vector<int> locals(game.num_agents());
  for (int sweep = 0; sweep < 5000; ++sweep) {
    double change = 0.0;
    for (int s = 0; s < states; ++s) {
      if (game.IsTarget(s) || game.IsAvoid(s) || policy[s].empty()) {
        next[s] = value[s];
        continue;
      }
      game.DecodeState(s, locals);
      double v = 0.0;
      for (const auto& [a, p] : policy[s]) {
        // Enumerate the product of local successor rows by recursion.
        std::function<void(int, int, double)> walk = [&](int agent, int joint, double prob) {
          if (agent == game.num_agents()) {
            v += p * prob * value[joint];
            return;
          }
          const int local_action = (a / game.action_stride(agent)) % 5;
          for (const Successor& x : game.agent(agent).Successors(locals[agent], local_action)) {
            walk(agent + 1, joint + x.state * game.state_stride(agent), prob * x.probability);
          }
        };
        walk(0, 0, 1.0);
      }
      next[s] = v;
      change = std::max(change, std::abs(v - value[s]));
    }
    value.swap(next);
    if (change < 1e-15) break;
  }
  return value[game.initial_state()];
}

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(Synthesize, WritesAReportWhosePoliciesCheckOut) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 2000;
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  EXPECT_EQ(report["game"]["agents"], 2);
  EXPECT_EQ(report["game"]["joint_states"], 625);
  EXPECT_EQ(report["game"]["joint_actions"], 25);
  EXPECT_GT(report["game"]["variables"].get<int>(), 0);
  EXPECT_GT(report["game"]["constraints"].get<int>(), 0);
  EXPECT_EQ(report["game"]["collision_rule"], "same_cell");
  // Under the paper's rule, v_full with swaps counted is there too, and lower.
  const auto& base = report["policies"]["baseline"];
  EXPECT_LE(base["reach_avoid_full_swaps_counted"].get<double>(),
            base["reach_avoid_full"].get<double>());
  EXPECT_EQ(report["policies"]["baseline"]["policy"]["kind"], "greedy");
  const auto& md = report["policies"]["min_dependency"];
  EXPECT_EQ(md["ccp_trace"].size(), 101u);
  EXPECT_EQ(md["success"]["grid"]["q"].size(), 11u);
  EXPECT_EQ(md["success"]["grid"]["ci95"].size(), 11u);
  EXPECT_EQ(md["bounds"]["theorem3_intermittent"].size(), 11u);
  EXPECT_LT(md["total_correlation_bound"].get<double>(),
            report["policies"]["baseline"]["total_correlation_bound"].get<double>());

  const GridAbstraction problem = testing::LoadAbstraction("paper_two_agent");
  for (const char* name : {"baseline", "min_dependency"}) {
    const double recomputed =
        IndependentReachAvoid(problem.game, options.out / ("policy_" + std::string(name) + ".csv"));
    EXPECT_NEAR(recomputed, report["policies"][name]["reach_avoid_full"].get<double>(), 1e-9)
        << name;
  }
  EXPECT_NEAR(report["policies"]["baseline"]["reach_avoid_full"].get<double>(), 0.998639, 1e-6);

  // PRISM explicit chain: header counts, rows are distributions, labels.
  std::ifstream tra(options.out / "chain_min_dependency.tra");
  long long states = 0, transitions = 0;
  tra >> states >> transitions;
  EXPECT_EQ(states, 625);
  std::vector<double> sums(states, 0.0);
  long long rows = 0;
  int s, t;
  double p;
  while (tra >> s >> t >> p) {
    sums[s] += p;
    ++rows;
  }
  EXPECT_EQ(rows, transitions);
  for (double sum : sums) EXPECT_NEAR(sum, 1.0, 1e-12);
  std::ifstream lab(options.out / "chain_min_dependency.lab");
  std::string header;
  std::getline(lab, header);
  EXPECT_EQ(header, "0=\"init\" 1=\"deadlock\" 2=\"target\" 3=\"avoid\"");
}

// P=? [ !"avoid" U "target" ] from the initial state of an exported chain,
// by value iteration on its rows, as a model checker would compute it.
double ChainReachProbability(const std::filesystem::path& tra, const std::filesystem::path& lab) {
  std::ifstream rows(tra);
  long long states = 0, transitions = 0;
  rows >> states >> transitions;
  std::vector<std::vector<std::pair<int, double>>> chain(states);
  int s, t;
  double p;
  while (rows >> s >> t >> p) chain[s].emplace_back(t, p);
  std::ifstream labels(lab);
  std::string line;
  std::getline(labels, line);
  std::vector<bool> target(states, false), avoid(states, false);
  int initial = -1;
  while (std::getline(labels, line)) {
    std::istringstream fields(line);
    std::string state;
    fields >> state;
    const int index = std::stoi(state);
    for (int label; fields >> label;) {
      if (label == 0) initial = index;
      if (label == 2) target[index] = true;
      if (label == 3) avoid[index] = true;
    }
  }
  std::vector<double> value(states, 0.0);
  for (int k = 0; k < states; ++k) value[k] = target[k] && !avoid[k] ? 1.0 : 0.0;
  for (double change = 1.0; change > 1e-15;) {
    change = 0.0;
    for (int k = 0; k < states; ++k) {
      if (target[k] || avoid[k]) continue;
      double next = 0.0;
      for (const auto& [to, probability] : chain[k]) next += probability * value[to];
      change = std::max(change, std::abs(next - value[k]));
      value[k] = next;
    }
  }
  return value[initial];
}

// Under same_cell_or_swap the export has a collision sink after the joint
// states; the chain's reach-avoid value is the report's v_full.
TEST(Synthesize, PrismChainOfASwapRuleHasTheSinkAndTheValue) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("long_valley"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 200;
  world.synthesis.iterations = 5;
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  std::ifstream tra(options.out / "chain_baseline.tra");
  long long states = 0;
  tra >> states;
  EXPECT_EQ(states, report["game"]["joint_states"].get<long long>() + 1);
  for (const char* name : {"baseline", "min_dependency"}) {
    EXPECT_NEAR(ChainReachProbability(options.out / ("chain_" + std::string(name) + ".tra"),
                                      options.out / ("chain_" + std::string(name) + ".lab")),
                report["policies"][name]["reach_avoid_full"].get<double>(), 1e-9)
        << name;
  }
}

TEST(Synthesize, ReportIsByteIdenticalWhateverTheThreads) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_three_agent"));
  world.evaluation.episodes = 3000;
  world.synthesis.iterations = 5;
  std::vector<std::string> reports;
  for (int threads : {1, 2}) {
    options.threads = threads;
    options.out = dir.path() / ("out" + std::to_string(threads));
    ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
    std::ifstream in(options.out / "report.json");
    reports.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    // The seconds are in timings.json, not in the report.
    EXPECT_TRUE(std::filesystem::exists(options.out / "timings.json"));
  }
  EXPECT_GT(reports[0].size(), 1000u);
  EXPECT_EQ(reports[0], reports[1]);
  EXPECT_EQ(reports[0].find("seconds"), std::string::npos);
}

// FNV-1a of a JSON subtree's canonical text.
std::uint64_t Fnv1a(const nlohmann::json& figures) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const unsigned char c : figures.dump()) hash = (hash ^ c) * 0x100000001b3ULL;
  return hash;
}

// Pins every Monte Carlo figure of a report for one seed, so that a refactor
// cannot change them silently. A change that is meant to change the figures
// (a new random-stream layout, a new decision rule) updates the constants and
// says so in its commit message.
TEST(Synthesize, SuccessFiguresForASeedArePinned) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 2000;
  world.synthesis.iterations = 3;
  world.evaluation.seed = 7;
  options.baseline_file = testing::ReferencePolicy("paper_two_agent");
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  const nlohmann::json& baseline = report["policies"]["baseline"]["success"];
  const nlohmann::json& md = report["policies"]["min_dependency"]["success"];
  EXPECT_EQ(baseline["no_comm"]["episodes"], 2000);
  EXPECT_EQ(Fnv1a(baseline), 0x8403d0d6b513b7feULL) << std::hex << Fnv1a(baseline) << "\n"
                                                    << baseline.dump();
  EXPECT_EQ(Fnv1a(md), 0x57e5349131eff8ffULL) << std::hex << Fnv1a(md) << "\n" << md.dump();
}

TEST(Synthesize, ImportedReferenceBaselineIsReported) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 1000;
  world.synthesis.iterations = 2;
  options.baseline_file = testing::ReferencePolicy("paper_two_agent");
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  EXPECT_EQ(report["policies"]["baseline"]["policy"]["kind"], "file");
  EXPECT_NEAR(report["policies"]["baseline"]["total_correlation_bound"].get<double>(), 13.99,
              0.005);
}

TEST(Synthesize, BadWorldExitsTwoAndLeavesNoOutput) {
  testing::TempDir dir;
  const auto world = dir.Write("bad.yaml", "grid:\n  layout: |\n    S1 . G1\n  slipp: 0.1\n");
  const auto out = dir.path() / "out";
  const std::string command = std::string(HUSH_BINARY) + " synthesize " + world.string() +
                              " --out " + out.string() + " 2> " + (dir.path() / "err").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_FALSE(name.starts_with("out.partial") || name.starts_with(".out.hush-")) << name;
  }
  std::ifstream err(dir.path() / "err");
  std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("bad.yaml:4: unknown key `slipp` in grid"), std::string::npos) << message;
  // A bad command-line value is exit code 2 as well.
  const std::string bad_flag = std::string(HUSH_BINARY) + " synthesize " + world.string() +
                               " --out " + out.string() + " --solver magic 2> /dev/null";
  const int flag_status = std::system(bad_flag.c_str());
  EXPECT_EQ(WEXITSTATUS(flag_status), 2);
}

// A policy CSV that stays put for ever on a slip-0 world never ends: a clear
// error naming the problem, exit 2 (bad input), nothing written; never 70.
TEST(Synthesize, ImproperPolicyFileExitsTwoWithAClearMessage) {
  testing::TempDir dir;
  std::ifstream shipped(testing::WorldPath("paper_two_agent"));
  std::string world_text((std::istreambuf_iterator<char>(shipped)),
                         std::istreambuf_iterator<char>());
  const size_t slip = world_text.find("slip: 0.05");
  ASSERT_NE(slip, std::string::npos);
  world_text.replace(slip, 10, "slip: 0");
  const auto world = dir.Write("slip0.yaml", world_text);
  // Joint action 24: both agents stay (kStay is the last local action).
  std::string csv = "state,action,probability\n";
  for (int s = 0; s < 625; ++s) csv += std::to_string(s) + ",24,1\n";
  const auto policy = dir.Write("stay.csv", csv);
  const auto out = dir.path() / "out";
  const std::string command = std::string(HUSH_BINARY) + " synthesize " + world.string() +
                              " --out " + out.string() + " --baseline-file " + policy.string() +
                              " --iterations 2 --episodes 100 2> " + (dir.path() / "err").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::ifstream err(dir.path() / "err");
  std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("hush: error: the policy never ends"), std::string::npos) << message;
}

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The Monte Carlo seed never changes pi_MD; the synthesis seed is its own.
TEST(Synthesize, MonteCarloSeedLeavesTheSynthesisAlone) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  world.evaluation.episodes = 500;
  world.synthesis.iterations = 3;
  world.synthesis.starts = 3;
  std::vector<nlohmann::json> reports;
  std::vector<std::string> policies;
  for (unsigned long long seed : {1ULL, 2ULL}) {
    world.evaluation.seed = seed;
    options.out = dir.path() / ("out" + std::to_string(seed));
    ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
    reports.push_back(ReadJson(options.out / "report.json"));
    policies.push_back(ReadText(options.out / "policy_min_dependency.csv"));
  }
  EXPECT_EQ(policies[0], policies[1]);
  EXPECT_EQ(reports[0]["evaluation"]["seed"], 1);
  EXPECT_EQ(reports[1]["evaluation"]["seed"], 2);
  EXPECT_EQ(reports[0]["policies"]["min_dependency"]["multistart"]["seed"], 1);
  EXPECT_EQ(reports[1]["policies"]["min_dependency"]["multistart"]["seed"], 1);
  EXPECT_NE(reports[0]["policies"]["baseline"]["success"],
            reports[1]["policies"]["baseline"]["success"]);
  // The synthesis seed moves the random starts.
  world.synthesis.seed = 99;
  options.out = dir.path() / "out99";
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json other = ReadJson(options.out / "report.json");
  EXPECT_EQ(other["policies"]["min_dependency"]["multistart"]["seed"], 99);
  const auto& starts = other["policies"]["min_dependency"]["multistart"]["starts"];
  const auto& before = reports[1]["policies"]["min_dependency"]["multistart"]["starts"];
  ASSERT_EQ(starts.size(), before.size());
  EXPECT_EQ(starts[0], before[0]) << "the entropy start does not depend on the seed";
  EXPECT_NE(starts.back(), before.back()) << "a random start does";
}

// Debian's MUMPS is not thread-safe: the default multi-start runs its starts
// on two threads, and every Ipopt solve must be serialized (ctest label ipopt).
TEST(Synthesize, IpoptSolverWithTheDefaultMultiStartOnTwoThreads) {
  testing::TempDir dir;
  const auto out = dir.path() / "out";
  const std::string command =
      std::string(HUSH_BINARY) + " synthesize " + testing::WorldPath("paper_two_agent").string() +
      " --out " + out.string() + " --solver ipopt --iterations 1 --episodes 200 --threads 2 2> " +
      (dir.path() / "err").string();
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << ReadText(dir.path() / "err");
  EXPECT_EQ(WEXITSTATUS(status), 0) << ReadText(dir.path() / "err");
  const nlohmann::json report = ReadJson(out / "report.json");
  EXPECT_EQ(report["policies"]["min_dependency"]["synthesis"]["solver"], "ipopt");
  EXPECT_EQ(report["policies"]["min_dependency"]["multistart"]["starts"].size(), 5u);
}

// The paper's single start fails fast on long_valley: the report says so.
TEST(Synthesize, SingleStartWarnsLikeEveryPath) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("long_valley"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 200;
  world.synthesis.multistart = false;
  ASSERT_EQ(RunSynthesize(world, options), Status::kDone);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  ASSERT_FALSE(report["warnings"].empty());
  EXPECT_NE(report["warnings"][0].get<std::string>().find("fail fast"), std::string::npos)
      << report["warnings"];
  EXPECT_NE(ReadText(options.out / "summary.md").find("**Warning:**"), std::string::npos);
  // long_valley's rule counts swaps: its figures need no second, swap-counted v_full.
  EXPECT_EQ(report["game"]["collision_rule"], "same_cell_or_swap");
  EXPECT_FALSE(report["policies"]["baseline"].contains("reach_avoid_full_swaps_counted"));
}

// A reach level above the maximum is reported at once, without a search.
TEST(Synthesize, UnreachableMinReachIsReportedWithoutSearching) {
  testing::TempDir dir;
  SynthesizeOptions options;
  WorldSpec world;
  world = LoadWorld(testing::WorldPath("paper_two_agent"));
  options.out = dir.path() / "out";
  world.evaluation.episodes = 200;
  options.min_reach = 1.0;
  EXPECT_EQ(RunSynthesize(world, options), Status::kFailed);
  const nlohmann::json report = ReadJson(options.out / "report.json");
  const auto& constraint = report["policies"]["min_dependency"]["constraint"];
  EXPECT_EQ(constraint["met"], false);
  EXPECT_TRUE(constraint["trials"].empty());
  EXPECT_NE(report["warnings"][0].get<std::string>().find("0.9986"), std::string::npos)
      << report["warnings"];
}

}  // namespace
}  // namespace hush
