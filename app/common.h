// Pieces the hush commands share: options from a world file.
#pragma once

#include "planning/ccp.h"
#include "planning/execution.h"
#include "sim/world_spec.h"

namespace hush {

// CCP options from the world's synthesis section.
CcpOptions CcpOptionsFromWorld(const WorldSpec& world, int threads);

// Rollout options from the world's evaluation section.
RolloutOptions RolloutOptionsFromWorld(const WorldSpec& world, int threads,
                                       BelievedEnd believed_end);

}  // namespace hush
