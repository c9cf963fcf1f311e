// The communication models of the physics closed loop, all behind sim's
// CommChannel interface (sim/line_of_sight.h): the closed loop makes one
// channel per episode and asks it for every robot pair at every decision
// epoch. The team's link is up at an epoch when every pair's is (with one
// robot: always); that is what Algorithms 1 and 2 see.
#pragma once

#include <memory>

#include "base/random.h"
#include "sim/line_of_sight.h"

namespace hush {

struct LinkModel {
  enum class Kind { kPerfect, kNever, kBernoulli, kGeometricLoss, kLineOfSight };
  Kind kind = Kind::kPerfect;
  // kBernoulli: q, the probability that the link is DOWN at an epoch (one
  // draw per epoch for the whole team, as planning's Bernoulli model);
  // kGeometricLoss: p, the probability per epoch of losing the link for good.
  double probability = 0.0;
  double range = 10.0;  // m, kLineOfSight: largest centre distance of a link

  static LinkModel Perfect() { return {}; }
  static LinkModel Never() { return {Kind::kNever}; }
  static LinkModel Bernoulli(double q) { return {Kind::kBernoulli, q}; }
  static LinkModel GeometricLoss(double p) { return {Kind::kGeometricLoss, p}; }
  static LinkModel LineOfSight(double range) { return {Kind::kLineOfSight, 0.0, range}; }
};

const char* ToString(LinkModel::Kind kind);

// Throws std::invalid_argument, naming the field, for a probability outside
// [0, 1] or a negative or non-finite range.
void CheckLinkModel(const LinkModel& model);

// The channel of one episode. Stochastic models draw from `team`, which must
// outlive the channel: kBernoulli once per epoch (when first asked at that
// epoch); kGeometricLoss once, here: the loss epoch t with P(t) = (1 - p)^t p,
// at most max_epochs (the draws of planning's geometric loss), every pair
// down from t on. kLineOfSight decides each pair by LineOfSightChannel.
std::unique_ptr<CommChannel> MakeEpisodeChannel(const LinkModel& model, int max_epochs,
                                                RandomStream& team);

}  // namespace hush
