#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "abstraction/world_settings.h"
#include "api/hush.h"
#include "api/policies.h"
#include "sim/line_of_sight.h"
#include "sim/physics_world.h"
#include "sim/setting_text.h"

namespace hush {
namespace {

[[noreturn]] void BadComm(std::string_view text, const std::string& why) {
  throw std::invalid_argument("--comm " + Quoted(text) + ": " + why +
                              " (full, none, bernoulli:Q, loss:P, los or los:RANGE)");
}

// The number after "name:" of a setting, in [min, max].
double CommParameter(std::string_view text, std::string_view value, double min, double max) {
  std::string error;
  const std::optional<double> number = ParseReal(value, min, max, error);
  if (!number) BadComm(text, "the parameter " + error);
  return *number;
}

// Validates the request's numbers, naming the flag of each.
void CheckRequest(const EvaluationRequest& request) {
  if (request.episodes < 1 || request.episodes > limits::kEpisodes) {
    throw std::invalid_argument("--episodes must be between 1 and " +
                                std::to_string(limits::kEpisodes));
  }
  if (request.calibrate &&
      (*request.calibrate < 1 || *request.calibrate > limits::kCalibrationSamples)) {
    throw std::invalid_argument("--calibrate must be between 1 and " +
                                std::to_string(limits::kCalibrationSamples));
  }
  if (request.max_epochs && (*request.max_epochs < 1 || *request.max_epochs > limits::kMaxSteps)) {
    throw std::invalid_argument("--max-epochs must be between 1 and " +
                                std::to_string(limits::kMaxSteps));
  }
  if (request.first_episode < 0 || request.first_episode > limits::kEpisodes) {
    throw std::invalid_argument("the first episode must be between 0 and " +
                                std::to_string(limits::kEpisodes));
  }
  if (request.threads < 0) throw std::invalid_argument("--threads must be >= 0");
}

// pi_base, pi_MD or a policy file on the planning game.
Policy ObtainPolicy(const WorldSpec& world, const GridAbstraction& problem,
                    const std::string& policy, int threads) {
  if (policy != "baseline" && policy != "min_dependency") {
    return ReadPolicyCsv(policy, problem.game);
  }
  const TransientTables tables = BuildTransientTables(problem.game, problem.analysis);
  const MaxReachAvoid optimum = SolveOptimum(problem, tables, threads);
  BaselineSource baseline = ChooseBaseline(world, std::nullopt, problem, tables, optimum);
  if (policy == "baseline") return std::move(baseline.synthesis.policy);
  const MinDependencyRequest request = MinDependencyRequestFromWorld(world, threads);
  const MinDependencySynthesis md =
      SynthesizePiMd(problem, tables, request, baseline.synthesis.policy, optimum.initial_value);
  for (const std::string& warning : md.warnings) spdlog::warn("{}", warning);
  if (!md.result.ok) throw SolverError("no pi_MD was found: " + md.result.failure);
  return PolicyFromDense(problem.game, problem.analysis, md.result.policy);
}

// The grid's link: the same model; line of sight between the cells' centres.
CommunicationModel GridComm(const LinkModel& link, const GridAbstraction& problem,
                            const PhysicsWorld& terrain) {
  switch (link.kind) {
    case LinkModel::Kind::kPerfect:
      return CommunicationModel::Full();
    case LinkModel::Kind::kNever:
      return CommunicationModel::Never();
    case LinkModel::Kind::kBernoulli:
      return CommunicationModel::Bernoulli(link.probability);
    case LinkModel::Kind::kGeometricLoss:
      return CommunicationModel::GeometricLoss(link.probability);
    case LinkModel::Kind::kLineOfSight:
      break;
  }
  CommunicationModel model;
  model.kind = CommunicationModel::Kind::kCustom;
  model.availability = [&problem, &terrain, range = link.range](std::span<const int> states,
                                                                std::span<const int>) {
    const MarkovGame& game = problem.game;
    const int joint = states.back();
    for (int i = 0; i < game.num_agents(); ++i) {
      const Vec2 a = problem.cells.Centre(game.LocalState(joint, i));
      for (int j = i + 1; j < game.num_agents(); ++j) {
        const Vec2 b = problem.cells.Centre(game.LocalState(joint, j));
        const Vec2 d = b - a;
        if (d.x * d.x + d.y * d.y > range * range || terrain.MountainBetween(a, b)) return false;
      }
    }
    return true;
  };
  return model;
}

// The terrain alone, for the grid's line-of-sight tests.
PhysicsSpec TerrainOnly(const PhysicsSpec& physics) {
  PhysicsSpec terrain = physics;
  terrain.robots.clear();
  return terrain;
}

}  // namespace

CommSetting ParseComm(std::string_view text, double default_range) {
  const size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const bool has_value = colon != std::string_view::npos;
  const std::string_view value = has_value ? text.substr(colon + 1) : std::string_view{};
  CommSetting setting{std::string(text), {}};
  if (name == "full" || name == "none") {
    if (has_value) BadComm(text, "`" + std::string(name) + "` takes no parameter");
    setting.link = name == "full" ? LinkModel::Perfect() : LinkModel::Never();
  } else if (name == "bernoulli" || name == "loss") {
    if (!has_value) BadComm(text, "`" + std::string(name) + "` needs its probability");
    const double p = CommParameter(text, value, 0.0, 1.0);
    setting.link = name == "bernoulli" ? LinkModel::Bernoulli(p) : LinkModel::GeometricLoss(p);
  } else if (name == "los") {
    const double range =
        has_value ? CommParameter(text, value, 0.0, 2.0 * limits::kCoordinate) : default_range;
    setting.link = LinkModel::LineOfSight(range);
  } else {
    BadComm(text, "unknown setting");
  }
  return setting;
}

CommSetting WorldComm(const WorldSpec& world) {
  if (!world.continuous) return ParseComm("full");
  const CommunicationSpec& c = world.continuous->communication;
  char text[64];
  switch (c.model) {
    case CommunicationSetting::kFull:
      return ParseComm("full");
    case CommunicationSetting::kNone:
      return ParseComm("none");
    case CommunicationSetting::kBernoulli:
      std::snprintf(text, sizeof text, "bernoulli:%.17g", c.q);
      break;
    case CommunicationSetting::kLoss:
      std::snprintf(text, sizeof text, "loss:%.17g", c.p);
      break;
    case CommunicationSetting::kLineOfSight:
      std::snprintf(text, sizeof text, "los:%.17g", c.range);
      break;
  }
  return ParseComm(text);
}

WorldStatistics EvaluateWorld(const std::filesystem::path& path, const EvaluationRequest& request) {
  CheckRequest(request);  // before the world is read; the overload checks again, cheaply
  return EvaluateWorld(LoadWorld(path), request);
}

WorldStatistics EvaluateWorld(const WorldSpec& world, const EvaluationRequest& request) {
  CheckRequest(request);
  const double range = world.continuous ? world.continuous->communication.range : 10.0;
  WorldStatistics stats;
  stats.world = world.name;
  stats.policy = request.policy;
  stats.comm = request.comm.empty() ? WorldComm(world) : ParseComm(request.comm, range);
  stats.episodes = request.episodes;
  stats.first_episode = request.first_episode;
  stats.seed = request.seed.value_or(world.evaluation.seed);
  stats.max_epochs = request.max_epochs.value_or(world.evaluation.max_steps);

  GridAbstractionOptions options;
  options.threads = request.threads;
  options.calibration_cache = request.calibration_cache;
  options.progress = request.progress;
  stats.planning = std::make_shared<const GridAbstraction>(BuildGridAbstraction(world, options));
  stats.dynamics = stats.planning;
  if (request.calibrate) {
    const ContinuousSpec& physics = stats.planning->physics;
    options.calibrate = CalibrationOptions{.trials = *request.calibrate, .seed = physics.seed};
    stats.dynamics = std::make_shared<const GridAbstraction>(BuildGridAbstraction(world, options));
  }
  const GridAbstraction& problem = *stats.planning;
  stats.joint_policy = ObtainPolicy(world, problem, request.policy, request.threads);
  const BelievedEnd believed_end = ToBelievedEnd(world.evaluation.believed_end);

  std::function<void(long long)> progress;
  if (request.progress) {
    progress = [&](long long done) { request.progress("physics episodes", done, stats.episodes); };
  }
  if (stats.first_episode == 0) {
    spdlog::info("physics: {} episodes, comm {}", stats.episodes, stats.comm.text);
  } else {
    spdlog::info("physics: episodes {} to {}, comm {}", stats.first_episode,
                 stats.first_episode + stats.episodes - 1, stats.comm.text);
  }
  const ClosedLoop loop(problem.physics.physics, problem.cells, problem.map, problem.game,
                        problem.analysis, stats.joint_policy, PhysicsGridSlip(problem.physics));
  stats.physics_episodes = loop.RunEpisodes(stats.comm.link,
                                            {.episodes = stats.episodes,
                                             .first_episode = stats.first_episode,
                                             .max_epochs = stats.max_epochs,
                                             .epoch_duration = problem.physics.epoch,
                                             .seed = stats.seed,
                                             .threads = request.threads,
                                             .believed_end = believed_end},
                                            progress);
  stats.physics = Summarize(stats.physics_episodes);

  spdlog::info("grid: {} episodes", stats.episodes);
  const PhysicsWorld terrain(TerrainOnly(problem.physics.physics));
  const MarkovGame* dynamics = request.calibrate ? &stats.dynamics->game : nullptr;
  const PolicyExecutor executor(problem.game, problem.analysis, stats.joint_policy, dynamics);
  stats.grid = executor.Estimate(GridComm(stats.comm.link, problem, terrain),
                                 {.episodes = stats.episodes,
                                  .first_episode = stats.first_episode,
                                  .max_steps = stats.max_epochs,
                                  .seed = stats.seed,
                                  .threads = request.threads,
                                  .believed_end = believed_end,
                                  .swaps_collide = true});
  return stats;
}

WorldStatistics Combine(std::vector<WorldStatistics> parts) {
  if (parts.empty()) throw std::invalid_argument("Combine: no parts");
  WorldStatistics whole = std::move(parts.front());
  std::vector<SuccessEstimate> grid{whole.grid};
  for (std::size_t k = 1; k < parts.size(); ++k) {
    WorldStatistics& part = parts[k];
    if (part.world != whole.world || part.policy != whole.policy ||
        part.comm.text != whole.comm.text || part.seed != whole.seed ||
        part.max_epochs != whole.max_epochs) {
      throw std::invalid_argument("Combine: part " + std::to_string(k) +
                                  " is of another evaluation (world, policy, comm, seed or "
                                  "max_epochs differ)");
    }
    if (part.first_episode != whole.first_episode + whole.episodes) {
      throw std::invalid_argument("Combine: part " + std::to_string(k) + " starts at episode " +
                                  std::to_string(part.first_episode) + ", not " +
                                  std::to_string(whole.first_episode + whole.episodes));
    }
    whole.episodes += part.episodes;
    whole.physics_episodes.insert(whole.physics_episodes.end(), part.physics_episodes.begin(),
                                  part.physics_episodes.end());
    grid.push_back(part.grid);
  }
  whole.physics = Summarize(whole.physics_episodes);
  whole.grid = Merge(grid);
  return whole;
}

}  // namespace hush
