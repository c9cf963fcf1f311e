// The planning options a world file's synthesis and evaluation sections ask
// for: the one place where WorldSpec settings become planning/ options.
#pragma once

#include "planning/ccp.h"
#include "planning/evaluation.h"
#include "planning/execution.h"
#include "planning/imaginary_play.h"
#include "planning/synthesis.h"
#include "sim/world_file.h"

namespace hush {

// The planning counterparts of the world file's named settings.
SubproblemSolver ToSubproblemSolver(SolverSetting solver);
BaselineMethod ToBaselineMethod(BaselineSetting baseline);
BelievedEnd ToBelievedEnd(BelievedEndSetting believed_end);

// CCP options from the world's synthesis section; threads: 0 for all cores.
CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads);

// The pi_MD request of the world's synthesis section: CCP options, single or
// multi-start, the random starts and their seed (synthesis.seed); no constraint.
MinDependencyRequest MinDependencyRequestFromWorld(const WorldSpec& world, int threads);

// Rollout options from the world's evaluation section (seed: evaluation.seed).
RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads);

// Evaluation options (q list, loss probability, rollouts) from the world.
EvaluationOptions EvaluationOptionsFromWorld(const WorldSpec& world, int threads);

// The world's own link: its communication section (grid worlds: full).
LinkModel WorldLink(const WorldSpec& world);

}  // namespace hush
