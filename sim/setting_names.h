// Settings that are names (`collision: same_cell`, `--baseline lp`): name
// tables and their lookups, and the world file's named settings as enums with
// their tables, shared by the world-file parser, the YAML reader
// (sim/yaml_document.h), the sweep files and the command line. The enums
// mirror planning's options (abstraction/world_settings.h translates them), so
// that sim/ stays below planning/.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hush {

// One entry of a name table.
template <typename Enum>
struct SettingName {
  std::string_view name;
  Enum value;
};
// The value named `text` in `names`, or nothing.
template <typename Enum, std::size_t N>
std::optional<Enum> FindSetting(const std::array<SettingName<Enum>, N>& names,
                                std::string_view text) {
  for (const auto& entry : names) {
    if (entry.name == text) return entry.value;
  }
  return std::nullopt;
}
// The name of `value` in `names`.
template <typename Enum, std::size_t N>
std::string_view SettingNameOf(const std::array<SettingName<Enum>, N>& names, Enum value) {
  for (const auto& entry : names) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}
// The names of `names`, e.g. for a command-line check.
template <typename Enum, std::size_t N>
std::vector<std::string> SettingNames(const std::array<SettingName<Enum>, N>& names) {
  std::vector<std::string> out;
  for (const auto& entry : names) out.emplace_back(entry.name);
  return out;
}

// Settings that are names in a world file, parsed once into enums. Each has
// one name table, used by the parser and the command line alike.
enum class CollisionSetting { kSameCell, kSameCellOrSwap, kAdjacent };
enum class BaselineSetting { kGreedy, kLp };
enum class SolverSetting { kFast, kIpopt };
enum class BelievedEndSetting { kUniform, kStay, kResample };

inline constexpr std::array<SettingName<CollisionSetting>, 3> kCollisionNames{
    {{"same_cell", CollisionSetting::kSameCell},
     {"same_cell_or_swap", CollisionSetting::kSameCellOrSwap},
     {"adjacent", CollisionSetting::kAdjacent}}};
inline constexpr std::array<SettingName<BaselineSetting>, 2> kBaselineNames{
    {{"greedy", BaselineSetting::kGreedy}, {"lp", BaselineSetting::kLp}}};
inline constexpr std::array<SettingName<SolverSetting>, 2> kSolverNames{
    {{"fast", SolverSetting::kFast}, {"ipopt", SolverSetting::kIpopt}}};
inline constexpr std::array<SettingName<BelievedEndSetting>, 3> kBelievedEndNames{
    {{"uniform", BelievedEndSetting::kUniform},
     {"stay", BelievedEndSetting::kStay},
     {"resample", BelievedEndSetting::kResample}}};

// Continuous worlds: the collision rule of the abstraction (same cell; same
// cell or two robots exchanging cells in one step; 4-adjacent cells; centres
// closer than the sum of the radii plus physics.min_separation; or that and
// 4-adjacent cells: no swaps; see planning/gridworld.h).
enum class AbstractionCollisionSetting {
  kSameCell,
  kSameCellOrSwap,
  kAdjacent,
  kCentreDistance,
  kNoSwap
};
inline constexpr std::array<SettingName<AbstractionCollisionSetting>, 5> kAbstractionCollisionNames{
    {{"same_cell", AbstractionCollisionSetting::kSameCell},
     {"same_cell_or_swap", AbstractionCollisionSetting::kSameCellOrSwap},
     {"adjacent", AbstractionCollisionSetting::kAdjacent},
     {"centre_distance", AbstractionCollisionSetting::kCentreDistance},
     {"no_swap", AbstractionCollisionSetting::kNoSwap}}};

}  // namespace hush
