#include "app/evaluate.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <mutex>

#include "app/errors.h"
#include "app/output_directory.h"
#include "app/progress.h"
#include "app/report.h"
#include "planning/policy.h"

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

// The figures as rows of (label, physics, grid); "-" where a side has none.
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
      {"time to goal (s)", NumberText("%.2f", p.mean_time_to_goal), "-"},
      {"epochs (grid: steps) to goal", NumberText("%.2f", p.mean_epochs_to_goal),
       NumberText("%.2f", s.grid.mean_steps)},
  };
}

std::string Title(const WorldStatistics& s) {
  char text[512];
  std::snprintf(text, sizeof text, "%s: policy %s, comm %s, %lld episodes, seed %llu",
                s.world.c_str(), s.policy.c_str(), s.comm.text.c_str(), s.episodes,
                static_cast<unsigned long long>(s.seed));
  return text;
}

std::string TableText(const WorldStatistics& s) {
  std::string text = Title(s) + "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-30s %-26s %s\n", "", "physics", "grid");
  text += line;
  for (const auto& row : FigureRows(s)) {
    std::snprintf(line, sizeof line, "%-30s %-26s %s\n", row[0].c_str(), row[1].c_str(),
                  row[2].c_str());
    text += line;
  }
  return text;
}

std::string SummaryMarkdown(const WorldStatistics& s,
                            const std::vector<ExpectationResult>& checks) {
  std::string text =
      "# hush evaluate " + Title(s) + "\n\n| figure | physics | grid |\n|---|---|---|\n";
  for (const auto& row : FigureRows(s))
    text += "| " + row[0] + " | " + row[1] + " | " + row[2] + " |\n";
  text += "\nRates are fractions of the episodes with Wilson 95% intervals.\n";
  if (!checks.empty()) {
    text += "\n## Expectations\n\n";
    for (const ExpectationResult& c : checks) text += "- " + Describe(c) + "\n";
  }
  return text;
}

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

Json ReportOf(const WorldSpec& world, const WorldStatistics& s, const EvaluationRequest& request,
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
      {"physics", {{"seconds", p.mean_time_to_goal}, {"epochs", p.mean_epochs_to_goal}}},
      {"grid", {{"steps", s.grid.mean_steps}}}};
  json["expectations"] = ExpectationsJson(checks);
  json["abstraction"] = AbstractionJson(*s.planning);
  if (s.dynamics != s.planning) json["abstraction_calibrated"] = AbstractionJson(*s.dynamics);
  return json;
}

}  // namespace

int RunEvaluate(const EvaluateOptions& options) {
  // Everything that can be wrong with the input is checked before any work.
  std::vector<Expectation> expectations;
  for (const std::string& text : options.expectations)
    expectations.push_back(ParseExpectation(text));
  std::optional<OutputDirectory> output;
  if (options.out) output.emplace(*options.out, OutputOptions{"evaluate", options.force});
  WorldSpec world = LoadWorld(options.world);
  ApplyOverrides(options.overrides, world);
  EvaluationRequest request = options.request;
  if (options.overrides.episodes) request.episodes = *options.overrides.episodes;
  std::optional<Progress> bar;
  request.progress = [&, once = std::make_shared<std::once_flag>()](
                         const std::string& stage, long long done, long long total) {
    std::call_once(*once, [&] { bar.emplace(stage, total, options.quiet); });
    bar->Update(done);
  };

  const WorldStatistics stats = EvaluateWorld(world, request);
  if (bar) bar->Finish();
  std::vector<ExpectationResult> checks;
  for (const Expectation& e : expectations) checks.push_back(Check(e, stats));
  std::fputs(TableText(stats).c_str(), stdout);
  bool all_hold = true;
  for (const ExpectationResult& c : checks) {
    std::printf("expect %s\n", Describe(c).c_str());
    all_hold = all_hold && c.holds;
  }
  std::fflush(stdout);
  if (output) {
    output->Write("report.json", ReportOf(world, stats, request, checks).dump(2) + "\n");
    output->Write("summary.md", SummaryMarkdown(stats, checks));
    WritePolicyCsv(stats.joint_policy, output->path() / "policy.csv");
    output->Commit();
    spdlog::info("wrote {}", options.out->string());
  }
  return all_hold ? kExitDone : kExitExpectationFailed;
}

}  // namespace hush
