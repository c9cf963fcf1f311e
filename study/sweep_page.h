// The pages of a sweep's results/: summary.md and index.html, from the jobs'
// rows (study/sweep_job.h). index.html holds the results table (sortable by
// any column, offline), the plots, the failed jobs with their errors, every
// warning with the job it belongs to, and links to each job's directory.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "study/report.h"

namespace hush {

// A job as the pages show it.
struct SweepPageJob {
  std::size_t index = 0;  // in the sweep file's order
  std::string id;         // its directory, DIR/jobs/<id>
  std::string parameters;
  const Json* row = nullptr;  // its results row when complete (RowJson, with "warnings")
  std::optional<std::string> failure{};
};

struct SweepPage {
  std::string name;
  std::string description;
  std::vector<SweepPageJob> jobs;
  std::vector<std::string> plots;           // file names in results/
  std::vector<std::string> sweep_warnings;  // the sweep file's own
  std::vector<std::string> swap_warnings;   // jobs whose robots pass through each other
};

// "job K (parameters): text": a warning of a job, named by its job.
std::string JobWarning(const SweepPageJob& job, const std::string& text);

// Every warning of the sweep: the sweep file's, then each job's (its row's
// "warnings") once per text, named by its jobs ("job K (parameters): ..."
// for one, "jobs 6, 7, 8: ..." for several), in job order.
std::vector<std::string> SweepWarnings(const SweepPage& page);

std::string SweepSummaryMarkdown(const SweepPage& page);
std::string SweepIndexHtml(const SweepPage& page);

}  // namespace hush
