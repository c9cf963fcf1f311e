#include "study/run.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_link.h"
#include "abstraction/world_closed_loop.h"
#include "abstraction/world_settings.h"
#include "planning/occupancy.h"
#include "render/heatmap.h"
#include "render/plot.h"
#include "render/scene.h"
#include "render/video.h"
#include "study/output_directory.h"
#include "study/record_file.h"
#include "study/report.h"
#include "study/run_page.h"
#include "study/settings.h"
#include "study/synthesize.h"

namespace hush {
namespace {

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// runs/<world>-<YYYYmmdd-HHMMSS>, creating runs/ (hush's own) when missing.
std::filesystem::path DefaultOut(const WorldSpec& world) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&now));
  std::filesystem::create_directories("runs");
  return std::filesystem::path("runs") / (world.name + "-" + stamp);
}

// The links of the physics sweep: full, none, each q of the world's list
// strictly between them (q = 0 is full, q = 1 none), and the world's own
// link unless it is one of these, which is then marked as the world's.
std::vector<RunLink> SweepLinks(const WorldSpec& world) {
  std::vector<RunLink> links = {
      {.name = "full", .q = 0.0, .model = LinkModel::Perfect(), .recorded = true, .file = "full"},
      {.name = "none", .q = 1.0, .model = LinkModel::Never(), .recorded = true, .file = "none"}};
  for (double q : world.evaluation.q) {
    if (q <= 0.0 || q >= 1.0) continue;
    char name[48];
    std::snprintf(name, sizeof name, "q = %g", q);
    links.push_back({.name = name, .q = q, .model = LinkModel::Bernoulli(q)});
  }
  const LinkModel own = Simplest(WorldLink(world));
  auto same = std::find_if(links.begin(), links.end(),
                           [&](const RunLink& link) { return link.model == own; });
  if (same == links.end()) {
    const bool bernoulli = own.kind == LinkModel::Kind::kBernoulli;
    links.push_back({.name = LinkDescription(own),
                     .q = bernoulli ? std::optional(own.probability) : std::nullopt,
                     .model = own});
    same = links.end() - 1;
  }
  same->world_own = true;
  same->recorded = true;
  same->file = LinkKindName(own.kind);
  return links;
}

// The synthesis report's grid figure of `link` (full, none, a q of its
// list), or nullptr.
const SuccessEstimate* ReportedFigure(const PolicyFigures& figures,
                                      const EvaluationOptions& evaluation, const LinkModel& link) {
  if (link == LinkModel::Perfect()) return &figures.full_comm;
  if (link == LinkModel::Never()) return &figures.no_comm;
  if (link.kind != LinkModel::Kind::kBernoulli) return nullptr;
  const auto q = std::find(evaluation.q.begin(), evaluation.q.end(), link.probability);
  return q == evaluation.q.end() ? nullptr : &figures.intermittent[q - evaluation.q.begin()];
}

// Each policy's grid figure per link: the synthesis report's where it has
// one; the others (the world's own) run here on the grid game with the
// report's rollout options.
void GridFigures(const GridAbstraction& problem, const SynthesisReport& report,
                 RunPhysics& physics) {
  for (size_t p = 0; p < physics.policies.size(); ++p) {
    RunPolicy& policy = physics.policies[p];
    const PolicyFigures& figures = p == 0 ? report.baseline : *report.min_dependency_figures;
    const PolicyExecutor executor(problem.game, problem.analysis, *policy.policy);
    for (const RunLink& link : physics.links) {
      const SuccessEstimate* reported = ReportedFigure(figures, report.evaluation, link.model);
      policy.grid.push_back(reported ? *reported
                                     : executor.Estimate(GridCommunication(link.model, problem),
                                                         report.evaluation.rollouts));
    }
  }
}

ClosedLoopOptions LoopOptions(const WorldSpec& world, const GridAbstraction& problem,
                              const MainJobOptions& options, long long episodes) {
  ClosedLoopOptions loop = ClosedLoopOptionsFromWorld(world, problem);
  loop.episodes = episodes;
  loop.threads = options.threads;
  return loop;
}

// Every policy under every link, options.physics_episodes episodes each.
void SweepPhysics(const WorldSpec& world, const GridAbstraction& problem,
                  const MainJobOptions& options, RunPhysics& physics) {
  const ClosedLoopOptions loop = LoopOptions(world, problem, options, options.physics_episodes);
  const long long total =
      static_cast<long long>(physics.policies.size() * physics.links.size()) * loop.episodes;
  long long before = 0;
  for (RunPolicy& policy : physics.policies) {
    const ClosedLoop closed = MakeClosedLoop(problem, *policy.policy);
    for (const RunLink& link : physics.links) {
      policy.physics.push_back(closed.Estimate(link.model, loop, [&](long long done) {
        if (options.progress) options.progress("physics episodes", before + done, total);
      }));
      before += loop.episodes;
    }
  }
}

// Episode 0 of each policy under each recorded link (full, none, the
// world's own), for the videos; and records of more episodes without
// communication, for the physics heatmaps (epochs only: one frame in 10^6
// steps).
void RecordEpisodes(const WorldSpec& world, const GridAbstraction& problem,
                    const MainJobOptions& options, RunPhysics& physics) {
  ClosedLoopOptions loop = LoopOptions(world, problem, options, 1);
  for (RunPolicy& policy : physics.policies) {
    const ClosedLoop closed = MakeClosedLoop(problem, *policy.policy);
    for (const RunLink& link : physics.links) {
      if (!link.recorded) continue;
      SavedEpisode saved{policy.name, link.name, "", {}, VideoStem(policy.name, link.file)};
      const ClosedLoopEpisode e = closed.RunEpisode(link.model, loop, 0, &saved.record);
      saved.outcome = ToString(e.outcome);
      physics.stems.push_back(saved.video);
      physics.episodes.push_back(std::move(saved));
    }
    loop.frame_every = 1'000'000;
    for (int e = 0; e < kHeatmapEpisodes; ++e) {
      EpisodeRecord record;
      closed.RunEpisode(LinkModel::Never(), loop, e, &record);
      policy.visits.push_back(std::move(record));
    }
    loop.frame_every = 1;
  }
}

