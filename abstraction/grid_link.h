// A communication setting (sim/link_model.h) on the grid game: the model the
// grid executor (planning/execution.h) draws its links from, so that a link
// means on the grid what it means in the physics closed loop.
#pragma once

#include "abstraction/grid_abstraction.h"
#include "planning/execution.h"
#include "sim/link_model.h"

namespace hush {

// The grid's model of `link`: full, never, Bernoulli(q) and geometric loss
// as themselves; line of sight as a history-dependent availability (Lemma 3),
// up when every pair of agents' cell centres is within link.range with no
// mountain of problem.physics on the segment between them. `problem` must
// outlive the model. Throws std::invalid_argument for a model that
// CheckLinkModel refuses.
CommunicationModel GridCommunication(const LinkModel& link, const GridAbstraction& problem);

}  // namespace hush
