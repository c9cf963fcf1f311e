// The communication setting: one typed value from where it is written (a
// world file's `communication:` section, `--comm`, a sweep file's `comm`) to
// the kernels that use it (the grid executor and the physics closed loop),
// parsed once where it is read. The spellings, the same in every place:
//
//   full          the link is always up
//   none          never up (imaginary play from the start, Algorithm 1)
//   bernoulli:Q   down with probability Q at each decision epoch (the paper's
//                 q; Algorithm 2), Q in [0, 1]
//   loss:P        lost for good with probability P per epoch (geometric)
//   los[:RANGE]   line of sight: up for a pair within RANGE m (> 0; default
//                 the caller's, else kDefaultLineOfSightRange) with no
//                 mountain on the segment between the robots' centres;
//                 `line_of_sight` is a synonym of `los`
//
// How a model becomes a channel: abstraction/link_model.h (physics) and
// abstraction/grid_link.h (grid).
#pragma once

#include <string>
#include <string_view>

namespace hush {

inline constexpr double kDefaultLineOfSightRange = 10.0;  // m, the one default range
inline constexpr double kMaxLineOfSightRange = 2e5;       // m, twice the largest coordinate

struct LinkModel {
  enum class Kind { kPerfect, kNever, kBernoulli, kGeometricLoss, kLineOfSight };
  Kind kind = Kind::kPerfect;
  // kBernoulli: q, the probability that the link is DOWN at an epoch (one
  // draw per epoch for the whole team); kGeometricLoss: p, the probability
  // per epoch of losing the link for good. 0 for the other kinds.
  double probability = 0.0;
  double range = kDefaultLineOfSightRange;  // m, kLineOfSight: largest centre distance of a link

  static LinkModel Perfect() { return {}; }
  static LinkModel Never() { return {Kind::kNever}; }
  static LinkModel Bernoulli(double q) { return {Kind::kBernoulli, q}; }
  static LinkModel GeometricLoss(double p) { return {Kind::kGeometricLoss, p}; }
  static LinkModel LineOfSight(double range) { return {Kind::kLineOfSight, 0.0, range}; }

  bool operator==(const LinkModel&) const = default;
};

// The model a spelling names; `los` without a range takes `default_range`.
// Throws std::invalid_argument whose message quotes the text and says what is
// wrong (unknown name, a missing or unexpected parameter, a probability
// outside [0, 1], a range that is not a finite number above 0 m) and lists
// the spellings.
LinkModel ParseLinkModel(std::string_view text, double default_range = kDefaultLineOfSightRange);

// The spelling of a model that ParseLinkModel reads back to the same model:
// full, none, bernoulli:Q, loss:P, los:RANGE (numbers in %.17g). Used in keys
// and tables.
std::string LinkSpelling(const LinkModel& model);

// The model for people: full, none, "bernoulli q = 0.5", "loss p = 0.1",
// "los 10 m" (numbers in %g).
std::string LinkDescription(const LinkModel& model);

// The model's name without its parameter: full, none, bernoulli, loss, los
// (e.g. for file names).
std::string_view LinkKindName(LinkModel::Kind kind);

// The simplest model that draws the same links: bernoulli:0 and loss:0 are
// full, bernoulli:1 and loss:1 none; the others are themselves.
LinkModel Simplest(const LinkModel& model);

// Throws std::invalid_argument, naming the field, for a probability outside
// [0, 1] or a range that is not a finite number above 0 m (within
// kMaxLineOfSightRange).
void CheckLinkModel(const LinkModel& model);

}  // namespace hush
