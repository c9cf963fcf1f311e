#include "study/sweep.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "abstraction/grid_abstraction.h"
#include "cluster/work_queue.h"
#include "planning/execution.h"
#include "render/plot.h"
#include "sim/link_model.h"
#include "study/output_directory.h"
#include "study/run_page.h"
#include "study/sweep_job.h"
#include "study/sweep_page.h"

namespace hush {
namespace {

constexpr char kMarkerName[] = ".hush-sweep.json";
constexpr int kStartTag = 8;  // rank 0's go (or stop) before any job

// A job with what rank 0 knows of it before running.
struct PlannedJob {
  SweepJob job;
  std::string key;
  std::string id;
  double estimate = 0.0;    // s
  std::optional<Json> row;  // set when complete (earlier, or in this run)
  std::optional<std::string> failure;
  double seconds = 0.0;  // run time in this run
  int rank = -1;
};

// A file a job names that is missing, as an error of the sweep file at
// `line`:`column`.
void RequireFile(const SweepSpec& sweep, int line, int column, const std::filesystem::path& path,
                 const std::string& what) {
  std::error_code error;
  if (std::filesystem::is_regular_file(path, error)) return;
  throw WorldError(
      sweep.source, line, column,
      what + " " + path.string() +
          (std::filesystem::exists(path, error) ? " is not a file" : " does not exist"));
}

std::vector<PlannedJob> Plan(const SweepSpec& sweep) {
  std::vector<PlannedJob> planned;
  // Each world file read and checked once, with its game's dimensions.
  std::map<std::filesystem::path, std::pair<WorldSpec, GameDimensions>> worlds;
  for (const SweepJob& job : sweep.jobs) {
    auto it = worlds.find(job.world);
    if (it == worlds.end()) {
      RequireFile(sweep, job.line, job.column, job.world, "the world file");
      WorldSpec loaded = LoadWorld(job.world);
      // What every job of the world would find first (a goal it cannot
      // reach, a game too large): before any job runs.
      const GameDimensions game = CheckGridWorld(loaded);
      it = worlds.emplace(job.world, std::pair{std::move(loaded), game}).first;
    }
    if (job.policy != "baseline" && job.policy != "min_dependency") {
      const bool placed = job.policy_line > 0;  // where the policy is named
      RequireFile(sweep, placed ? job.policy_line : job.line,
                  placed ? job.policy_column : job.column, job.policy,
                  "policy is baseline, min_dependency or a policy CSV, but the file");
    }
    WorldSpec world = it->second.first;
    ApplyJob(job, world);
    const std::string key = JobKey(job, sweep.outputs);
    planned.push_back({job,
                       key,
                       JobId(job, key),
                       EstimatedSeconds(job, world, it->second.second, sweep.outputs),
                       {},
                       {},
                       0.0,
                       -1});
  }
  return planned;
}

// Cores per rank on this machine, from the launcher's count of local ranks.
int DefaultWorkers() {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int local = 1;
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"}) {
    if (const char* value = std::getenv(name)) local = std::max(1, std::atoi(value));
  }
  return std::max(1, cores / local);
}

std::string Seconds(double seconds) {
  char text[32];
  if (seconds < 120)
    std::snprintf(text, sizeof text, "%.1f s", seconds);
  else
    std::snprintf(text, sizeof text, "%.1f min", seconds / 60);
  return text;
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

std::string Describe(const SweepJob& job) {
  std::string text = job.world.stem().string() + " " + job.policy_text;
  if (job.correlation_weight) text += " beta=" + Number(*job.correlation_weight);
  if (!job.comm.empty()) text += " comm=" + job.comm;
  if (job.believed_end)
    text += " believed_end=" + std::string(SettingNameOf(kBelievedEndNames, *job.believed_end));
  if (job.slip) text += " slip=" + Number(*job.slip);
  if (job.seed) text += " seed=" + std::to_string(*job.seed);
  return text + " episodes=" + std::to_string(job.episodes);
}

// Scales the pending jobs' estimates by what the completed ones took against
// their own estimates (result.json's "seconds"): per world file, else over
// every completed job. Returns how, for the user; empty when no job has a
// time yet (the estimates are then the model's alone).
std::string FitEstimates(std::vector<PlannedJob>& jobs) {
  struct Ratio {
    double seconds = 0.0, estimate = 0.0;
    int jobs = 0;
  };
  std::map<std::filesystem::path, Ratio> by_world;
  Ratio all;
  for (const PlannedJob& j : jobs) {
    if (!j.row || !j.row->contains("seconds") || !(*j.row)["seconds"].is_number()) continue;
    const double seconds = (*j.row)["seconds"].get<double>();
    for (Ratio* r : {&by_world[j.job.world], &all}) {
      r->seconds += seconds;
      r->estimate += j.estimate;
      ++r->jobs;
    }
  }
  if (all.jobs == 0 || !(all.estimate > 0.0)) return "";
  for (PlannedJob& j : jobs) {
    if (j.row) continue;
    const auto it = by_world.find(j.job.world);
    const Ratio& r = it != by_world.end() && it->second.estimate > 0.0 ? it->second : all;
    j.estimate *= r.seconds / r.estimate;
  }
  char text[160];
  std::snprintf(text, sizeof text,
                "estimates scaled by the times of %d completed jobs (%.2f x the model overall)",
                all.jobs, all.seconds / all.estimate);
  return text;
}

void PrintDryRun(const SweepSpec& sweep, const std::vector<PlannedJob>& jobs,
                 const std::filesystem::path& out, const std::string& fitted) {
  double pending = 0.0;
  std::size_t done = 0;
  int width = 2;
  for (const PlannedJob& j : jobs) width = std::max(width, static_cast<int>(j.id.size()));
  std::printf("%5s  %-*s %-7s %9s  %s\n", "job", width, "id", "state", "estimate", "parameters");
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    const PlannedJob& j = jobs[k];
    std::printf("%5zu  %-*s %-7s %9s  %s\n", k, width, j.id.c_str(), j.row ? "done" : "to run",
                Seconds(j.estimate).c_str(), Describe(j.job).c_str());
    if (j.row)
      ++done;
    else
      pending += j.estimate;
  }
  std::printf("sweep %s: %zu jobs, %zu done in %s, %zu to run, about %s on one core (%s)\n",
              sweep.name.c_str(), jobs.size(), done, out.string().c_str(), jobs.size() - done,
              Seconds(pending).c_str(),
              fitted.empty()
                  ? "a first estimate, from the games' sizes: it may be several times off"
                  : fitted.c_str());
}

// ---- the results table ----------------------------------------------------

std::string Cell(const Json& value, const char* format) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  char text[48];
  if (value.is_number_unsigned()) {
    std::snprintf(text, sizeof text, "%llu", value.get<unsigned long long>());
  } else if (value.is_number_integer()) {
    std::snprintf(text, sizeof text, "%lld", value.get<long long>());
  } else {
    std::snprintf(text, sizeof text, format, value.get<double>());
  }
  return text;
}

