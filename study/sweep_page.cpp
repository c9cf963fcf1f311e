#include "study/sweep_page.h"

#include <algorithm>
#include <cstdio>
#include <set>

#include "study/html.h"
#include "study/sweep_job.h"

namespace hush {
namespace {

// A figure of the row: "0.952 [0.941, 0.962]", sorted by its rate.
HtmlCell FractionCell(const Json& row, const char* figure) {
  if (!row.contains(figure) || !row[figure].is_object()) return {"-", ""};
  const Json& f = row[figure];
  char text[64];
  std::snprintf(text, sizeof text, "%.3f [%.3f, %.3f]", f["rate"].get<double>(),
                f["low"].get<double>(), f["high"].get<double>());
  char sort[32];
  std::snprintf(sort, sizeof sort, "%.9g", f["rate"].get<double>());
  return {text, sort};
}

HtmlCell NumberCell(const Json& value, const char* format) {
  if (!value.is_number()) return {"-", ""};
  char text[48], sort[32];
  std::snprintf(text, sizeof text, format, value.get<double>());
  std::snprintf(sort, sizeof sort, "%.9g", value.get<double>());
  return {text, sort};
}

HtmlCell TextCell(const Json& value) {
  if (value.is_null()) return {"-"};
  if (value.is_string()) return {value.get<std::string>()};
  return NumberCell(value, "%g");
}

// The parameters of the rows that differ from row to row (world and policy
// are always shown).
std::vector<std::pair<std::string, std::string>> VaryingParameters(const SweepPage& page) {
  const std::vector<std::pair<std::string, std::string>> all = {{"correlation_weight", "beta"},
                                                                {"comm", "comm"},
                                                                {"believed_end", "believed end"},
                                                                {"slip", "slip"},
                                                                {"seed", "seed"},
                                                                {"episodes", "episodes"},
                                                                {"calibrate", "calibrate"}};
  std::vector<std::pair<std::string, std::string>> varying;
  for (const auto& [field, name] : all) {
    std::set<std::string> values;
    for (const SweepPageJob& job : page.jobs) {
      if (job.row) values.insert(job.row->value(field, Json()).dump());
    }
    if (values.size() > 1) varying.emplace_back(field, name);
  }
  return varying;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<HtmlCell>> rows;
};

// The complete jobs, one row each: job, id (linking to its directory), the
// parameters, the figures with their Wilson 95% intervals, the job's time.
Table ResultsTable(const SweepPage& page) {
  const auto parameters = VaryingParameters(page);
  Table table;
  std::set<std::string> worlds;
  for (const SweepPageJob& job : page.jobs) {
    if (job.row) worlds.insert(job.row->value("world_file", std::string()));
  }
  const bool several_worlds = worlds.size() > 1;
  table.header = {"job", "id"};
  if (several_worlds) table.header.push_back("world");
  table.header.push_back("policy");
  for (const auto& [field, name] : parameters) table.header.push_back(name);
  for (const char* name : {"success", "grid success", "collision", "grid collision",
                           "contacts / episode", "time to goal (s)", "job time (s)"}) {
    table.header.push_back(name);
  }
  for (const SweepPageJob& job : page.jobs) {
    if (!job.row) continue;
    const Json& row = *job.row;
    char index[24];
    std::snprintf(index, sizeof index, "%zu", job.index);
    std::vector<HtmlCell> cells = {{index, index}, {job.id, "", "../jobs/" + job.id + "/"}};
    if (several_worlds) cells.push_back(TextCell(row.value("world", Json())));
    cells.push_back({PolicyName(row.value("policy", std::string()))});
    for (const auto& [field, name] : parameters)
      cells.push_back(TextCell(row.value(field, Json())));
    for (const char* figure : {"success", "grid_success", "collision", "grid_collision"}) {
      cells.push_back(FractionCell(row, figure));
    }
    cells.push_back(NumberCell(row.value("contacts_per_episode", Json()), "%.4f"));
    cells.push_back(NumberCell(row.value("time_to_goal_s", Json()), "%.2f"));
    cells.push_back(NumberCell(row.value("seconds", Json()), "%.1f"));
    table.rows.push_back(std::move(cells));
  }
  return table;
}

std::string MarkdownOf(const Table& table) {
  std::vector<std::vector<std::string>> rows{table.header};
  for (const auto& cells : table.rows) {
    std::vector<std::string> texts;
    for (const HtmlCell& cell : cells) {
      texts.push_back(cell.href.empty() ? cell.text : "[" + cell.text + "](" + cell.href + ")");
    }
    rows.push_back(std::move(texts));
  }
  return MarkdownTable(rows);
}

std::size_t CompleteCount(const SweepPage& page) {
  std::size_t complete = 0;
  for (const SweepPageJob& job : page.jobs) complete += job.row ? 1 : 0;
  return complete;
}

std::string CompleteLine(const SweepPage& page) {
  return std::to_string(CompleteCount(page)) + " of " + std::to_string(page.jobs.size()) +
         " jobs complete; one row each in results.csv and results.dat.";
}

constexpr char kSwapsNote[] =
    "These jobs' grid episodes often end with two robots swapping cells, through each other: "
    "the world's collision rule (`same_cell`) lets the planner do so, and the physics counts it "
    "as contact. Plan against it with the collision rule `same_cell_or_swap` (`collision:` in "
    "the world's `grid:` section, or in `abstraction:` for a continuous world).";

}  // namespace

std::string JobWarning(const SweepPageJob& job, const std::string& text) {
  return "job " + std::to_string(job.index) + " (" + job.parameters + "): " + text;
}

std::vector<std::string> SweepWarnings(const SweepPage& page) {
  // Each text once, with the jobs that gave it, in the order first given.
  std::vector<std::pair<std::string, std::vector<const SweepPageJob*>>> texts;
  for (const SweepPageJob& job : page.jobs) {
    if (!job.row || !job.row->contains("warnings")) continue;
    for (const Json& warning : (*job.row)["warnings"]) {
      const std::string text = warning.get<std::string>();
      auto it = std::find_if(texts.begin(), texts.end(),
                             [&](const auto& entry) { return entry.first == text; });
      if (it == texts.end()) it = texts.insert(texts.end(), {text, {}});
      it->second.push_back(&job);
    }
  }
  std::vector<std::string> warnings = page.sweep_warnings;
  for (const auto& [text, jobs] : texts) {
    if (jobs.size() == 1) {
      warnings.push_back(JobWarning(*jobs.front(), text));
      continue;
    }
    std::string named = "jobs ";
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      named += (k == 0 ? "" : ", ") + std::to_string(jobs[k]->index);
    }
    warnings.push_back(named + ": " + text);
  }
  return warnings;
}

