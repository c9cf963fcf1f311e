#include "study/summary.h"

#include <cstdio>

namespace hush {
namespace {

std::string Row(const std::string& name, const PolicyFigures& figures) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "| %s | %.3f | %.4f | %.4f | %.4f |\n", name.c_str(),
                figures.metrics.total_correlation_bound, figures.metrics.reach_avoid,
                figures.no_comm.rate, figures.full_comm.rate);
  return buffer;
}

}  // namespace

std::string SwapsCountedNote(const SynthesisReport& report) {
  const auto& base = report.baseline.reach_avoid_swaps_counted;
  if (!base) return "";
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "\nThe collision rule does not count two robots swapping cells (the paper's "
                "same-cell rule); with swaps counted as collisions, as the physics counts them, "
                "v_full is %.4f (baseline)",
                *base);
  std::string text = buffer;
  const auto& md = report.min_dependency_figures;
  if (md && md->reach_avoid_swaps_counted) {
    std::snprintf(buffer, sizeof buffer, " and %.4f (min-dependency)",
                  *md->reach_avoid_swaps_counted);
    text += buffer;
  }
  return text + ".\n";
}

std::string SummaryMarkdown(const SynthesisReport& report) {
  const MinDependencySynthesis& md = report.min_dependency;
  const RolloutOptions& rollouts = report.evaluation.rollouts;
  std::string text = "# hush synthesize: " + report.world->name + "\n\n";
  text += "| policy | C-bar | v_full | success, no comm | success, full comm |\n";
  text += "|---|---|---|---|---|\n";
  text += Row("baseline (" + report.baseline_source.kind + ")", report.baseline);
  if (report.min_dependency_figures) text += Row("min-dependency", *report.min_dependency_figures);
  if (!md.multistart.starts.empty()) {
    text += "\npi_MD from the best of " + std::to_string(md.multistart.starts.size()) +
            " CCP starts: " + (md.result.ok ? md.start : std::string("none")) + ".\n";
  }
  text += SwapsCountedNote(report);
  for (const std::string& warning : report.warnings) text += "\n**Warning:** " + warning + "\n";
  text += "\nBelieved-end behaviour: " + std::string(ToString(rollouts.believed_end)) + "; " +
          std::to_string(rollouts.episodes) + " episodes per figure, Monte Carlo seed " +
          std::to_string(rollouts.seed) + ", synthesis seed " +
          std::to_string(report.request.starts.seed) + ".\n";
  return text;
}

}  // namespace hush
