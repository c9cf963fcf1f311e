#include "abstraction/physics_warnings.h"

#include <cstdio>

#include "abstraction/physics_slip.h"

namespace hush {
namespace {

// Where a world sets its collision rule, for the fixes.
constexpr const char* kRuleSetting =
    "the world's collision rule (`collision:` in its `grid:` section, or in `abstraction:` "
    "for a continuous world)";

// "none (21 of 300, 7.0%)"
std::string SwapFigure(const LinkFigures& f) {
  char text[256];
  std::snprintf(text, sizeof text, "%s (%lld of %lld, %.1f%%)", f.link.c_str(),
                f.physics.swap_contacts, f.physics.episodes,
                100.0 * static_cast<double>(f.physics.swap_contacts) /
                    static_cast<double>(f.physics.episodes));
  return text;
}

// "none (physics 0.777 [0.726, 0.820], grid 0.891 [0.885, 0.897])"
std::string SuccessFigures(const LinkFigures& f) {
  char text[256];
  std::snprintf(text, sizeof text, "%s (physics %.3f [%.3f, %.3f], grid %.3f [%.3f, %.3f])",
                f.link.c_str(), f.physics.rate, f.physics.ci_low, f.physics.ci_high, f.grid.rate,
                f.grid.ci_low, f.grid.ci_high);
  return text;
}

// The links of `links` that `holds`, each as `figure` gives it, joined by ", ".
template <typename Holds, typename Figure>
std::string Concerned(const std::vector<LinkFigures>& links, Holds holds, Figure figure) {
  std::string list;
  for (const LinkFigures& f : links) {
    if (!holds(f)) continue;
    list += (list.empty() ? "" : ", ") + figure(f);
  }
  return list;
}

std::string SwapWarning(std::string_view policy, const std::string& links) {
  return std::string(policy) +
         ": the robots touched while swapping cells in more than 1% of the physics episodes "
         "with link " +
         links + ": the grid game lets two robots pass through each other. Plan against it with " +
         kRuleSetting + " set to `same_cell_or_swap`.";
}

// What most of the physics' failed episodes on `links` ended in, as the
// sentence that says so and what it points to; empty when no single kind of
// failure is most of them or contact is (the collision rule's sentence then).
std::string DominantFailure(const std::vector<LinkFigures>& links) {
  long long water = 0, stuck = 0, timeout = 0, failed = 0;
  for (const LinkFigures& f : links) {
    if (!PhysicsBelowGrid(f.physics, f.grid)) continue;
    water += f.physics.water;
    stuck += f.physics.stuck;
    timeout += f.physics.timeout;
    failed += f.physics.episodes - f.physics.successes;
  }
  char text[640];
  if (failed > 0 && 2 * water > failed) {
    std::snprintf(text, sizeof text,
                  "Most failed physics episodes end in water (%lld of %lld): the robots drive "
                  "into water the grid does not see. A cell counts as free while its terrain "
                  "covers less of it than the abstraction's coverage_threshold, yet that "
                  "terrain can lie on the path between cell centres: lower coverage_threshold "
                  "(`hush abstract WORLD --coverage` shows each cell's fractions) or move the "
                  "water off the paths. ",
                  water, failed);
    return text;
  }
  if (failed > 0 && 2 * (stuck + timeout) > failed) {
    std::snprintf(text, sizeof text,
                  "Most failed physics episodes end stuck or out of time (%lld of %lld): the "
                  "robots cannot follow the grid's moves in time (narrow passages for their "
                  "size, speed limits, blocking each other). ",
                  stuck + timeout, failed);
    return text;
  }
  return "";
}

std::string BelowGridWarning(std::string_view policy, const std::string& links,
                             const std::string& dominant, bool planned_with_swaps) {
  const std::string head =
      std::string(policy) +
      ": the physics succeeds less than the grid beyond both 95% intervals with link " + links +
      ": the grid game does not describe the physics. " + dominant;
  if (planned_with_swaps) {
    return head + (dominant.empty() ? "Likely causes" : "Other causes") +
           ": near misses between robots in neighbouring cells, slip that differs "
           "from the physics' disturbances, or a calibration that does not match. Measure the "
           "grid's transitions in the physics with `hush evaluate WORLD --calibrate K`, or set " +
           kRuleSetting +
           " to `no_swap` for a margin between the robots where the map leaves room for one "
           "(a map whose robots cannot reach their goals under it is refused).";
  }
  return head + (dominant.empty() ? "Likely causes" : "Other causes") +
         ": the collision rule (swaps, near misses), slip that differs from the "
         "physics' disturbances, or a calibration that does not match. Measure the grid's "
         "transitions in the physics with `hush evaluate WORLD --calibrate K`, or set " +
         kRuleSetting + " to `same_cell_or_swap`.";
}

}  // namespace

bool TooManySwapContacts(const ClosedLoopStatistics& physics) {
  return physics.episodes > 0 &&
         static_cast<double>(physics.swap_contacts) >
             kSwapContactWarningFraction * static_cast<double>(physics.episodes);
}

bool PhysicsBelowGrid(const ClosedLoopStatistics& physics, const SuccessEstimate& grid) {
  return physics.episodes > 0 && grid.episodes > 0 && grid.ci_low > physics.ci_high;
}

std::vector<std::string> PolicyWarnings(std::string_view policy,
                                        const std::vector<LinkFigures>& links,
                                        bool planned_with_swaps) {
  std::vector<std::string> warnings;
  const std::string swaps = Concerned(
      links, [](const LinkFigures& f) { return TooManySwapContacts(f.physics); }, SwapFigure);
  if (!swaps.empty() && !planned_with_swaps) warnings.push_back(SwapWarning(policy, swaps));
  const std::string below = Concerned(
      links, [](const LinkFigures& f) { return PhysicsBelowGrid(f.physics, f.grid); },
      SuccessFigures);
  if (!below.empty()) {
    warnings.push_back(BelowGridWarning(policy, below, DominantFailure(links), planned_with_swaps));
  }
  return warnings;
}

std::optional<std::string> NoiseFreePhysicsWarning(const GridAbstraction& problem) {
  if (!(problem.slip > 0.0) || !PhysicsIsNoiseFree(problem.physics)) return std::nullopt;
  char text[768];
  std::snprintf(text, sizeof text,
                "the physics has no disturbances while the grid plans with slip %.3g: every "
                "physics episode of a policy and link is deterministic (the robots never slip), "
                "so physics and grid figures measure different worlds. Remove the "
                "`slip_probability` of the world's `physics: disturbances:` (the physics then "
                "slips as the grid says), or set the abstraction's `slip: 0`.",
                problem.slip);
  return text;
}

}  // namespace hush
