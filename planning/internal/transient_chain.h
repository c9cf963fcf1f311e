// P_pi restricted to the transient joint states: the one place that assembles
// the chain a policy induces (occupancy measures, Newton steps of soft VI).
#pragma once

#include "planning/internal/linear_solve.h"
#include "planning/occupancy.h"

namespace hush::internal {

SparseRowMatrix TransientChain(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const PolicyRowFn& policy, int threads);

}  // namespace hush::internal