// The saved records of a run directory, record_<k>.json in order of k.
std::vector<std::filesystem::path> SavedRecords(const std::filesystem::path& run) {
  std::vector<std::filesystem::path> paths;
  for (int k = 0; std::filesystem::exists(run / ("record_" + std::to_string(k) + ".json")); ++k) {
    paths.push_back(run / ("record_" + std::to_string(k) + ".json"));
  }
  if (paths.empty() || !std::filesystem::exists(run / "world.yaml")) {
    throw std::invalid_argument(run.string() +
                                ": not a `hush run` output (no world.yaml and record_0.json)");
  }
  return paths;
}

}  // namespace

void RenderRun(const RenderOptions& options) {
  const std::vector<std::filesystem::path> records = SavedRecords(options.run);
  if (options.episode && (*options.episode < 0 || *options.episode >= std::ssize(records))) {
    throw std::invalid_argument("--episode " + std::to_string(*options.episode) + ": the run has " +
                                std::to_string(records.size()) + " records (0 to " +
                                std::to_string(records.size() - 1) + ")");
  }
  const std::filesystem::path out =
      options.out ? *options.out : std::filesystem::path(options.run.string() + "-rendered");
  OutputDirectory output(out, {"render", options.force, options.wait});
  const WorldSpec world = LoadWorld(options.run / "world.yaml");
  const GridAbstraction problem = BuildStudyAbstraction(world);
  FrameOptions frame;
  frame.width = options.video.width;
  frame.height = options.video.height;
  SceneRenderer renderer(MakeScene(problem.physics), frame);
  for (int k = 0; k < std::ssize(records); ++k) {
    if (options.episode && *options.episode != k) continue;
    const SavedEpisode e = ReadSavedEpisode(records[k]);
    CheckRecord(e.record, problem.game.num_agents());
    const Caption caption{world.name, e.policy, e.communication, e.outcome};
    if (options.frame) {
      if (*options.frame >= e.record.frame_count) {
        throw std::invalid_argument("--frame " + std::to_string(*options.frame) + ": record " +
                                    std::to_string(k) + " has " +
                                    std::to_string(e.record.frame_count) + " frames");
      }
      const std::string still = e.video + "_frame" + std::to_string(*options.frame) + ".png";
      WriteFramePng(output.path() / still, renderer, e.record, *options.frame, caption);
      continue;
    }
    const std::string name = e.video + ".mp4";
    const VideoResult result =
        WriteEpisodeVideo(output.path() / name, renderer, {{&e.record, caption}},
                          {options.video.fps, options.video.speed, 1.0});
    spdlog::info("{}: {} frames, {}", name, result.frames, ToString(result.codec));
  }
  output.Commit();
  spdlog::info("wrote {}", out.string());
}

MainJobResult RunMainJob(const WorldSpec& world, const MainJobOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const std::filesystem::path out = options.out ? *options.out : DefaultOut(world);
  OutputDirectory output(
      out, {.command = "run",
            .force = options.force,
            .wait = options.wait,
            .writes = {"world.yaml", "report.json", "timings.json", "summary.md", "index.html"}});
  SynthesizeOptions synthesis;
  synthesis.threads = options.threads;
  synthesis.progress = options.progress;
  synthesis.min_reach = options.min_reach;
  synthesis.min_reach_fraction = options.min_reach_fraction;
  CheckSynthesisOptions(world, synthesis);
  const GridAbstraction problem = BuildStudyAbstraction(world, options.progress);
  spdlog::info("world {}", world.name);

  Policy min_dependency;
  const SynthesisReport report = SynthesizeAndEvaluate(world, problem, synthesis, min_dependency);
  RunPhysics physics;
  physics.links = SweepLinks(world);
  physics.policies.push_back(
      {.name = "pi_base", .policy = &report.baseline_source.synthesis.policy});
  if (report.min_dependency.result.ok) {
    physics.policies.push_back({.name = "pi_MD", .policy = &min_dependency});
  }
  GridFigures(problem, report, physics);
  physics.synthesis_seconds = Since(started);
  SweepPhysics(world, problem, options, physics);
  physics.warnings = RunPhysicsWarnings(problem, physics);
  for (const std::string& warning : physics.warnings) spdlog::warn("{}", warning);
  RecordEpisodes(world, problem, options, physics);
  physics.physics_seconds = Since(started) - physics.synthesis_seconds;

  WritePolicyFiles(output, report, min_dependency);
  WriteRunMedia(output, world, problem, report, physics, options.video, options.videos,
                options.threads, options.progress);
  physics.total_seconds = Since(started);
  WriteRunPages(output, world, problem, report, physics);
  output.Commit();
  spdlog::info("wrote {} in {:.1f} s: open {}", out.string(), physics.total_seconds,
               (out / "index.html").string());
  return {report.min_dependency.result.ok ? Status::kDone : Status::kFailed, out,
          physics.total_seconds};
}

}  // namespace hush