struct Column {
  std::string name;
  std::vector<std::string> path;  // into the row
  const char* format = "%.6f";
};

std::vector<Column> Columns() {
  std::vector<Column> columns = {
      {"world", {"world"}},        {"world_file", {"world_file"}},
      {"policy", {"policy"}},      {"correlation_weight", {"correlation_weight"}, "%.6g"},
      {"comm", {"comm"}},          {"believed_end", {"believed_end"}},
      {"slip", {"slip"}, "%.6g"},  {"seed", {"seed"}},
      {"episodes", {"episodes"}},  {"max_epochs", {"max_epochs"}},
      {"calibrate", {"calibrate"}}};
  for (const char* figure : {"success", "collision", "failure", "grid_success", "grid_collision"}) {
    columns.push_back({figure, {figure, "rate"}});
    columns.push_back({std::string(figure) + "_low", {figure, "low"}});
    columns.push_back({std::string(figure) + "_high", {figure, "high"}});
  }
  for (const char* figure : {"separation", "water", "stuck", "timeout", "swap", "grid_swap"}) {
    columns.push_back({std::string(figure) + "_rate", {figure, "rate"}});
  }
  columns.push_back({"contacts_per_episode", {"contacts_per_episode"}});
  columns.push_back({"closest_gap_median_m", {"closest_gap_median_m"}});
  columns.push_back({"time_to_goal_s", {"time_to_goal_s"}, "%.4f"});
  columns.push_back({"grid_steps", {"grid_steps"}, "%.4f"});
  return columns;
}

