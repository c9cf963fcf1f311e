#include "app/overrides.h"

#include <stdexcept>

namespace hush {
namespace {

template <typename Enum, std::size_t N>
void Override(const std::optional<std::string>& text, const char* flag,
              const std::array<SettingName<Enum>, N>& names, Enum& setting) {
  if (!text) return;
  const std::optional<Enum> value = FindSetting(names, *text);
  if (!value) throw std::invalid_argument(std::string(flag) + ": unknown value " + *text);
  setting = *value;
}

}  // namespace

void ApplyOverrides(const SettingOverrides& overrides, WorldSpec& world) {
  if (overrides.seed) world.evaluation.seed = *overrides.seed;
  if (overrides.synthesis_seed) world.synthesis.seed = *overrides.synthesis_seed;
  if (overrides.episodes) world.evaluation.episodes = *overrides.episodes;
  if (overrides.iterations) world.synthesis.iterations = *overrides.iterations;
  if (overrides.starts) world.synthesis.starts = *overrides.starts;
  if (overrides.single_start) world.synthesis.multistart = false;
  Override(overrides.solver, "--solver", kSolverNames, world.synthesis.solver);
  Override(overrides.baseline, "--baseline", kBaselineNames, world.synthesis.baseline);
  Override(overrides.believed_end, "--believed-end", kBelievedEndNames,
           world.evaluation.believed_end);
}

WorldSpec LoadWorldWith(const std::filesystem::path& path, const SettingOverrides& overrides) {
  WorldSpec world = LoadWorld(path);
  ApplyOverrides(overrides, world);
  return world;
}

}  // namespace hush
