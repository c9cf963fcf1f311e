#include "sim/link_model.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "sim/setting_text.h"

namespace hush {
namespace {

[[noreturn]] void BadLink(std::string_view text, const std::string& why) {
  throw std::invalid_argument(Quoted(text) + ": " + why +
                              " (full, none, bernoulli:Q, loss:P, los or los:RANGE)");
}

// The number after "name:" of a spelling, in [min, max].
double LinkParameter(std::string_view text, std::string_view value, double min, double max) {
  std::string error;
  const std::optional<double> number = ParseReal(value, min, max, error);
  if (!number) BadLink(text, "the parameter " + error);
  return *number;
}

// A line-of-sight range: a finite number above 0 m.
double LinkRange(std::string_view text, std::string_view value) {
  std::string error;
  const std::optional<double> number =
      ParseReal(value, -kMaxLineOfSightRange, kMaxLineOfSightRange, error);
  if (number && !(*number > 0.0)) {
    BadLink(text, "the range must be above 0 m, not " + Quoted(value));
  }
  return LinkParameter(text, value, 0.0, kMaxLineOfSightRange);
}

std::string Number(const char* format, double value) {
  char text[40];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// The shortest text that reads back as `value` (0.3, not 0.29999999999999999).
std::string Exact(double value) {
  char text[40];
  const auto end = std::to_chars(text, text + sizeof text, value).ptr;
  return std::string(text, end);
}

}  // namespace

LinkModel ParseLinkModel(std::string_view text, double default_range) {
  const size_t colon = text.find(':');
  const std::string_view name = text.substr(0, colon);
  const bool has_value = colon != std::string_view::npos;
  const std::string_view value = has_value ? text.substr(colon + 1) : std::string_view{};
  if (name == "full" || name == "none") {
    if (has_value) BadLink(text, "`" + std::string(name) + "` takes no parameter");
    return name == "full" ? LinkModel::Perfect() : LinkModel::Never();
  }
  if (name == "bernoulli" || name == "loss") {
    if (!has_value) BadLink(text, "`" + std::string(name) + "` needs its probability");
    const double p = LinkParameter(text, value, 0.0, 1.0);
    return name == "bernoulli" ? LinkModel::Bernoulli(p) : LinkModel::GeometricLoss(p);
  }
  if (name == "los" || name == "line_of_sight") {
    return LinkModel::LineOfSight(has_value ? LinkRange(text, value) : default_range);
  }
  BadLink(text, "unknown setting");
}

std::string LinkSpelling(const LinkModel& model) {
  switch (model.kind) {
    case LinkModel::Kind::kPerfect:
      return "full";
    case LinkModel::Kind::kNever:
      return "none";
    case LinkModel::Kind::kBernoulli:
      return "bernoulli:" + Exact(model.probability);
    case LinkModel::Kind::kGeometricLoss:
      return "loss:" + Exact(model.probability);
    case LinkModel::Kind::kLineOfSight:
      return "los:" + Exact(model.range);
  }
  return "unknown";
}

std::string LinkDescription(const LinkModel& model) {
  switch (model.kind) {
    case LinkModel::Kind::kPerfect:
      return "full";
    case LinkModel::Kind::kNever:
      return "none";
    case LinkModel::Kind::kBernoulli:
      return "bernoulli q = " + Number("%g", model.probability);
    case LinkModel::Kind::kGeometricLoss:
      return "loss p = " + Number("%g", model.probability);
    case LinkModel::Kind::kLineOfSight:
      return "los " + Number("%g", model.range) + " m";
  }
  return "unknown";
}

std::string_view LinkKindName(LinkModel::Kind kind) {
  switch (kind) {
    case LinkModel::Kind::kPerfect:
      return "full";
    case LinkModel::Kind::kNever:
      return "none";
    case LinkModel::Kind::kBernoulli:
      return "bernoulli";
    case LinkModel::Kind::kGeometricLoss:
      return "loss";
    case LinkModel::Kind::kLineOfSight:
      return "los";
  }
  return "unknown";
}

LinkModel Simplest(const LinkModel& model) {
  const bool random =
      model.kind == LinkModel::Kind::kBernoulli || model.kind == LinkModel::Kind::kGeometricLoss;
  if (random && model.probability == 0.0) return LinkModel::Perfect();
  if (random && model.probability == 1.0) return LinkModel::Never();
  return model;
}

void CheckLinkModel(const LinkModel& model) {
  if (!(model.probability >= 0.0 && model.probability <= 1.0)) {
    throw std::invalid_argument("link model: probability must lie in [0, 1]");
  }
  if (!(model.range > 0.0 && model.range <= kMaxLineOfSightRange)) {
    throw std::invalid_argument("link model: range must be a finite number above 0 m");
  }
}

}  // namespace hush