const Json& At(const Json& row, const std::vector<std::string>& path) {
  static const Json kNull;
  const Json* node = &row;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return kNull;
    node = &(*node)[key];
  }
  return *node;
}

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// pgfplots: whitespace separates, so text fields lose theirs; empty is nan.
std::string DatField(std::string text, bool numeric) {
  if (text.empty()) return numeric ? "nan" : "-";
  for (char& c : text) {
    if (std::isspace(static_cast<unsigned char>(c))) c = '_';
  }
  return text;
}

// The table as CSV (`csv`) or pgfplots .dat; rows of completed jobs in order.
std::string Table(const std::vector<PlannedJob>& jobs, bool csv) {
  const std::vector<Column> columns = Columns();
  std::string text = csv ? "job,id" : "job id";
  for (const Column& c : columns) {
    text += csv ? ',' : ' ';
    text += c.name;
  }
  text += "\n";
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (!jobs[k].row) continue;
    text += std::to_string(k);
    text += csv ? ',' : ' ';
    text += jobs[k].id;
    for (const Column& c : columns) {
      const Json& value = At(*jobs[k].row, c.path);
      const std::string cell = Cell(value, c.format);
      text += csv ? ',' : ' ';
      text += csv ? CsvField(cell) : DatField(cell, !value.is_string());
    }
    text += "\n";
  }
  return text;
}

// ---- the plots ------------------------------------------------------------

// A number swept along the x axis of a plot, and the row fields that tell
// its series apart.
struct Axis {
  std::string name;
  std::string label;
  std::optional<double> (*x)(const Json& row);
  std::vector<std::string> series_by;
};

std::optional<double> BetaOf(const Json& row) {
  if (!row["correlation_weight"].is_number()) return std::nullopt;
  return row["correlation_weight"].get<double>();
}

// The paper's q, the probability that the link is down: full is 0, none 1.
std::optional<double> QOf(const Json& row) {
  const LinkModel link = ParseLinkModel(row["comm"].get<std::string>());
  if (link.kind == LinkModel::Kind::kPerfect) return 0.0;
  if (link.kind == LinkModel::Kind::kNever) return 1.0;
  if (link.kind == LinkModel::Kind::kBernoulli) return link.probability;
  return std::nullopt;
}

std::optional<double> SlipOf(const Json& row) { return row["slip"].get<double>(); }

const std::vector<Axis>& Axes() {
  static const std::vector<Axis> axes = {
      {"beta", "correlation weight beta", BetaOf, {"comm", "believed_end", "slip", "episodes"}},
      {"q",
       "q, probability that the link is down",
       QOf,
       {"policy", "correlation_weight", "believed_end", "slip", "episodes"}},
      {"slip",
       "slip probability",
       SlipOf,
       {"policy", "correlation_weight", "comm", "believed_end", "episodes"}}};
  return axes;
}

struct Pooled {
  long long successes = 0;
  long long episodes = 0;
};

// The label of a series: the fields of `axis.series_by` that differ among
// the world's rows (the policy always).
std::string SeriesLabel(const Axis& axis, const Json& row, const std::set<std::string>& varying) {
  std::string label;
  for (const std::string& field : axis.series_by) {
    if (!varying.contains(field) && field != "policy") continue;
    const std::string value = Cell(row[field], "%.6g");
    if (value.empty()) continue;
    label += label.empty() ? "" : ", ";
    if (field == "policy")
      label += PolicyName(value);
    else
      label += (field == "correlation_weight" ? std::string("beta") : field) + " " + value;
  }
  return label.empty() ? "all jobs" : label;
}

std::set<std::string> VaryingFields(const std::vector<const Json*>& rows) {
  std::set<std::string> varying;
  for (const char* field :
       {"policy", "correlation_weight", "comm", "believed_end", "slip", "episodes"}) {
    std::set<std::string> values;
    for (const Json* row : rows) values.insert((*row)[field].dump());
    if (values.size() > 1) varying.insert(field);
  }
  return varying;
}

