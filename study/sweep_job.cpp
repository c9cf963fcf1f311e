#include "study/sweep_job.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>

#include "abstraction/world_closed_loop.h"
#include "abstraction/world_settings.h"
#include "api/hush.h"
#include "render/heatmap.h"
#include "render/scene.h"
#include "render/video.h"
#include "study/evaluate.h"
#include "study/output_directory.h"
#include "study/run_page.h"

namespace hush {
namespace {

Json FractionJson(const Fraction& f) {
  return {{"count", f.count},
          {"episodes", f.episodes},
          {"rate", f.value},
          {"low", f.low},
          {"high", f.high}};
}

double Slip(const WorldSpec& world) {
  return world.continuous ? world.continuous->abstraction.slip : world.grid.slip;
}

// The job's parameters as run (the world's own where the job sets none).
Json ParametersJson(const SweepJob& job, const WorldSpec& world, const WorldStatistics& s) {
  Json row;
  row["world"] = world.name;
  row["world_file"] = job.world_text;
  row["policy"] = job.policy_text;
  row["correlation_weight"] =
      job.policy == "min_dependency" ? Json(world.synthesis.correlation_weight) : Json(nullptr);
  row["comm"] = s.comm.text;
  row["believed_end"] = SettingNameOf(kBelievedEndNames, world.evaluation.believed_end);
  row["slip"] = Slip(world);
  row["seed"] = s.seed;
  row["episodes"] = s.episodes;
  row["max_epochs"] = s.max_epochs;
  row["calibrate"] = job.calibrate ? Json(*job.calibrate) : Json(nullptr);
  return row;
}

Json RowJson(const SweepJob& job, const WorldSpec& world, const WorldStatistics& s) {
  Json row = ParametersJson(job, world, s);
  for (const auto& [name, metric] : {std::pair{"success", "success"},
                                     {"grid_success", "success.grid"},
                                     {"collision", "collision_rate"},
                                     {"grid_collision", "collision_rate.grid"},
                                     {"failure", "failure_rate"},
                                     {"separation", "separation_rate"},
                                     {"water", "water_rate"},
                                     {"stuck", "stuck_rate"},
                                     {"timeout", "timeout_rate"},
                                     {"swap", "swap_rate"},
                                     {"grid_swap", "swap_rate.grid"}}) {
    row[name] = FractionJson(FigureOf(s, metric));
  }
  row["contacts_per_episode"] = s.physics.contacts_per_episode;
  const double gap = s.physics.closest_gap.median;
  row["closest_gap_median_m"] = std::isfinite(gap) ? Json(gap) : Json(nullptr);
  // Means over successful episodes: none without any (an empty field, nan in .dat).
  row["time_to_goal_s"] =
      s.physics.successes > 0 ? Json(s.physics.mean_time_to_goal) : Json(nullptr);
  row["grid_steps"] = s.grid.mean_steps;
  // Whether the grid game already counts a swap as a collision (then its
  // swaps are collisions planned around, not passes the planner allows).
  row["swaps_collide"] = s.planning && s.planning->game.swaps_collide();
  return row;
}

// Renderers share one process-wide offscreen context setup: one job renders
// at a time.
std::mutex& RenderMutex() {
  static std::mutex mutex;
  return mutex;
}

// Every robot's grid occupancy under the job's policy, and episode 0 in the
// physics under the job's link as a video and its last frame.
void WriteMedia(const OutputDirectory& output, const WorldSpec& world, const WorldStatistics& s) {
  const GridAbstraction& problem = *s.planning;
  const SceneSpec scene = MakeScene(problem.physics);
  std::lock_guard lock(RenderMutex());
  const std::string policy = PolicyName(s.policy);
  for (int i = 0; i < problem.game.num_agents(); ++i) {
    WriteOccupancyHeatmap(output.path() / HeatmapFileName(problem, i, policy, "grid"), scene,
                          CellOccupancy(problem, s.joint_policy, i),
                          RobotHeatmap(problem, i, policy, "occupancy x(s) on the grid"));
  }
  const ClosedLoop loop = MakeClosedLoop(problem, s.joint_policy);
  ClosedLoopOptions options = ClosedLoopOptionsFromWorld(world, problem);
  options.max_epochs = s.max_epochs;
  options.seed = s.seed;
  EpisodeRecord record;
  const ClosedLoopEpisode episode = loop.RunEpisode(s.comm.link, options, 0, &record);
  FrameOptions frame;
  frame.width = 960;
  frame.height = 540;
  SceneRenderer renderer(scene, frame);
  const Caption caption{world.name, PolicyName(s.policy), s.comm.text, ToString(episode.outcome)};
  WriteEpisodeVideo(output.path() / "video.mp4", renderer, {{&record, caption}}, {});
  WriteFramePng(output.path() / "video.png", renderer, record, record.frame_count - 1, caption);
}

}  // namespace

std::string PolicyName(const std::string& policy) {
  if (policy == "baseline") return "pi_base";
  if (policy == "min_dependency") return "pi_MD";
  return std::filesystem::path(policy).filename().string();
}

std::string JobId(const SweepJob& job, const std::string& key) {
  return FileName(job.world.stem().string()) + "-" + Fnv1aHex(key).substr(0, 12);
}

Json RunJob(const SweepJob& job, SweepOutputs outputs, const std::string& key,
            const std::filesystem::path& dir, int threads) {
  const auto start = std::chrono::steady_clock::now();
  OutputDirectory output(dir, {"sweep", false});
  const WorldSpec world = JobWorld(job);
  EvaluationRequest request;
  request.policy = job.policy;
  request.comm = job.comm;
  request.episodes = job.episodes;
  request.seed = job.seed;
  request.threads = threads;
  request.calibrate = job.calibrate;
  request.calibration_cache = DefaultCalibrationCache().value_or(std::filesystem::path());
  request.max_epochs = job.max_epochs;
  const WorldStatistics stats = EvaluateWorld(world, request);
  Json row = RowJson(job, world, stats);
  row["key"] = key;
  row["warnings"] = EvaluationWarnings(stats);
  output.Write("report.json", EvaluationReport(world, stats, request, {}).dump(2) + "\n");
  output.Write("summary.md", EvaluationSummary(stats, {}));
  WritePolicyCsv(stats.joint_policy, stats.planning->game, output.path() / "policy.csv");
  if (outputs == SweepOutputs::kFull) WriteMedia(output, world, stats);
  row["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  output.Write("result.json", row.dump(2) + "\n");
  output.Commit();
  return row;
}

std::optional<Json> CompletedRow(const std::filesystem::path& dir, const std::string& key) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(dir / "result.json", error)) return std::nullopt;
  Json row = Json::parse(ReadFileText(dir / "result.json"), nullptr, false);
  if (row.is_discarded() || !row.is_object() || row.value("key", "") != key) return std::nullopt;
  return row;
}

