#include "app/common.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace hush {

CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads) {
  CcpOptions ccp;
  ccp.reach_weight = world.synthesis.reach_weight;
  ccp.length_weight = world.synthesis.length_weight;
  ccp.correlation_weight = world.synthesis.correlation_weight;
  ccp.iterations = world.synthesis.iterations;
  ccp.max_length = world.synthesis.max_length;
  ccp.initial_guess.length_weight = world.synthesis.initial_length_weight;
  ccp.initial_guess.entropy_weight = world.synthesis.initial_entropy_weight;
  ccp.initial_guess.max_length = world.synthesis.initial_max_length;
  ccp.solver =
      world.synthesis.solver == "ipopt" ? SubproblemSolver::kIpopt : SubproblemSolver::kFast;
  ccp.soft.threads = threads;
  return ccp;
}

RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads,
                                       BelievedEnd believed_end) {
  RolloutOptions rollouts;
  rollouts.episodes = world.evaluation.episodes;
  rollouts.max_steps = world.evaluation.max_steps;
  rollouts.seed = world.evaluation.seed;
  rollouts.threads = threads;
  rollouts.believed_end = believed_end;
  return rollouts;
}

StagedDirectory::StagedDirectory(std::filesystem::path out) : out_(std::move(out)) {
  staging_ = out_.parent_path() /
             (out_.filename().string() + ".partial-" + std::to_string(::getpid()));
  std::filesystem::remove_all(staging_);
  std::filesystem::create_directories(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (!committed_) {
    std::error_code ignored;
    std::filesystem::remove_all(staging_, ignored);
  }
}

void StagedDirectory::Commit() {
  std::filesystem::remove_all(out_);
  std::filesystem::rename(staging_, out_);
  committed_ = true;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace hush
