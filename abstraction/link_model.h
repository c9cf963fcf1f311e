// The communication models (sim/link_model.h) in the physics closed loop,
// all behind sim's CommChannel interface (sim/line_of_sight.h): the closed loop makes one
// channel per episode and asks it for every robot pair at every decision
// epoch. The team's link is up at an epoch when every pair's is (with one
// robot: always); that is what Algorithms 1 and 2 see.
#pragma once

#include <memory>

#include "base/random.h"
#include "sim/line_of_sight.h"
#include "sim/link_model.h"

namespace hush {

// The channel of one episode. Stochastic models draw from `team`, which must
// outlive the channel: kBernoulli once per epoch (when first asked at that
// epoch); kGeometricLoss once, here: the loss epoch t with P(t) = (1 - p)^t p,
// at most max_epochs (the draws of planning's geometric loss), every pair
// down from t on. kLineOfSight decides each pair by LineOfSightChannel.
std::unique_ptr<CommChannel> MakeEpisodeChannel(const LinkModel& model, int max_epochs,
                                                RandomStream& team);

}  // namespace hush
