#include "study/evaluate.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <mutex>
#include <type_traits>

#include "abstraction/calibration_cache.h"
#include "planning/policy.h"
#include "study/output_directory.h"
#include "study/report.h"

namespace hush {
namespace {

std::string FractionText(const Fraction& f) {
  char text[96];
  std::snprintf(text, sizeof text, "%.4f [%.4f, %.4f]", f.value, f.low, f.high);
  return text;
}

Json FractionJson(const Fraction& f) {
  return {
      {"rate", f.value}, {"ci95", {f.low, f.high}}, {"count", f.count}, {"episodes", f.episodes}};
}

std::string NumberText(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

// A mean over the successful episodes, "-" when none succeeded.
std::string SuccessMean(double mean, long long successes) {
  return successes > 0 ? NumberText("%.2f", mean) : "-";
}

// The same for report.json: null when none succeeded.
Json SuccessMeanJson(double mean, long long successes) {
  return successes > 0 ? Json(mean) : Json(nullptr);
}

// The figures as rows of (label, physics, grid); "-" where a side has none.
// Physics steps are decision epochs; times and steps are means over the
// successful episodes of each side.
std::vector<std::array<std::string, 3>> FigureRows(const WorldStatistics& s) {
  auto both = [&](const char* label, const char* physics, const char* grid) {
    return std::array<std::string, 3>{label, FractionText(FigureOf(s, physics)),
                                      grid ? FractionText(FigureOf(s, grid)) : "-"};
  };
  const ClosedLoopStatistics& p = s.physics;
  return {
      both("success", "success", "success.grid"),
      both("collision (robots touched)", "collision_rate", "collision_rate.grid"),
      both("separation below minimum", "separation_rate", nullptr),
      both("water", "water_rate", "water_rate.grid"),
      both("stuck", "stuck_rate", nullptr),
      both("timeout", "timeout_rate", "timeout_rate.grid"),
      both("contact during a swap", "swap_rate", "swap_rate.grid"),
      {"contacts per episode", NumberText("%.4f", p.contacts_per_episode), "-"},
      {"separations per episode", NumberText("%.4f", p.separations_per_episode), "-"},
      {"closest gap, median (m)", NumberText("%.3f", p.closest_gap.median), "-"},
      {"closest gap, 5% quantile (m)", NumberText("%.3f", p.closest_gap.q05), "-"},
      {"closest gap, minimum (m)", NumberText("%.3f", p.closest_gap.min), "-"},
      {"time to goal (s)", SuccessMean(p.mean_time_to_goal, p.successes), "-"},
      {"steps to goal (successful episodes)", SuccessMean(p.mean_epochs_to_goal, p.successes),
       SuccessMean(s.grid.mean_steps_to_goal, s.grid.successes)},
  };
}

std::string Title(const WorldStatistics& s) {
  char text[512];
  std::snprintf(text, sizeof text, "%s: policy %s, comm %s, %lld episodes, seed %llu",
                s.world.c_str(), s.policy.c_str(), s.comm.text.c_str(), s.episodes,
                static_cast<unsigned long long>(s.seed));
  return text;
}

}  // namespace

std::string EvaluationTable(const WorldStatistics& s) {
  std::string text = Title(s) + "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-36s %-26s %s\n", "", "physics", "grid");
  text += line;
  for (const auto& row : FigureRows(s)) {
    std::snprintf(line, sizeof line, "%-36s %-26s %s\n", row[0].c_str(), row[1].c_str(),
                  row[2].c_str());
    text += line;
  }
  return text;
}

std::string EvaluationSummary(const WorldStatistics& s,
                              const std::vector<ExpectationResult>& checks) {
  std::string text =
      "# hush evaluate " + Title(s) + "\n\n| figure | physics | grid |\n|---|---|---|\n";
  for (const auto& row : FigureRows(s))
    text += "| " + row[0] + " | " + row[1] + " | " + row[2] + " |\n";
  text += "\nRates are fractions of the episodes with Wilson 95% intervals.\n";
  const std::vector<std::string> warnings = EvaluationWarnings(s);
  if (!warnings.empty()) {
    text += "\n## Warnings\n\n";
    for (const std::string& w : warnings) text += "- **Warning:** " + w + "\n";
  }
  if (!checks.empty()) {
    text += "\n## Expectations\n\n";
    for (const ExpectationResult& c : checks) text += "- " + Describe(c) + "\n";
  }
  return text;
}

namespace {

Json ExpectationsJson(const std::vector<ExpectationResult>& checks) {
  Json rows = Json::array();
  for (const ExpectationResult& c : checks) {
    rows.push_back({{"text", c.expectation.text},
                    {"metric", c.expectation.metric},
                    {"threshold", c.expectation.threshold},
                    {"figure", FractionJson(c.figure)},
                    {"holds", c.holds}});
  }
  return rows;
}

}  // namespace

Json EvaluationReport(const WorldSpec& world, const WorldStatistics& s,
                      const EvaluationRequest& request,
                      const std::vector<ExpectationResult>& checks) {
  const ClosedLoopStatistics& p = s.physics;
  Json json;
  json["hush_version"] = VersionText();
  json["command"] = "evaluate";
  json["world"] = {{"name", world.name}, {"file", world.source.string()}};
  json["request"] = {
      {"policy", s.policy},
      {"comm", s.comm.text},
      {"episodes", s.episodes},
      {"seed", s.seed},
      {"max_epochs", s.max_epochs},
      {"calibrate", request.calibrate ? Json(*request.calibrate) : Json(nullptr)},
      {"believed_end", SettingNameOf(kBelievedEndNames, world.evaluation.believed_end)}};
  json["success"] = {{"physics", FractionJson(FigureOf(s, "success"))},
                     {"grid", FractionJson(FigureOf(s, "success.grid"))}};
  json["failures"] = {{"physics",
                       {{"contact", p.contact},
                        {"separation", p.separation},
                        {"water", p.water},
                        {"stuck", p.stuck},
                        {"timeout", p.timeout},
                        {"swap_contacts", p.swap_contacts}}},
                      {"grid",
                       {{"collision", s.grid.collisions},
                        {"swap", s.grid.swaps},
                        {"water", s.grid.water},
                        {"timeout", s.grid.timeouts}}}};
  json["per_episode"] = {{"contacts", p.contacts_per_episode},
                         {"separations", p.separations_per_episode}};
  const Distribution& g = p.closest_gap;
  json["closest_gap_m"] = {{"mean", g.mean},     {"min", g.min}, {"q05", g.q05}, {"q25", g.q25},
                           {"median", g.median}, {"q75", g.q75}, {"q95", g.q95}, {"max", g.max}};
  json["to_goal"] = {
      {"physics",
       {{"seconds", SuccessMeanJson(p.mean_time_to_goal, p.successes)},
        {"epochs", SuccessMeanJson(p.mean_epochs_to_goal, p.successes)}}},
      {"grid", {{"steps", SuccessMeanJson(s.grid.mean_steps_to_goal, s.grid.successes)}}}};
  json["warnings"] = EvaluationWarnings(s);
  json["expectations"] = ExpectationsJson(checks);
  json["abstraction"] = AbstractionJson(*s.planning);
  if (s.dynamics != s.planning) json["abstraction_calibrated"] = AbstractionJson(*s.dynamics);
  return json;
}

namespace {

constexpr int kStartTag = 8;  // rank 0's go (or stop) once --out is good
constexpr int kPartTag = 9;   // a rank's episodes, to rank 0

static_assert(std::is_trivially_copyable_v<ClosedLoopEpisode>);
static_assert(std::is_trivially_copyable_v<SuccessEstimate>);

// A rank's share of the episodes as bytes: its range, its grid estimate and
// its physics episodes (the same binary on every rank reads them).
std::string EncodePart(const WorldStatistics& part) {
  std::string bytes(2 * sizeof(long long) + sizeof(SuccessEstimate) +
                        part.physics_episodes.size() * sizeof(ClosedLoopEpisode),
                    '\0');
  char* at = bytes.data();
  const long long range[2] = {part.first_episode, part.episodes};
  std::memcpy(at, range, sizeof range);
  std::memcpy(at + sizeof range, &part.grid, sizeof part.grid);
  std::memcpy(at + sizeof range + sizeof part.grid, part.physics_episodes.data(),
              part.physics_episodes.size() * sizeof(ClosedLoopEpisode));
  return bytes;
}

// `like` (rank 0's part: the same world, policy and games) with the range,
// grid estimate and episodes of `bytes`.
WorldStatistics DecodePart(const WorldStatistics& like, const std::string& bytes) {
  long long range[2];
  const std::size_t head = sizeof range + sizeof(SuccessEstimate);
  if (bytes.size() < head || (bytes.size() - head) % sizeof(ClosedLoopEpisode) != 0) {
    throw std::runtime_error("a rank sent a malformed share of the episodes");
  }
  WorldStatistics part = like;
  std::memcpy(range, bytes.data(), sizeof range);
  part.first_episode = range[0];
  part.episodes = range[1];
  std::memcpy(&part.grid, bytes.data() + sizeof range, sizeof part.grid);
  part.physics_episodes.resize((bytes.size() - head) / sizeof(ClosedLoopEpisode));
  std::memcpy(part.physics_episodes.data(), bytes.data() + head, bytes.size() - head);
  return part;
}

// The evaluation with its episodes split over the ranks in consecutive
// ranges, joined on rank 0 (Combine: the figures of one process). Ranks
// beyond the episode count have no share. Elsewhere than rank 0 the result
// is the rank's own share.
WorldStatistics EvaluateOverRanks(const WorldSpec& world, const EvaluationRequest& request,
                                  Cluster& cluster) {
  const long long n = request.episodes;
  const long long ranks = std::min<long long>(cluster.size(), n);
  const long long r = cluster.rank();
  if (r >= ranks) return {};
  if (r == 0) spdlog::info("the episodes split over {} ranks (rank 0 runs the first share)", ranks);
  EvaluationRequest share = request;
  share.first_episode = request.first_episode + n * r / ranks;
  share.episodes = n * (r + 1) / ranks - n * r / ranks;
  WorldStatistics mine = EvaluateWorld(world, share);
  if (r != 0) {
    cluster.Send(0, kPartTag, EncodePart(mine));
    return mine;
  }
  std::vector<WorldStatistics> parts;
  for (long long k = 1; k < ranks; ++k) {
    parts.push_back(DecodePart(mine, Receive(cluster, kPartTag).bytes));
  }
  parts.push_back(std::move(mine));
  std::sort(parts.begin(), parts.end(), [](const WorldStatistics& a, const WorldStatistics& b) {
    return a.first_episode < b.first_episode;
  });
  return Combine(std::move(parts));
}

}  // namespace

EvaluateResult RunEvaluation(const WorldSpec& world, const EvaluateOptions& options,
                             Cluster* cluster) {
  // Everything that can be wrong with the input is checked before any work.
  std::vector<Expectation> expectations;
  for (const std::string& text : options.expectations)
    expectations.push_back(ParseExpectation(text));
  const bool root = cluster == nullptr || cluster->rank() == 0;
  std::optional<OutputDirectory> output;
  const auto open = [&] {
    if (options.out)
      output.emplace(*options.out,
                     OutputOptions{.command = "evaluate",
                                   .force = options.force,
                                   .wait = options.wait,
                                   .writes = {"report.json", "summary.md", "policy.csv"}});
  };
  if (!cluster) {
    open();
  } else if (!PrepareOnRoot(*cluster, kStartTag, open)) {
    EvaluateResult stopped;
    stopped.status = Status::kBadInput;  // rank 0 threw
    return stopped;
  }
  EvaluationRequest request = options.request;
  if (request.calibration_cache.empty()) {
    request.calibration_cache = DefaultCalibrationCache().value_or(std::filesystem::path());
  }
  WorldStatistics stats = cluster && cluster->size() > 1
                              ? EvaluateOverRanks(world, request, *cluster)
                              : EvaluateWorld(world, request);
  if (!root) return {};
  EvaluateResult result;
  for (const Expectation& e : expectations) result.checks.push_back(Check(e, stats));
  const bool all_hold = std::all_of(result.checks.begin(), result.checks.end(),
                                    [](const ExpectationResult& c) { return c.holds; });
  result.status = all_hold ? Status::kDone : Status::kExpectationFailed;
  if (output) {
    output->Write("report.json",
                  EvaluationReport(world, stats, request, result.checks).dump(2) + "\n");
    output->Write("summary.md", EvaluationSummary(stats, result.checks));
    WritePolicyCsv(stats.joint_policy, stats.planning->game, output->path() / "policy.csv");
    output->Commit();
    spdlog::info("wrote {}", options.out->string());
  }
  result.statistics = std::move(stats);
  return result;
}

}  // namespace hush