using PooledSeries = std::map<std::string, std::map<double, Pooled>>;  // label -> x -> pooled

void Pool(const Json& row, Pooled& p) {
  p.successes += row["success"]["count"].get<long long>();
  p.episodes += row["success"]["episodes"].get<long long>();
}

PlotSeries SeriesOf(const std::string& label, const std::map<double, Pooled>& points) {
  PlotSeries s;
  s.label = label;
  for (const auto& [x, p] : points) {
    double low = 0.0, high = 0.0;
    WilsonInterval(p.successes, p.episodes, low, high);
    s.x.push_back(x);
    s.y.push_back(static_cast<double>(p.successes) / static_cast<double>(p.episodes));
    s.low.push_back(low);
    s.high.push_back(high);
  }
  return s;
}

// The plot of `axis` for one world's rows, when some series has two x values.
// Against beta, the policies without one (the baseline) are dashed lines
// across the range, in the colour of the pi_MD line of the same setting.
std::optional<PlotFigure> AxisPlot(const Axis& axis, const std::string& world,
                                   const std::vector<const Json*>& rows) {
  const std::set<std::string> varying = VaryingFields(rows);
  PooledSeries series, flat;  // flat: rows without x on the beta axis
  for (const Json* row : rows) {
    const std::string label = SeriesLabel(axis, *row, varying);
    if (const std::optional<double> x = axis.x(*row)) {
      Pool(*row, series[axis.name == "beta" ? "pi_MD, " + label : label][*x]);
    } else if (axis.name == "beta") {
      Pool(*row, flat[PolicyName((*row)["policy"].get<std::string>()) + ", " + label][0.0]);
    }
  }
  PlotPanel panel;
  panel.title = world + ": success versus " + axis.name;
  panel.x_label = axis.label;
  panel.y_label = "physics success rate (seeds pooled)";
  panel.probability = true;  // the data's range, so differences of a few percent show
  bool worth_plotting = false;
  double x_min = 1e300, x_max = -1e300;
  std::map<std::string, int> colours;
  for (const auto& [label, points] : series) {
    panel.series.push_back(SeriesOf(label, points));
    panel.series.back().colour = colours[label] = static_cast<int>(colours.size() % 10);
    worth_plotting = worth_plotting || points.size() >= 2;
    x_min = std::min(x_min, points.begin()->first);
    x_max = std::max(x_max, points.rbegin()->first);
  }
  if (!worth_plotting) return std::nullopt;
  for (const auto& [label, points] : flat) {
    PlotSeries s = SeriesOf(label, points);
    s.x = {x_min, x_max};
    s.y.push_back(s.y[0]), s.low.push_back(s.low[0]), s.high.push_back(s.high[0]);
    s.style = LineStyle::kDashed;
    s.markers = false;
    const std::string setting = "pi_MD" + label.substr(label.find(", "));
    if (colours.contains(setting)) s.colour = colours[setting];
    panel.series.push_back(std::move(s));
  }
  panel.legend = LegendPlace::kRight;  // off the data
  PlotFigure figure;
  figure.width = 1400;  // the axes keep their width beside the legend
  figure.panels.push_back(std::move(panel));
  return figure;
}

// The plots of every world; their file names.
std::vector<std::string> WritePlots(const OutputDirectory& output,
                                    const std::vector<PlannedJob>& jobs) {
  std::map<std::string, std::vector<const Json*>> by_world;  // world file -> rows
  for (const PlannedJob& j : jobs) {
    if (j.row) by_world[(*j.row)["world_file"].get<std::string>()].push_back(&*j.row);
  }
  std::vector<std::string> files;
  std::map<std::string, int> stems;  // worlds of one file stem get -2, -3, ...
  std::map<std::string, int> names;  // world names of several files
  for (const auto& [file, rows] : by_world) ++names[(*rows.front())["world"].get<std::string>()];
  for (const auto& [file, rows] : by_world) {
    std::string world = (*rows.front())["world"].get<std::string>();
    if (names[world] > 1) world += " (" + file + ")";
    std::string stem = FileName(std::filesystem::path(file).stem().string());
    if (const int n = ++stems[stem]; n > 1) stem += "-" + std::to_string(n);
    for (const Axis& axis : Axes()) {
      const std::optional<PlotFigure> figure = AxisPlot(axis, world, rows);
      if (!figure) continue;
      const std::string name = "success_vs_" + axis.name + "_" + stem + ".png";
      WritePlot(output.path() / name, *figure);
      files.push_back(name);
    }
  }
  return files;
}

