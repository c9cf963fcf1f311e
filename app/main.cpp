// hush: the command line. Exit codes: app/errors.h.
#include <malloc.h>
#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <string_view>

#include "app/errors.h"
#include "app/overrides.h"
#include "app/progress.h"
#include "sim/limits.h"
#include "sim/setting_names.h"
#include "sim/setting_text.h"
#include "sim/world_file.h"
#include "study/abstract.h"
#include "study/evaluate.h"
#include "study/output_directory.h"
#include "study/report.h"
#include "study/run.h"
#include "study/sweep.h"
#include "study/synthesize.h"
#include "study/tradeoff.h"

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

// Flag values are read by the world file's rules (sim/setting_text.h) and
// limits (hush::limits), so both refuse the same values.
CLI::Validator IntegerIn(std::uint64_t min, std::uint64_t max) {
  return CLI::Validator(
      [min, max](std::string& text) {
        std::string error;
        const auto value = hush::ParseInteger(text, min, max, error);
        if (value) text = std::to_string(*value);  // "1e3" -> "1000" for the conversion
        return value ? std::string() : error;
      },
      "INT in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}
CLI::Validator RealIn(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) {
        std::string error;
        return hush::ParseReal(text, min, max, error) ? std::string() : error;
      },
      "NUMBER in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
}
// A path that goes into the report as text.
const CLI::Validator kUtf8Path(
    [](std::string& text) {
      return hush::FindInvalidUtf8(text) == std::string::npos ? std::string()
                                                              : "the path is not UTF-8";
    },
    "");

// The world file and the flags that replace its settings, of the commands
// that read one world.
struct WorldFlags {
  std::filesystem::path world;
  hush::SettingOverrides overrides;
  bool quiet = false;  // --quiet: no progress bars

  hush::WorldSpec Load() const { return hush::LoadWorldWith(world, overrides); }
};

// --episodes and --seed of the Monte Carlo figures (`seed` null: no --seed).
template <typename Episodes, typename Seed>
void AddMonteCarlo(CLI::App* command, Episodes& episodes, Seed* seed) {
  command->add_option("--episodes", episodes, "Monte Carlo episodes per figure")
      ->transform(IntegerIn(1, hush::limits::kEpisodes));
  if (!seed) return;
  command->add_option("--seed", *seed, "Monte Carlo seed (default: the world's evaluation.seed)")
      ->transform(IntegerIn(0, std::numeric_limits<std::uint64_t>::max()));
}

// The synthesis flags every command shares; `all` adds those of the
// commands that synthesize both policies.
void AddOverrides(CLI::App* command, hush::SettingOverrides& overrides, bool all) {
  command->add_option("--iterations", overrides.iterations, "CCP iterations")
      ->transform(IntegerIn(0, hush::limits::kIterations));
  command
      ->add_option("--starts", overrides.starts,
                   "random CCP starts besides entropy, reach, baseline")
      ->transform(IntegerIn(0, hush::limits::kStarts));
  command->add_flag("--single-start", overrides.single_start,
                    "run the CCP from the paper's entropy initial guess only");
  command
      ->add_option("--synthesis-seed", overrides.synthesis_seed,
                   "seed of the random CCP starts (overrides synthesis.seed)")
      ->transform(IntegerIn(0, std::numeric_limits<std::uint64_t>::max()));
  if (!all) return;
  command->add_option("--solver", overrides.solver, "CCP subproblem solver: fast | ipopt")
      ->check(CLI::IsMember(hush::SettingNames(hush::kSolverNames)));
  command->add_option("--baseline", overrides.baseline, "baseline: greedy | lp")
      ->check(CLI::IsMember(hush::SettingNames(hush::kBaselineNames)));
  command
      ->add_option("--believed-end", overrides.believed_end,
                   "action when the imagined state is absorbing: uniform | stay | resample")
      ->check(CLI::IsMember(hush::SettingNames(hush::kBelievedEndNames)));
}

constexpr char kOutHelp[] =
    "output directory: created, or replaced as a whole if hush wrote it (complete or absent, "
    "even if hush is killed); a directory with files hush did not write is refused (see "
    "--force); another hush writing it at the time is refused (see --wait)";
constexpr char kForceHelp[] =
    "write into an --out directory holding files hush did not write: they are kept as they "
    "are and hush's files are added beside them; never deletes or overwrites a file hush did "
    "not write";
constexpr char kWaitHelp[] =
    "if another hush process is writing the same --out, wait for it to finish instead of "
    "refusing (exit 2)";

// --min-reach and --min-reach-fraction (synthesize, run): pi_MD's constrained form.
void AddMinReach(CLI::App* command, std::optional<double>& min_reach,
                 std::optional<double>& fraction) {
  CLI::Option* absolute = command->add_option(
      "--min-reach", min_reach,
      "least correlated pi_MD with v_full at least this (search on the reach weight)");
  absolute->check(RealIn(0.0, 1.0));
  command
      ->add_option("--min-reach-fraction", fraction,
                   "as --min-reach, as a fraction of the maximum reach-avoid probability")
      ->check(RealIn(0.0, 1.0))
      ->excludes(absolute);
}

CLI::App* AddRun(CLI::App& app, WorldFlags& flags, hush::MainJobOptions& run_options) {
  CLI::App* run = app.add_subcommand(
      "run",
      "the main job: synthesize both policies, evaluate them on the grid and in the physics "
      "with full, no and the world's own communication and over the world's q list, write "
      "report, summary, heatmaps, plots, videos and index.html (warnings in the log, "
      "summary.md, report.json and a box at the top of index.html); the grid follows the "
      "world's collision rule (same_cell_or_swap: swaps collide, as in the physics)");
  run->add_option("world", flags.world,
                  "world file (default worlds/paper_two_agent.yaml, here or as installed)")
      ->check(kUtf8Path)
      ->capture_default_str();
  run->add_option("--out", run_options.out,
                  std::string(kOutHelp) + " (default runs/<world>-<timestamp>)");
  run->add_flag("--force", run_options.force, kForceHelp);
  run->add_flag("--wait", run_options.wait, kWaitHelp);
  run->add_flag("--quiet", flags.quiet,
                "no progress bars on stderr (slip calibration, CCP iterations, physics episodes)");
  run->add_option("--physics-episodes", run_options.physics_episodes,
                  "Box2D episodes per policy and link")
      ->transform(IntegerIn(1, hush::limits::kEpisodes))
      ->capture_default_str();
  run->add_option("--video-width", run_options.video.width, "video frame width, px (even)")
      ->transform(IntegerIn(160, 8192));
  run->add_option("--video-height", run_options.video.height, "video frame height, px (even)")
      ->transform(IntegerIn(120, 8192));
  run->add_option("--video-speed", run_options.video.speed, "simulated seconds per second of video")
      ->check(RealIn(0.01, 1000.0));
  AddMonteCarlo(run, flags.overrides.episodes, &flags.overrides.seed);
  AddOverrides(run, flags.overrides, true);
  AddMinReach(run, run_options.min_reach, run_options.min_reach_fraction);
  run->add_option("--threads", run_options.threads, "threads (0: all cores)")
      ->transform(IntegerIn(0, hush::limits::kThreads));
  const std::map<std::string, hush::VideoSelection> videos = {{"none", hush::VideoSelection::kNone},
                                                              {"one", hush::VideoSelection::kOne},
                                                              {"all", hush::VideoSelection::kAll}};
  run->add_option("--videos", run_options.videos,
                  "videos to write: none, one (pi_MD without communication, else pi_base) or "
                  "all; the records are saved either way (`hush render` draws them)")
      ->transform(CLI::CheckedTransformer(videos))
      ->default_str("all");
  return run;
}

CLI::App* AddRender(CLI::App& app, hush::RenderOptions& render_options) {
  CLI::App* render = app.add_subcommand(
      "render", "render the videos of a run's saved episode records again, without simulating");
  render->add_option("run", render_options.run, "a `hush run` output directory")
      ->required()
      ->check(kUtf8Path);
  render->add_option("--out", render_options.out,
                     std::string(kOutHelp) + " (default RUN-rendered)");
  render->add_flag("--force", render_options.force, kForceHelp);
  render->add_flag("--wait", render_options.wait, kWaitHelp);
  render
      ->add_option("--frame", render_options.frame,
                   "write a still PNG of this recorded frame (from 0) instead of the videos")
      ->transform(IntegerIn(0, 100000000));
  render->add_option("--episode", render_options.episode, "only record K (record_K.json)")
      ->transform(IntegerIn(0, 1000000));
  render->add_option("--video-width", render_options.video.width, "video frame width, px (even)")
      ->transform(IntegerIn(160, 8192));
  render->add_option("--video-height", render_options.video.height, "video frame height, px (even)")
      ->transform(IntegerIn(120, 8192));
  return render;
}

CLI::App* AddSynthesize(CLI::App& app, WorldFlags& flags, hush::SynthesizeOptions& synth) {
  CLI::App* synthesize = app.add_subcommand(
      "synthesize",
      "synthesize pi_base and pi_MD on a world's grid game and evaluate them, under the "
      "world's collision rule (report.json: game.collision_rule, next to game.max_reach_avoid)");
  synthesize->add_option("world", flags.world, "world file (YAML)")->required()->check(kUtf8Path);
  synthesize->add_option("--out", synth.out, kOutHelp)->required();
  synthesize->add_flag("--force", synth.force, kForceHelp);
  synthesize->add_flag("--wait", synth.wait, kWaitHelp);
  AddMonteCarlo(synthesize, flags.overrides.episodes, &flags.overrides.seed);
  AddOverrides(synthesize, flags.overrides, true);
  synthesize
      ->add_option("--baseline-file", synth.baseline_file,
                   "import the baseline policy from a CSV (state,action,probability; a "
                   "`# hush policy:` header naming another game is refused)")
      ->check(kUtf8Path);
  AddMinReach(synthesize, synth.min_reach, synth.min_reach_fraction);
  synthesize->add_flag("--quiet", flags.quiet, "no progress bar on stderr (CCP iterations)");
  synthesize->add_option("--threads", synth.threads, "threads (0: all cores)")
      ->transform(IntegerIn(0, hush::limits::kThreads));
  return synthesize;
}

CLI::App* AddTradeoff(CLI::App& app, WorldFlags& flags, hush::TradeoffOptions& trade) {
  CLI::App* tradeoff = app.add_subcommand(
      "tradeoff", "sweep the correlation weight beta: v_full, no-comm success, length, C-bar");
  tradeoff->add_option("world", flags.world, "world file (YAML)")->required()->check(kUtf8Path);
  tradeoff->add_option("--out", trade.out, kOutHelp)->required();
  tradeoff->add_flag("--force", trade.force, kForceHelp);
  tradeoff->add_flag("--wait", trade.wait, kWaitHelp);
  tradeoff->add_option("--betas", trade.betas, "correlation weights to sweep")
      ->delimiter(',')
      ->check(RealIn(hush::limits::kMinWeight, hush::limits::kMaxWeight));
  AddMonteCarlo(tradeoff, flags.overrides.episodes, &flags.overrides.seed);
  AddOverrides(tradeoff, flags.overrides, false);
  tradeoff->add_flag("--quiet", flags.quiet,
                     "only warnings and errors on stderr (no line per beta)");
  tradeoff->add_option("--threads", trade.threads, "threads (0: all cores)")
      ->transform(IntegerIn(0, hush::limits::kThreads));
  return tradeoff;
}

// `hush abstract`'s world file and --coverage.
struct AbstractFlags {
  std::filesystem::path world;
  bool coverage = false;
};

CLI::App* AddAbstract(CLI::App& app, AbstractFlags& abstract_options) {
  CLI::App* abstract = app.add_subcommand(
      "abstract", "print the grid the planner sees for a world, as a grid world file");
  abstract->add_option("world", abstract_options.world, "world file (YAML)")
      ->required()
      ->check(kUtf8Path);
  abstract->add_flag("--coverage", abstract_options.coverage,
                     "also print each cell's mountain and water coverage fractions");
  return abstract;
}

CLI::App* AddEvaluate(CLI::App& app, WorldFlags& flags, hush::EvaluateOptions& eval) {
  CLI::App* evaluate = app.add_subcommand(
      "evaluate",
      "run one policy in the Box2D physics and on the grid: success, collisions, closest "
      "approach, steps to goal over the successful episodes; the grid side counts swaps as "
      "collisions whatever the world's rule; warnings as `warning:` lines");
  evaluate->add_option("world", flags.world, "world file (YAML)")->required()->check(kUtf8Path);
  evaluate
      ->add_option("--policy", eval.request.policy,
                   "baseline | min_dependency | a policy CSV (state,action,probability; a "
                   "`# hush policy:` header naming another game is refused)")
      ->capture_default_str();
  evaluate->add_option(
      "--comm", eval.request.comm,
      "link: full | none | bernoulli:Q (down with probability Q per epoch) | loss:P (lost for "
      "good with probability P per epoch) | los[:RANGE] (line of sight within RANGE m > 0, "
      "default the world's range or 10; line_of_sight is the same); default: the world's "
      "communication section (grid worlds: full)");
  evaluate
      ->add_option("--calibrate", eval.request.calibrate,
                   "calibrate the grid figure's transitions in the physics, with this many "
                   "trials per cell and action (kept in $HUSH_CACHE_DIR, else "
                   "$XDG_CACHE_HOME/hush or ~/.cache/hush; HUSH_CACHE_DIR=off: not kept)")
      ->transform(IntegerIn(1, hush::limits::kCalibrationSamples));
  evaluate
      ->add_option("--max-epochs", eval.request.max_epochs,
                   "decision epochs before an episode is a timeout (default: "
                   "evaluation.max_steps)")
      ->transform(IntegerIn(1, hush::limits::kMaxSteps));
  evaluate->add_option(
      "--expect", eval.expectations,
      "METRIC OP VALUE, e.g. \"success>=0.9\" or \"collision_rate<=0.02\" (repeatable): exit "
      "3 unless the figure's whole Wilson 95% interval lies on the expected side");
  evaluate->add_option("--out", eval.out, kOutHelp);
  evaluate->add_flag("--quiet", flags.quiet,
                     "no progress bars on stderr (slip calibration, physics episodes)");
  evaluate->add_flag("--force", eval.force, kForceHelp);
  evaluate->add_flag("--wait", eval.wait, kWaitHelp);
  AddMonteCarlo(evaluate, eval.request.episodes, &eval.request.seed);
  AddOverrides(evaluate, flags.overrides, true);
  evaluate->add_option("--threads", eval.request.threads, "threads (0: all cores)")
      ->transform(IntegerIn(0, hush::limits::kThreads));
  return evaluate;
}

CLI::App* AddSweep(CLI::App& app, hush::SweepOptions& sweep, bool& quiet) {
  CLI::App* command = app.add_subcommand(
      "sweep",
      "run the jobs of a sweep file (docs/sweep-format.md) on all cores, or over MPI ranks "
      "with mpirun -n N hush sweep ...; resumable: complete jobs are not run again");
  command->add_option("sweep", sweep.sweep, "sweep file (YAML)")->required()->check(kUtf8Path);
  command->add_option("--out", sweep.out,
                      "output directory: jobs/<id>/ per job and results/ (default "
                      "runs/sweep-<name>); run the same command again to resume");
  command->add_flag("--dry-run", sweep.dry_run,
                    "list the jobs, which are complete, and their estimated cost; run nothing");
  command
      ->add_option("--threads", sweep.threads,
                   "worker threads of each process, one job each (0: the cores of the "
                   "machine shared by its ranks)")
      ->transform(IntegerIn(0, hush::limits::kThreads));
  command->add_flag("--quiet", quiet, "no progress bar on stderr");
  command->add_flag("--force", sweep.force, kForceHelp);
  command->add_flag("--wait", sweep.wait, kWaitHelp);
  return command;
}

// The MPI ranks when an MPI launcher started hush, else none. Ranks other
// than 0 log warnings and errors only.
std::unique_ptr<hush::Cluster> ConnectRanks(int* argc, char*** argv) {
  if (!hush::LaunchedByMpi()) return nullptr;
  std::unique_ptr<hush::Cluster> cluster = hush::ConnectMpi(argc, argv);
  if (cluster->rank() != 0) spdlog::set_level(spdlog::level::warn);
  return cluster;
}

// The world `hush run` takes when given none: worlds/paper_two_agent.yaml
// here, else beside the binary (../share/hush/worlds of an installed hush,
// ../../worlds of the build tree's), else the relative path (whose error
// then says where it was looked for).
std::filesystem::path DefaultWorld() {
  const std::filesystem::path name = "worlds/paper_two_agent.yaml";
  std::error_code error;
  if (std::filesystem::exists(name, error)) return name;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return name;
  const std::filesystem::path dir = binary.parent_path();
  for (const std::filesystem::path& candidate :
       {dir / "../share/hush" / name, dir / "../.." / name}) {
    if (std::filesystem::exists(candidate, error)) return candidate.lexically_normal();
  }
  return name;
}

// `hush evaluate`'s output on stdout: the table, a `warning: ` line per
// warning (EvaluationWarnings) and the expectations with their figures.
void PrintEvaluation(const hush::EvaluateResult& result) {
  if (!result.statistics) return;  // not rank 0
  std::fputs(hush::EvaluationTable(*result.statistics).c_str(), stdout);
  for (const std::string& warning : hush::EvaluationWarnings(*result.statistics)) {
    std::printf("warning: %s\n", warning.c_str());
  }
  for (const hush::ExpectationResult& c : result.checks) {
    std::printf("expect %s\n", hush::Describe(c).c_str());
  }
  std::fflush(stdout);
}

// Runs `study` with a progress bar on stderr (none when `quiet`), handed to
// it through `progress`, and finishes the bar.
template <typename Study>
auto WithProgress(bool quiet, hush::StageProgress& progress, Study study) {
  hush::StagedProgress bar(quiet);
  progress = [&bar](const std::string& stage, long long done, long long total) {
    bar.Update(stage, done, total);
  };
  auto result = study();
  bar.Finish();
  progress = nullptr;
  return result;
}

// Prints the grid `hush abstract` gives for a world.
void PrintAbstraction(const AbstractFlags& flags) {
  const std::string text = hush::AbstractGridText(hush::LoadWorld(flags.world), flags.coverage);
  std::fwrite(text.data(), 1, text.size(), stdout);
  if (std::fflush(stdout) != 0) {
    throw std::runtime_error(std::string("cannot write to standard output: ") +
                             std::strerror(errno));
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Blocks of 4 MB and more are mapped and unmapped on their own, so that
  // what a phase frees goes back to the system: glibc otherwise raises the
  // threshold up to 32 MB as blocks are freed, and the per-program arrays
  // of the CCP's worker threads (15 MB each on four agents) stay resident
  // after the CCP (200 MB at the peak of `hush synthesize` there).
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  // Before any thread exists: every thread inherits the blocked signals.
  hush::InstallInterruptCleanup();
  spdlog::set_default_logger(spdlog::stderr_color_mt("hush"));
  // Progress lines go to the same stream at their own level (app/progress.h).
  spdlog::register_logger(std::make_shared<spdlog::logger>(
      hush::kProgressLogger, spdlog::default_logger()->sinks().begin(),
      spdlog::default_logger()->sinks().end()));
  auto formatter = std::make_unique<spdlog::pattern_formatter>();
  formatter->add_flag<LevelPrefix>('*').set_pattern("[%H:%M:%S] %^%*%$%v");
  spdlog::set_formatter(std::move(formatter));

  CLI::App app{"hush: multi-robot navigation that plans not to talk"};
  app.require_subcommand(1);
  app.set_version_flag("--version", hush::VersionText());

  WorldFlags run_flags;
  run_flags.world = DefaultWorld();
  hush::MainJobOptions run_options;
  CLI::App* run = AddRun(app, run_flags, run_options);
  hush::RenderOptions render_options;
  CLI::App* render = AddRender(app, render_options);
  WorldFlags synth_flags;
  hush::SynthesizeOptions synth;
  CLI::App* synthesize = AddSynthesize(app, synth_flags, synth);
  WorldFlags trade_flags;
  hush::TradeoffOptions trade;
  AddTradeoff(app, trade_flags, trade);  // the command when no other is
  AbstractFlags abstract_flags;
  CLI::App* abstract = AddAbstract(app, abstract_flags);
  WorldFlags eval_flags;
  hush::EvaluateOptions eval;
  CLI::App* evaluate = AddEvaluate(app, eval_flags, eval);
  hush::SweepOptions sweep_options;
  bool sweep_quiet = false;
  CLI::App* sweep = AddSweep(app, sweep_options, sweep_quiet);

  std::unique_ptr<hush::Cluster> cluster;
  const int connected = hush::RunCommand([&] {
    cluster = ConnectRanks(&argc, &argv);
    return hush::kExitDone;
  });
  if (connected != hush::kExitDone) return connected;
  const bool root = cluster == nullptr || cluster->rank() == 0;

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return root ? app.exit(e) : hush::kExitDone;  // --help, --version
    // The prefix of every error hush reports (app/errors.h).
    if (root) std::fprintf(stderr, "hush: error: %s\nRun `hush --help` for more.\n", e.what());
    return hush::kExitBadInput;
  }
  // Rank 0 reports errors; the others, which meet the same ones, stay quiet.
  return hush::RunCommand(root, [&] {
    if (cluster && cluster->size() > 1 && !*sweep && !*evaluate) {
      throw std::invalid_argument(
          "only `hush sweep` and `hush evaluate` share their work over MPI ranks; run the "
          "other commands without mpirun (or with -n 1)");
    }
    if (*sweep) {
      std::vector<std::unique_ptr<hush::Cluster>> local;
      if (!cluster) local = hush::InProcessCluster(1);
      hush::Cluster& ranks = cluster ? *cluster : *local.front();
      return hush::ExitCode(WithProgress(sweep_quiet || !root, sweep_options.progress,
                                         [&] { return hush::RunSweep(sweep_options, ranks); }));
    }
    if (*evaluate) {
      const hush::WorldSpec world = eval_flags.Load();
      const hush::EvaluateResult result =
          WithProgress(eval_flags.quiet || !root, eval.request.progress,
                       [&] { return hush::RunEvaluation(world, eval, cluster.get()); });
      PrintEvaluation(result);
      return hush::ExitCode(result.status);
    }
    if (*abstract) {
      PrintAbstraction(abstract_flags);
    } else if (*run) {
      const hush::WorldSpec world = run_flags.Load();
      return hush::ExitCode(WithProgress(run_flags.quiet, run_options.progress, [&] {
                              return hush::RunMainJob(world, run_options);
                            }).status);
    } else if (*render) {
      hush::RenderRun(render_options);
    } else if (*synthesize) {
      const hush::WorldSpec world = synth_flags.Load();
      return hush::ExitCode(WithProgress(synth_flags.quiet, synth.progress,
                                         [&] { return hush::RunSynthesize(world, synth); }));
    } else {
      if (trade_flags.quiet) spdlog::set_level(spdlog::level::warn);
      hush::RunTradeoff(trade_flags.Load(), trade);
    }
    return hush::kExitDone;
  });
}