std::string SweepSummaryMarkdown(const SweepPage& page) {
  std::string text = "# hush sweep " + page.name + "\n\n";
  text += WarningsMarkdown(SweepWarnings(page));
  if (!page.description.empty()) text += page.description + "\n\n";
  text += CompleteLine(page) + "\n\n";
  if (CompleteCount(page) > 0) text += MarkdownOf(ResultsTable(page)) + "\n";
  std::string failures;
  for (const SweepPageJob& job : page.jobs) {
    if (job.failure) failures += "- " + JobWarning(job, *job.failure) + "\n";
  }
  if (!failures.empty())
    text += "## Failed jobs (run the sweep again to retry)\n\n" + failures + "\n";
  if (!page.swap_warnings.empty()) {
    text +=
        "## Policies that pass robots through each other\n\n" + std::string(kSwapsNote) + "\n\n";
    for (const std::string& w : page.swap_warnings) text += "- " + w + "\n";
    text += "\n";
  }
  if (!page.plots.empty()) {
    text += "## Plots\n\n";
    for (const std::string& p : page.plots) text += "- " + p + "\n";
    text += "\n";
  }
  return text + VersionText() + "\n";
}

std::string SweepIndexHtml(const SweepPage& page) {
  std::string html = HtmlHead("hush sweep: " + page.name);
  html +=
      "<h1>hush sweep: " + HtmlEscaped(page.name) + "</h1>\n" + WarningsHtml(SweepWarnings(page));
  if (!page.description.empty()) html += "<p>" + HtmlEscaped(page.description) + "</p>\n";
  html += "<p>" + HtmlEscaped(CompleteLine(page)) +
          " Click a column's header to sort by it; a job's id opens its directory "
          "(report.json, summary.md, policy.csv and, with <code>outputs: full</code>, its "
          "heatmaps and video).</p>\n";
  const Table table = ResultsTable(page);
  if (!table.rows.empty()) {
    html += "<h2>Results</h2>\n<div class=\"scroll\">" +
            SortableHtmlTable(table.header, table.rows) + "</div>\n";
  }
  std::string failures;
  for (const SweepPageJob& job : page.jobs) {
    if (job.failure) failures += "<li>" + HtmlEscaped(JobWarning(job, *job.failure)) + "</li>\n";
  }
  if (!failures.empty()) {
    html += "<h2>Failed jobs</h2>\n<p>Run the sweep again to retry them.</p>\n<ul>\n" + failures +
            "</ul>\n";
  }
  if (!page.swap_warnings.empty()) {
    html += "<h2>Policies that pass robots through each other</h2>\n<p>" + HtmlEscaped(kSwapsNote) +
            "</p>\n<ul>\n";
    for (const std::string& w : page.swap_warnings) html += "<li>" + HtmlEscaped(w) + "</li>\n";
    html += "</ul>\n";
  }
  if (!page.plots.empty()) {
    html += "<h2>Plots</h2>\n";
    for (const std::string& plot : page.plots) {
      html += "<figure><img class=\"wide\" src=\"" + HtmlEscaped(plot) + "\" alt=\"" +
              HtmlEscaped(plot) + "\"><figcaption>" + HtmlEscaped(plot) +
              "</figcaption></figure>\n";
    }
  }
  html +=
      "<p>Files: <a href=\"results.csv\">results.csv</a>, <a href=\"results.dat\">results.dat</a> "
      "(pgfplots), <a href=\"summary.md\">summary.md</a>, <a "
      "href=\"timings.json\">timings.json</a>, "
      "<a href=\"sweep.yaml\">sweep.yaml</a>.</p>\n<p>" +
      HtmlEscaped(VersionText()) + "</p>\n</body></html>\n";
  return html;
}

}  // namespace hush
