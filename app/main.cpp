// hush: the command line. Exit codes: 0 success, 1 a solver failure (reported
// in the output), 2 bad input (world file, policy file, arguments, --out),
// 128 + N interrupted by signal N (the unfinished output removed).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "app/output_directory.h"
#include "app/synthesize.h"
#include "app/tradeoff.h"
#include "sim/world_spec.h"

int main(int argc, char** argv) {
  // Before any thread exists: every thread inherits the blocked signals.
  hush::InstallInterruptCleanup();
  spdlog::set_default_logger(spdlog::stderr_color_mt("hush"));
  spdlog::set_pattern("[%H:%M:%S] %v");

  const char* kOutHelp =
      "output directory: created, or replaced as a whole if hush wrote it; a directory with "
      "files hush did not write is refused (see --force)";
  const char* kForceHelp =
      "write into an --out directory holding files hush did not write: they are kept as they "
      "are and hush's files are added beside them; never deletes or overwrites a file hush did "
      "not write";
  CLI::App app{"hush: multi-robot navigation that plans not to talk"};
  app.require_subcommand(1);
  hush::SynthesizeOptions synth;
  CLI::App* synthesize = app.add_subcommand(
      "synthesize", "synthesize pi_base and pi_MD on a world's grid game and evaluate them");
  synthesize->add_option("world", synth.world, "world file (YAML)")->required();
  synthesize->add_option("--out", synth.out, kOutHelp)->required();
  synthesize->add_flag("--force", synth.force, kForceHelp);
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
  tradeoff->add_option("--out", trade.out, kOutHelp)->required();
  tradeoff->add_flag("--force", trade.force, kForceHelp);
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
  } catch (const hush::OutputError& e) {
    std::fprintf(stderr, "hush: error: %s\n", e.what());
    return 2;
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
