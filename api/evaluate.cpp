#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "abstraction/grid_link.h"
#include "abstraction/physics_warnings.h"
#include "abstraction/world_closed_loop.h"
#include "abstraction/world_settings.h"
#include "api/hush.h"
#include "api/policies.h"
#include "sim/limits.h"

namespace hush {
namespace {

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

}  // namespace

CommSetting ParseComm(std::string_view text, double default_range) {
  try {
    return {std::string(text), ParseLinkModel(text, default_range)};
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("--comm ") + error.what());
  }
}

CommSetting WorldComm(const WorldSpec& world) {
  const LinkModel link = WorldLink(world);
  return {LinkSpelling(link), link};
}

WorldStatistics EvaluateWorld(const std::filesystem::path& path, const EvaluationRequest& request) {
  CheckRequest(request);  // before the world is read; the overload checks again, cheaply
  return EvaluateWorld(LoadWorld(path), request);
}

namespace {

// The statistics' settings and games, before any episode.
WorldStatistics Prepare(const WorldSpec& world, const EvaluationRequest& request) {
  CheckRequest(request);
  WorldStatistics stats;
  stats.world = world.name;
  stats.policy = request.policy;
  stats.comm =
      request.comm.empty() ? WorldComm(world) : ParseComm(request.comm, WorldLink(world).range);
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
  return stats;
}

// stats.joint_policy's episodes in the physics, then on the grid.
void RunEpisodes(const WorldSpec& world, const EvaluationRequest& request, WorldStatistics& stats) {
  const GridAbstraction& problem = *stats.planning;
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
  ClosedLoopOptions loop_options = ClosedLoopOptionsFromWorld(world, problem);
  loop_options.episodes = stats.episodes;
  loop_options.first_episode = stats.first_episode;
  loop_options.max_epochs = stats.max_epochs;
  loop_options.seed = stats.seed;
  loop_options.threads = request.threads;
  stats.physics_episodes = MakeClosedLoop(problem, stats.joint_policy)
                               .RunEpisodes(stats.comm.link, loop_options, progress);
  stats.physics = Summarize(stats.physics_episodes);

  spdlog::info("grid: {} episodes", stats.episodes);
  const MarkovGame* dynamics = request.calibrate ? &stats.dynamics->game : nullptr;
  const PolicyExecutor executor(problem.game, problem.analysis, stats.joint_policy, dynamics);
  stats.grid = executor.Estimate(GridCommunication(stats.comm.link, problem),
                                 {.episodes = stats.episodes,
                                  .first_episode = stats.first_episode,
                                  .max_steps = stats.max_epochs,
                                  .seed = stats.seed,
                                  .threads = request.threads,
                                  .believed_end = loop_options.believed_end,
                                  .swaps_collide = true});
}

}  // namespace

WorldStatistics EvaluateWorld(const WorldSpec& world, const EvaluationRequest& request) {
  WorldStatistics stats = Prepare(world, request);
  ObtainedPolicy obtained = ObtainPolicy(world, *stats.planning, request.policy, request.threads);
  stats.joint_policy = std::move(obtained.policy);
  stats.synthesis_warnings = std::move(obtained.warnings);
  RunEpisodes(world, request, stats);
  return stats;
}

WorldStatistics EvaluateWorld(const WorldSpec& world, const EvaluationRequest& request,
                              const Policy& policy) {
  WorldStatistics stats = Prepare(world, request);
  const MarkovGame& game = stats.planning->game;
  if (policy.num_states() != game.num_joint_states() ||
      policy.num_actions() != game.num_joint_actions()) {
    throw std::invalid_argument("the policy has " + std::to_string(policy.num_states()) +
                                " joint states and " + std::to_string(policy.num_actions()) +
                                " joint actions, the world's game " +
                                std::to_string(game.num_joint_states()) + " and " +
                                std::to_string(game.num_joint_actions()));
  }
  stats.joint_policy = policy;
  RunEpisodes(world, request, stats);
  return stats;
}

std::vector<std::string> EvaluationWarnings(const WorldStatistics& s) {
  std::vector<std::string> warnings = s.synthesis_warnings;
  if (s.planning) {
    if (auto noise_free = NoiseFreePhysicsWarning(*s.planning)) warnings.push_back(*noise_free);
  }
  const bool planned_with_swaps = s.planning && s.planning->game.swaps_collide();
  for (std::string& w : PolicyWarnings("policy " + s.policy, {{s.comm.text, s.physics, s.grid}},
                                       planned_with_swaps)) {
    warnings.push_back(std::move(w));
  }
  return warnings;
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