// ---- results/ --------------------------------------------------------------

// Jobs whose grid episodes often end with two robots passing through each
// other: a policy planned under a rule that allows it (same_cell), which the
// physics counts as contact.
std::vector<std::string> SwapWarnings(const std::vector<PlannedJob>& jobs) {
  std::vector<std::string> warnings;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (!jobs[k].row || jobs[k].row->value("swaps_collide", false)) continue;
    const Json& rate = At(*jobs[k].row, {"grid_swap", "rate"});
    const double swaps = rate.is_number() ? rate.get<double>() : 0.0;
    if (swaps < 0.05) continue;
    char text[96];
    std::snprintf(text, sizeof text, "%.0f%%", 100 * swaps);
    warnings.push_back("job " + std::to_string(k) + " (" + Describe(jobs[k].job) + "): " + text +
                       " of the grid episodes");
  }
  return warnings;
}

// The pages' view of the sweep (rows point into `jobs`).
SweepPage PageOf(const SweepSpec& sweep, const std::vector<PlannedJob>& jobs,
                 std::vector<std::string> plots) {
  SweepPage page{sweep.name,       sweep.description, {},
                 std::move(plots), sweep.warnings,    SwapWarnings(jobs)};
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    page.jobs.push_back({k, jobs[k].id, Describe(jobs[k].job),
                         jobs[k].row ? &*jobs[k].row : nullptr, jobs[k].failure});
  }
  return page;
}

Json TimingsJson(const std::vector<PlannedJob>& jobs, double total_seconds, int ranks,
                 int workers) {
  Json rows = Json::array();
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (jobs[k].rank < 0) continue;  // not run in this run
    rows.push_back({{"job", k},
                    {"id", jobs[k].id},
                    {"rank", jobs[k].rank},
                    {"seconds", jobs[k].seconds},
                    {"estimate_seconds", jobs[k].estimate}});
  }
  return {{"ranks", ranks},
          {"workers_per_rank", workers},
          {"wall_seconds", total_seconds},
          {"jobs", rows}};
}

// What a sweep writes in results/ on every run.
OutputOptions ResultsOutput(bool force) {
  return {.command = "sweep",
          .force = force,
          .writes = {"results.csv", "results.dat", "summary.md", "index.html", "timings.json"}};
}

void WriteResults(const std::filesystem::path& dir, const SweepSpec& sweep,
                  const std::vector<PlannedJob>& jobs, const Json& timings, bool force) {
  OutputDirectory output(dir / "results", ResultsOutput(force));
  output.Write("results.csv", Table(jobs, true));
  output.Write("results.dat", Table(jobs, false));
  const SweepPage page = PageOf(sweep, jobs, WritePlots(output, jobs));
  output.Write("summary.md", SweepSummaryMarkdown(page));
  output.Write("index.html", SweepIndexHtml(page));
  output.Write("timings.json", timings.dump(2) + "\n");
  output.Write("sweep.yaml", ReadFileText(sweep.source));
  output.Commit();
}

// ---- running ---------------------------------------------------------------

std::string MarkerText(const SweepSpec& sweep) {
  return Json{{"format", "hush-sweep/1"}, {"sweep", sweep.name}, {"file", sweep.source.string()}}
             .dump(2) +
         "\n";
}

// Rank 0: the jobs not complete, the costliest first.
std::vector<std::size_t> Pending(const std::vector<PlannedJob>& jobs) {
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (!jobs[k].row) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return jobs[a].estimate > jobs[b].estimate;
  });
  return order;
}

