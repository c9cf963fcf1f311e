// hush: the command line. Exit codes: 0 success, 1 a solver failure (reported
// in the output), 2 bad input (world file, policy file, arguments).
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <memory>
#include <string_view>

#include "app/synthesize.h"
#include "app/tradeoff.h"
#include "sim/world_spec.h"

namespace {

// The %* log flag: "warning: " or "error: " before warnings and errors,
// nothing before information.
class LevelPrefix : public spdlog::custom_flag_formatter {
 public:
  void format(const spdlog::details::log_msg& message, const std::tm&,
              spdlog::memory_buf_t& out) override {
    if (message.level < spdlog::level::warn) return;
    const std::string_view prefix = message.level == spdlog::level::warn ? "warning: " : "error: ";
    out.append(prefix.data(), prefix.data() + prefix.size());
  }
  std::unique_ptr<custom_flag_formatter> clone() const override {
    return std::make_unique<LevelPrefix>();
  }
};

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("hush"));
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<LevelPrefix>('*').set_pattern("[%H:%M:%S] %^%*%$%v");
  spdlog::set_formatter(std::move(formatter));

  CLI::App app{"hush: multi-robot navigation that plans not to talk"};
  app.require_subcommand(1);
  hush::SynthesizeOptions synth;
  CLI::App* synthesize = app.add_subcommand(
      "synthesize", "synthesize pi_base and pi_MD on a world's grid game and evaluate them");
  synthesize->add_option("world", synth.world, "world file (YAML)")->required();
  synthesize->add_option("--out", synth.out, "output directory (replaced)")->required();
  synthesize->add_option("--seed", synth.seed, "Monte Carlo seed (overrides the world)");
  synthesize->add_option("--solver", synth.solver, "CCP subproblem solver: fast | ipopt")
      ->check(CLI::IsMember({"fast", "ipopt"}));
  synthesize->add_option("--baseline", synth.baseline, "baseline: greedy | lp")
      ->check(CLI::IsMember({"greedy", "lp"}));
  synthesize->add_option("--baseline-file", synth.baseline_file,
                         "import the baseline policy from a CSV (state,action,probability)");
  synthesize->add_option("--episodes", synth.episodes, "Monte Carlo episodes per figure")
      ->check(CLI::PositiveNumber);
  synthesize->add_option("--iterations", synth.iterations, "CCP iterations")
      ->check(CLI::NonNegativeNumber);
  synthesize->add_option("--believed-end", synth.believed_end,
                         "action when the imagined state is absorbing: uniform | stay | resample")
      ->check(CLI::IsMember({"uniform", "stay", "resample"}));
  synthesize->add_option("--starts", synth.starts, "random CCP starts besides entropy, reach, baseline")
      ->check(CLI::NonNegativeNumber);
  synthesize->add_flag("--single-start", synth.single_start,
                       "run the CCP from the paper's entropy initial guess only");
  auto* min_reach = synthesize->add_option(
      "--min-reach", synth.min_reach,
      "least correlated pi_MD with v_full at least this (search on the reach weight)");
  min_reach->check(CLI::Range(0.0, 1.0));
  synthesize->add_option("--min-reach-fraction", synth.min_reach_fraction,
                         "as --min-reach, as a fraction of the maximum reach-avoid probability")
      ->check(CLI::Range(0.0, 1.0))
      ->excludes(min_reach);
  synthesize->add_option("--threads", synth.threads, "threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);

  hush::TradeoffOptions trade;
  CLI::App* tradeoff = app.add_subcommand(
      "tradeoff", "sweep the correlation weight beta: v_full, no-comm success, length, C-bar");
  tradeoff->add_option("world", trade.world, "world file (YAML)")->required();
  tradeoff->add_option("--out", trade.out, "output directory (replaced)")->required();
  tradeoff->add_option("--betas", trade.betas, "correlation weights to sweep")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  tradeoff->add_option("--episodes", trade.episodes, "Monte Carlo episodes per point")
      ->check(CLI::PositiveNumber);
  tradeoff->add_option("--iterations", trade.iterations, "CCP iterations")
      ->check(CLI::NonNegativeNumber);
  tradeoff->add_option("--starts", trade.starts, "random CCP starts per point")
      ->check(CLI::NonNegativeNumber);
  tradeoff->add_flag("--single-start", trade.single_start, "the paper's entropy start only");
  tradeoff->add_option("--threads", trade.threads, "threads (0: all cores)")
      ->check(CLI::NonNegativeNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*synthesize) return hush::RunSynthesize(synth);
    if (*tradeoff) return hush::RunTradeoff(trade);
  } catch (const hush::WorldError& e) {
    std::fprintf(stderr, "hush: error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hush: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hush: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