double EstimatedSeconds(const SweepJob& job, const WorldSpec& world, const GameDimensions& game,
                        SweepOutputs outputs) {
  const ContinuousSpec form = ContinuousForm(world);
  const double cells = world.continuous
                           ? static_cast<double>(form.abstraction.rows) * form.abstraction.cols
                           : static_cast<double>(world.grid.rows) * world.grid.cols;
  const double agents = static_cast<double>(form.physics.robots.size());
  // Transient state-action pairs (robots on distinct open cells): a 4-robot
  // crossing of 12 open cells on a 5 x 5 map has 7.4 million; every joint
  // state (25^4 x 625) would count 33 times more.
  double synthesis = 2e-8 * game.transient_states * game.joint_actions;
  if (job.policy == "min_dependency") {
    const double starts = world.synthesis.multistart ? 3.0 + world.synthesis.starts : 1.0;
    synthesis *= starts * world.synthesis.iterations;
  }
  const int epochs = job.max_epochs.value_or(world.evaluation.max_steps);
  const double physics = 3.5e-7 * static_cast<double>(job.episodes) * agents *
                         std::min(epochs, 40) * form.physics.rate;
  const double calibration =
      job.calibrate ? 2e-4 * static_cast<double>(*job.calibrate) * cells * 5.0 : 0.0;
  // outputs: full: a grid heatmap per robot and a 960x540 video of episode 0
  // (a few hundred frames rendered and encoded), a few seconds on one core.
  const double media = outputs == SweepOutputs::kFull ? 4.0 + 0.5 * agents : 0.0;
  return synthesis + physics + calibration + media;
}

}  // namespace hush