// Runs `order` over the cluster; on rank 0 fills the jobs' rows and failures.
void RunPending(Cluster& cluster, const std::vector<std::size_t>& order,
                std::vector<PlannedJob>& jobs, const std::filesystem::path& dir,
                const SweepSpec& sweep, int workers, const StageProgress& progress) {
  const int job_threads = std::max(1, DefaultWorkers() / workers);
  auto run = [&](std::size_t task) {
    const auto start = std::chrono::steady_clock::now();
    const PlannedJob& j = jobs.at(task);
    Json row = RunJob(j.job, sweep.outputs, j.key, dir / "jobs" / j.id, job_threads);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return Json{{"seconds", seconds}, {"row", std::move(row)}}.dump();
  };
  // Progress by the jobs' estimated costs, in thousandths of the whole: a
  // pi_MD job may cost a hundred baseline jobs, and the time left must
  // follow the costly ones (by count, two long jobs done of eight said
  // "about 990 s left" with 37 s to go). By count where nothing is estimated.
  double planned = 0.0;
  for (std::size_t task : order) planned += jobs[task].estimate;
  const bool by_cost = planned > 0.0;
  const long long total = by_cost ? 1000 : static_cast<long long>(order.size());
  const std::string stage = by_cost ? "sweep jobs, by estimated cost in thousandths" : "sweep jobs";
  double finished_cost = 0.0;
  if (cluster.rank() == 0 && progress) progress(stage, 0, total);
  WorkQueueOptions queue;
  queue.workers = workers;
  queue.on_result = [&](const TaskResult& result, std::size_t finished) {
    PlannedJob& j = jobs[result.task];
    j.rank = result.rank;
    if (result.ok) {
      const Json payload = Json::parse(result.payload);
      j.row = payload["row"];
      j.seconds = payload["seconds"].get<double>();
      const SweepPageJob named{result.task, j.id, Describe(j.job)};
      for (const Json& warning : j.row->value("warnings", Json::array())) {
        spdlog::warn("{}", JobWarning(named, warning.get<std::string>()));
      }
    } else {
      j.failure = result.payload;
      spdlog::error("job {} ({}) failed on rank {}: {}", result.task, Describe(j.job), result.rank,
                    result.payload);
    }
    finished_cost += j.estimate;
    const long long done =
        !by_cost ? static_cast<long long>(finished)
        : finished == order.size()
            ? total
            : std::min(total - 1, static_cast<long long>(1000.0 * finished_cost / planned));
    if (progress) progress(stage, done, total);
  };
  RunTasks(cluster, order, run, queue);
}

// The sweep a DIR's marker names, when DIR has one.
std::optional<std::string> MarkedSweep(const std::filesystem::path& dir) {
  const Json marker = Json::parse(ReadFileText(dir / kMarkerName), nullptr, false);
  if (marker.is_discarded() || !marker.contains("sweep") || !marker["sweep"].is_string()) {
    return std::nullopt;
  }
  return marker["sweep"].get<std::string>();
}

// --out for this sweep: hush's rules for output directories, and not the
// directory of another sweep. Creates runs/ for the default.
std::filesystem::path CheckOut(const SweepOptions& options, const SweepSpec& sweep,
                               bool create_default_parent) {
  const std::filesystem::path out = options.out.value_or(DefaultSweepOut(sweep));
  if (out.empty()) throw std::invalid_argument("--out: the path is empty");
  if (!options.out && create_default_parent) std::filesystem::create_directories(out.parent_path());
  const std::filesystem::path dir = CheckOutputTree(out, {"sweep", options.force}, kMarkerName);
  const std::optional<std::string> other = MarkedSweep(dir);
  if (other && *other != sweep.name) {
    throw OutputError("--out " + out.string() + ": " + dir.string() + " holds the sweep `" +
                      *other + "`; give the sweep `" + sweep.name + "` a directory of its own");
  }
  return dir;
}

// Directories in jobs/ that are no job of this sweep (earlier parameters or
// world files): left alone, and counted.
std::size_t ForeignJobDirectories(const std::filesystem::path& dir,
                                  const std::vector<PlannedJob>& jobs) {
  std::set<std::string> ids;
  for (const PlannedJob& j : jobs) ids.insert(j.id);
  std::size_t count = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "jobs", error)) {
    const std::string name = entry.path().filename().string();
    if (!IsOutputScratchName(name) && !ids.contains(name)) ++count;
  }
  return count;
}

}  // namespace

