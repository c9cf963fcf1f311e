// Export of the Markov chain a policy induces, in PRISM's explicit format, so
// that PRISM or Storm (`storm --explicit chain.tra chain.lab`) can check the
// reach-avoid value: P=? [ !"avoid" U "target" ].
#pragma once

#include <filesystem>

#include "planning/markov_game.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"

namespace hush {

// .tra: first line `<states> <transitions>`, then `source target probability`
// rows over all public joint indices; T u D', unreachable states and states
// without a policy row on unreachable ground are self loops. .lab: the label
// declaration `0="init" 1="deadlock" 2="target" 3="avoid"`, then
// `state: labels` rows. Transient states without a row act uniformly. A game
// whose swaps collide has one state more, numbered after the joint states:
// the collision sink (label avoid) that every swapping step enters.
void WritePrismChain(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                     const Policy& policy, const std::filesystem::path& tra,
                     const std::filesystem::path& lab);

}  // namespace hush
