// The warnings of a physics evaluation beside its grid game: where the two
// disagree beyond chance, or a setting makes them differ. `hush run` and
// `hush evaluate` both give them (log, summary.md, report.json; the run also
// at the top of index.html); each names what was seen, its likely causes and
// the fix it suggests, in plain words for the user, once per policy however
// many links it concerns.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "planning/execution.h"

namespace hush {

// Swap contacts above this fraction of a figure's physics episodes warn.
inline constexpr double kSwapContactWarningFraction = 0.01;

// Whether contact failures during a grid swap (ClosedLoopStatistics::
// swap_contacts) are more than kSwapContactWarningFraction of the episodes:
// the grid's collision rule lets robots pass through each other.
bool TooManySwapContacts(const ClosedLoopStatistics& physics);

// Whether the physics success is below the grid's beyond both Wilson 95%
// intervals: the grid interval's low end above the physics interval's high end.
bool PhysicsBelowGrid(const ClosedLoopStatistics& physics, const SuccessEstimate& grid);

// One link of a policy's evaluation, both sides.
struct LinkFigures {
  std::string link;  // as the user knows it: "none", "q = 0.5", "bernoulli:0.5"
  ClosedLoopStatistics physics;
  SuccessEstimate grid;
};

// The warnings of one policy (named as the user knows it: "pi_base",
// "policy baseline") over its links, at most one per kind, each listing the
// links it concerns with their figures, in this order:
//  - TooManySwapContacts, for a policy planned on a game whose swaps do not
//    collide (MarkovGame::swaps_collide false): suggests the collision rule
//    `same_cell_or_swap`. Under that rule the planner already counts swaps
//    as collisions, so they are no warning of their own;
//  - PhysicsBelowGrid: names the likely causes (the collision rule, where it
//    does not count swaps; slip; calibration) and the fixes.
std::vector<std::string> PolicyWarnings(std::string_view policy,
                                        const std::vector<LinkFigures>& links,
                                        bool planned_with_swaps);

// When the grid plans with a given slip > 0 while the physics has no
// disturbance at all (no velocity noise, target slip or push): the physics is
// deterministic beside a grid that slips; suggests a disturbance or slip 0.
// A grid world's physics has its grid's slip as a disturbance, so only
// continuous worlds can warn; a calibrated slip never does.
std::optional<std::string> NoiseFreePhysicsWarning(const GridAbstraction& problem);

}  // namespace hush
