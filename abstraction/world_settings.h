// The planning options a world file's synthesis and evaluation sections ask
// for: the one place where WorldSpec settings become planning/ options.
#pragma once

#include "planning/ccp.h"
#include "planning/evaluation.h"
#include "planning/execution.h"
#include "planning/multistart.h"
#include "sim/world_spec.h"

namespace hush {

// CCP options from the world's synthesis section; threads: 0 for all cores.
CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads);

// Rollout options from the world's evaluation section.
RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads,
                                       BelievedEnd believed_end);

// Evaluation options (q list, loss probability, rollouts) from the world.
EvaluationOptions EvaluationOptionsFromWorld(const WorldSpec& world, int threads,
                                             BelievedEnd believed_end);

}  // namespace hush