std::filesystem::path DefaultSweepOut(const SweepSpec& sweep) {
  return std::filesystem::path("runs") / ("sweep-" + FileName(sweep.name));
}

Status RunSweep(const SweepOptions& options, Cluster& cluster) {
  const auto start = std::chrono::steady_clock::now();
  if (options.threads < 0) throw std::invalid_argument("--threads must be >= 0");
  const SweepSpec sweep = LoadSweep(options.sweep);
  const bool root = cluster.rank() == 0;
  if (root) {
    for (const std::string& warning : sweep.warnings) spdlog::warn("{}", warning);
  }
  std::vector<PlannedJob> jobs = Plan(sweep);
  const std::filesystem::path out = options.out.value_or(DefaultSweepOut(sweep));
  const int workers = options.threads > 0 ? options.threads : DefaultWorkers();
  if (options.dry_run) {
    if (!root) return Status::kDone;
    // The default runs/ not made yet: nothing is complete, and the run makes it.
    std::error_code error;
    const bool fresh = !options.out && !std::filesystem::exists(out.parent_path(), error);
    const std::filesystem::path dir = fresh ? out : CheckOut(options, sweep, false);
    for (PlannedJob& j : jobs) j.row = CompletedRow(dir / "jobs" / j.id, j.key);
    PrintDryRun(sweep, jobs, out, FitEstimates(jobs));
    return Status::kDone;
  }
  const std::filesystem::path dir = std::filesystem::absolute(out).lexically_normal();
  std::vector<std::size_t> order;
  // Rank 0 holds DIR's lock until the sweep is done.
  std::optional<OutputTree> tree;
  // The other ranks start only once --out is known to be good.
  const bool prepared = PrepareOnRoot(cluster, kStartTag, [&] {
    CheckOut(options, sweep, true);
    tree = PrepareOutputTree(out, {"sweep", options.force, options.wait}, kMarkerName,
                             MarkerText(sweep), {"jobs"});
    // results/ can be written, before any job runs: its staging directory
    // is made and removed.
    OutputDirectory probe(dir / "results", ResultsOutput(options.force));
  });
  if (!prepared) return Status::kBadInput;  // rank 0 threw
  if (root) {
    for (PlannedJob& j : jobs) j.row = CompletedRow(dir / "jobs" / j.id, j.key);
    if (const std::string fitted = FitEstimates(jobs); !fitted.empty()) spdlog::info("{}", fitted);
    order = Pending(jobs);
    spdlog::info(
        "sweep {}: {} jobs, {} complete from an earlier run, {} to run on {} ({} "
        "worker{} per rank)",
        sweep.name, jobs.size(), jobs.size() - order.size(), order.size(), cluster.Description(),
        workers, workers == 1 ? "" : "s");
    if (const std::size_t stale = ForeignJobDirectories(dir, jobs)) {
      spdlog::warn(
          "{} directories in {} are of no job of this sweep (earlier parameters or "
          "world files); hush leaves them alone",
          stale, (out / "jobs").string());
    }
  }
  // The jobs' own messages would drown the sweep's: warnings and errors only.
  const spdlog::level::level_enum level = spdlog::default_logger()->level();
  spdlog::default_logger()->set_level(std::max(level, spdlog::level::warn));
  RunPending(cluster, order, jobs, dir, sweep, workers, options.progress);
  spdlog::default_logger()->set_level(level);
  if (!root) return Status::kDone;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WriteResults(dir, sweep, jobs, TimingsJson(jobs, seconds, cluster.size(), workers),
               options.force);
  if (const std::size_t swaps = SwapWarnings(jobs).size()) {
    spdlog::warn("{} jobs end often with robots swapping cells through each other (see {})", swaps,
                 (out / "results" / "summary.md").string());
  }
  const auto failed = std::count_if(jobs.begin(), jobs.end(),
                                    [](const PlannedJob& j) { return j.failure.has_value(); });
  std::printf("sweep %s: %zu jobs complete, %td failed; table %s\n", sweep.name.c_str(),
              jobs.size() - static_cast<std::size_t>(failed), failed,
              (out / "results" / "results.csv").string().c_str());
  return failed == 0 ? Status::kDone : Status::kFailed;
}

}  // namespace hush
