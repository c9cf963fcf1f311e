#include "study/run_page.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <exception>
#include <fstream>
#include <optional>
#include <sstream>
#include <thread>

#include "abstraction/physics_warnings.h"
#include "planning/occupancy.h"
#include "render/heatmap.h"
#include "render/plot.h"
#include "render/scene.h"
#include "render/video.h"
#include "study/html.h"
#include "study/summary.h"

namespace hush {

std::vector<double> CellOccupancy(const GridAbstraction& problem, const Policy& policy, int agent) {
  const PolicyRowFn rows = RowsOf(policy);
  const OccupancyMeasure measure = ComputeOccupancy(problem.game, problem.analysis, rows);
  const std::vector<std::vector<double>> local =
      LocalOccupancies(problem.game, problem.analysis, rows, measure);
  const int columns = problem.game.agent(agent).num_actions() + 1;
  std::vector<double> cells(problem.cells.cell_count(), 0.0);
  for (size_t k = 0; k < local[agent].size(); ++k) cells[k / columns] += local[agent][k];
  return cells;
}

const char* VideoSelectionName(VideoSelection selection) {
  switch (selection) {
    case VideoSelection::kNone:
      return "none";
    case VideoSelection::kOne:
      return "one";
    case VideoSelection::kAll:
      break;
  }
  return "all";
}

HeatmapOptions RobotHeatmap(const GridAbstraction& problem, int agent, const std::string& policy,
                            const std::string& what) {
  HeatmapOptions options;
  options.robot = agent;
  options.title = policy + ", " + problem.physics.physics.robots[agent].name + ": " + what;
  options.terrain_cells.reserve(problem.map.terrain.size());
  for (const Terrain terrain : problem.map.terrain) {
    options.terrain_cells.push_back(terrain != Terrain::kFree);
  }
  return options;
}

std::string HeatmapFileName(const GridAbstraction& problem, int agent, const std::string& policy,
                            const std::string& side) {
  const std::string& robot = problem.physics.physics.robots[agent].name;
  return "heatmap_" + FileName(policy + "_" + robot) + "_" + side + ".png";
}

namespace {

void WriteHeatmaps(const OutputDirectory& output, const GridAbstraction& problem,
                   const SceneSpec& scene, RunPhysics& physics) {
  for (const RunPolicy& policy : physics.policies) {
    for (int i = 0; i < problem.game.num_agents(); ++i) {
      HeatmapOptions options = RobotHeatmap(problem, i, policy.name, "occupancy x(s) on the grid");
      std::string name = HeatmapFileName(problem, i, policy.name, "grid");
      WriteOccupancyHeatmap(output.path() / name, scene, CellOccupancy(problem, *policy.policy, i),
                            options);
      physics.heatmaps.push_back({options.title, name});
      options = RobotHeatmap(problem, i, policy.name, "epochs per cell in the physics, no link");
      options.bar_label = "decision epochs begun there, per episode";
      name = HeatmapFileName(problem, i, policy.name, "physics");
      WriteOccupancyHeatmap(output.path() / name, scene,
                            VisitedOccupancy(problem.cells, policy.visits, i), options);
      physics.heatmaps.push_back({options.title, name});
    }
  }
}

PlotSeries Series(std::string label, int colour, LineStyle style) {
  PlotSeries s;
  s.label = std::move(label);
  s.colour = colour;
  s.style = style;
  return s;
}

// The links on the plot (those with a q) in increasing q, for lines that join
// the points in order (the links run full, none, then the q list).
std::vector<size_t> ByQ(const std::vector<RunLink>& links) {
  std::vector<size_t> order;
  for (size_t l = 0; l < links.size(); ++l) {
    if (links[l].q) order.push_back(l);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return *links[a].q < *links[b].q; });
  return order;
}

// Success versus q, grid and physics, with 95% bands: the table's figures
// of the same links (q = 0 is the full row, q = 1 the none row).
PlotFigure SuccessVersusQ(const RunPhysics& physics) {
  PlotPanel panel;
  panel.title = "Success versus q (link down with probability q per step)";
  panel.x_label = "q";
  panel.y_label = "success rate";
  panel.legend = LegendPlace::kRight;  // off the data
  panel.probability = true;
  for (size_t p = 0; p < physics.policies.size(); ++p) {
    const RunPolicy& policy = physics.policies[p];
    PlotSeries grid = Series(policy.name + " grid", 2 * static_cast<int>(p), LineStyle::kSolid);
    PlotSeries box =
        Series(policy.name + " physics", 2 * static_cast<int>(p) + 1, LineStyle::kDashed);
    for (size_t l : ByQ(physics.links)) {
      const double q = *physics.links[l].q;
      const SuccessEstimate& g = policy.grid[l];
      AddPoint(grid, q, g.rate, g.ci_low, g.ci_high);
      const ClosedLoopStatistics& s = policy.physics[l];
      AddPoint(box, q, s.rate, s.ci_low, s.ci_high);
    }
    panel.series.push_back(std::move(grid));
    panel.series.push_back(std::move(box));
  }
  return PlotFigure{{panel}, 1, 1400, 640};  // the axes keep their width beside the legend
}

// C-bar and v_full of pi_MD over the CCP iterations.
PlotFigure CcpTrace(const SynthesisReport& report) {
  PlotPanel bound, reach;
  bound.title = "pi_MD: C-bar";
  reach.title = "pi_MD: v_full";
  bound.x_label = reach.x_label = "CCP iteration";
  bound.y_label = "C-bar (nats)";
  reach.y_label = "v_full";
  reach.probability = true;
  bound.legend = reach.legend = LegendPlace::kNone;  // one series each: the title names it
  PlotSeries c = Series("C-bar", 0, LineStyle::kSolid), v = Series("v_full", 1, LineStyle::kSolid);
  c.markers = v.markers = false;
  for (const CcpIterate& it : report.min_dependency.result.trace) {
    c.x.push_back(it.iteration);
    c.y.push_back(it.total_correlation_bound);
    v.x.push_back(it.iteration);
    v.y.push_back(it.reach_avoid);
  }
  bound.series = {c};
  reach.series = {v};
  return PlotFigure{{bound, reach}, 1, 1000, 900};
}

void WritePlots(const OutputDirectory& output, const SynthesisReport& report, RunPhysics& physics) {
  WritePlot(output.path() / "plot_success_vs_q.png", SuccessVersusQ(physics));
  physics.plots.push_back(
      {"Success versus q, grid and physics (95% bands)", "plot_success_vs_q.png"});
  if (report.min_dependency.result.trace.size() >= 2) {
    WritePlot(output.path() / "plot_ccp_trace.png", CcpTrace(report));
    physics.plots.push_back({"The CCP of pi_MD: C-bar and v_full", "plot_ccp_trace.png"});
  }
}

// The recorded episodes (indices into physics.episodes) whose videos
// `selection` asks for.
std::vector<std::size_t> ChosenVideos(const RunPhysics& physics, VideoSelection selection) {
  std::vector<std::size_t> chosen;
  if (selection == VideoSelection::kAll) {
    for (std::size_t k = 0; k < physics.episodes.size(); ++k) chosen.push_back(k);
  } else if (selection == VideoSelection::kOne) {
    for (const char* policy : {"pi_MD", "pi_base"}) {
      for (std::size_t k = 0; k < physics.episodes.size() && chosen.empty(); ++k) {
        const SavedEpisode& e = physics.episodes[k];
        if (e.policy == policy && e.communication == "none") chosen.push_back(k);
      }
    }
  }
  return chosen;
}

// The chosen videos and their stills, each rendered and encoded on one of
// up to `threads` worker threads. Every worker makes its own SceneRenderer
// (an OSMesa context is current on one thread at a time; Mesa's llvmpipe
// shares one rasterizer between contexts and serializes its use), and
// every encoder runs on one thread, so the bytes are the same at any count.
std::vector<VideoResult> DrawVideos(const OutputDirectory& output, const WorldSpec& world,
                                    const SceneSpec& scene, const RunPhysics& physics,
                                    const VideoFormat& format,
                                    const std::vector<std::size_t>& chosen, int threads,
                                    const StageProgress& progress) {
  FrameOptions frame;
  frame.width = format.width;
  frame.height = format.height;
  const VideoOptions video{format.fps, format.speed, 1.0};
  long long total = 0;
  for (const std::size_t k : chosen) {
    total += static_cast<long long>(VideoFrames(physics.episodes[k].record, video).size());
  }
  std::atomic<long long> encoded{0};
  const std::function<void()> on_frame = [&] {
    const long long done = ++encoded;
    if (progress) progress("video frames", done, total);
  };
  std::vector<VideoResult> results(chosen.size());
  std::vector<std::exception_ptr> errors(chosen.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    std::optional<SceneRenderer> renderer;  // made on this thread, at its first video
    for (std::size_t i = next++; i < chosen.size(); i = next++) {
      try {
        if (!renderer) renderer.emplace(scene, frame);
        const SavedEpisode& e = physics.episodes[chosen[i]];
        const Caption caption{world.name, e.policy, e.communication, e.outcome};
        const std::string& stem = physics.stems[chosen[i]];
        results[i] = WriteEpisodeVideo(output.path() / (stem + ".mp4"), *renderer,
                                       {{&e.record, caption}}, video, on_frame);
        WriteFramePng(output.path() / (stem + ".png"), *renderer, e.record,
                      e.record.frame_count - 1, caption);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers = static_cast<int>(std::min<std::size_t>(threads, chosen.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& thread : pool) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  return results;
}

void WriteVideos(const OutputDirectory& output, const WorldSpec& world, const SceneSpec& scene,
                 RunPhysics& physics, const VideoFormat& format, VideoSelection selection,
                 int threads, const StageProgress& progress) {
  physics.video_selection = selection;
  const std::vector<std::size_t> chosen = ChosenVideos(physics, selection);
  const std::vector<VideoResult> results =
      DrawVideos(output, world, scene, physics, format, chosen, threads, progress);
  for (std::size_t i = 0; i < chosen.size(); ++i) {
    const SavedEpisode& e = physics.episodes[chosen[i]];
    const std::string& stem = physics.stems[chosen[i]];
    spdlog::info("video {}/{}: {}.mp4, {} frames", i + 1, chosen.size(), stem, results[i].frames);
    physics.codec = ToString(results[i].codec);
    physics.videos.push_back(
        {e.policy + ", link " + e.communication + ": " + e.outcome, stem + ".mp4"});
    physics.stills.push_back(
        {e.policy + ", link " + e.communication + ", last frame", stem + ".png"});
  }
  // Every recorded episode's record, videos or not (`hush render` draws them).
  for (std::size_t k = 0; k < physics.episodes.size(); ++k) {
    const SavedEpisode& e = physics.episodes[k];
    const std::string record = "record_" + std::to_string(k) + ".json";
    output.Write(record, SavedEpisodeJson(e).dump() + "\n");
    physics.records.push_back({e.policy + ", link " + e.communication, record});
  }
}

// What index.html says of the videos above them.
std::string VideosNote(const RunPhysics& physics) {
  if (physics.videos.empty()) {
    return "No videos were written (--videos none); `hush render` draws them from the saved "
           "records.";
  }
  std::string note = "Codec: " + physics.codec + ".";
  if (physics.video_selection == VideoSelection::kOne) {
    note += " One video (--videos one); `hush render` draws the others from the saved records.";
  }
  return note;
}

std::string Rate(double rate, double low, double high) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f [%.3f, %.3f]", rate, low, high);
  return text;
}

// A link's name in the table, the world's own marked.
std::string RowName(const RunLink& link) {
  return link.world_own ? link.name + " (the world's link)" : link.name;
}

// The summary table: one row per link, grid and physics per policy.
std::vector<std::vector<std::string>> SummaryRows(const RunPhysics& physics) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> header = {"link"};
  for (const RunPolicy& p : physics.policies) {
    header.push_back(p.name + " grid");
    header.push_back(p.name + " physics");
  }
  rows.push_back(header);
  for (size_t l = 0; l < physics.links.size(); ++l) {
    std::vector<std::string> row = {RowName(physics.links[l])};
    for (const RunPolicy& p : physics.policies) {
      const SuccessEstimate& g = p.grid[l];
      const ClosedLoopStatistics& s = p.physics[l];
      row.push_back(Rate(g.rate, g.ci_low, g.ci_high));
      row.push_back(Rate(s.rate, s.ci_low, s.ci_high));
    }
    rows.push_back(row);
  }
  return rows;
}

// Whether two physics figures count the same episodes by every outcome.
bool SameOutcomes(const ClosedLoopStatistics& a, const ClosedLoopStatistics& b) {
  // Equal counts alone happen with different episodes (all successes, say):
  // the times and gaps differ then.
  return a.episodes == b.episodes && a.successes == b.successes && a.contact == b.contact &&
         a.separation == b.separation && a.water == b.water && a.stuck == b.stuck &&
         a.timeout == b.timeout && a.mean_time_to_goal == b.mean_time_to_goal &&
         a.contacts_per_episode == b.contacts_per_episode &&
         a.closest_gap.median == b.closest_gap.median;
}

// Where a policy's physics figures are the same on several links, the
// sentence that says why they can be: the links share the episodes' random
// streams. Empty where no figures repeat.
std::string SharedStreamsLine(const RunPhysics& physics) {
  std::string text;
  for (const RunPolicy& p : physics.policies) {
    std::vector<bool> told(physics.links.size(), false);
    for (size_t a = 0; a < physics.links.size(); ++a) {
      std::string list = physics.links[a].name;
      int count = 1;
      for (size_t b = a + 1; b < physics.links.size(); ++b) {
        if (told[a] || told[b] || !SameOutcomes(p.physics[a], p.physics[b])) continue;
        list += ", " + physics.links[b].name;
        told[b] = true;
        ++count;
      }
      if (count < 2) continue;
      text += (text.empty() ? "" : " ") + p.name + "'s physics figures are the same on " + list +
              ": episode k of every link draws from the same random streams "
              "(disturbances, each robot's own choices), so where the robots act alike whatever "
              "the link, the episodes are the same.";
    }
  }
  return text;
}

// Videos are shown 640 px wide with their last frame (the still beside
// each, same stem) as the poster, in a box 96 px taller than the frame: the
// picture at its top, the browser's controls (Chromium's: buttons above the
// timeline, under a gradient) over the strip below, where they hide nothing
// of the frame.
constexpr int kVideoWidth = 640, kControlsHeight = 96;

std::string VideoHtml(const RunFile& f, const VideoFormat& format) {
  std::filesystem::path poster = f.path;
  poster.replace_extension(".png");
  const int height = kVideoWidth * format.height / std::max(1, format.width) + kControlsHeight;
  return "<video src=\"" + HtmlEscaped(f.path) + "\" poster=\"" + HtmlEscaped(poster.string()) +
         "\" controls autoplay muted loop playsinline width=\"" + std::to_string(kVideoWidth) +
         "\" height=\"" + std::to_string(height) + "\"></video>";
}

std::string Figures(const std::vector<RunFile>& files, const char* tag,
                    const VideoFormat& format = {}) {
  std::string html;
  for (const RunFile& f : files) {
    html += "<figure>";
    if (std::string(tag) == "video") {
      html += VideoHtml(f, format);
    } else {
      html += "<img src=\"" + HtmlEscaped(f.path) + "\" alt=\"" + HtmlEscaped(f.caption) + "\">";
    }
    html += "<figcaption>" + HtmlEscaped(f.caption) + "</figcaption></figure>\n";
  }
  return html;
}

std::string FiguresLine(const SynthesisReport& report) {
  char text[512];
  const PolicyMetrics& b = report.baseline.metrics;
  if (!report.min_dependency_figures) {
    std::snprintf(text, sizeof text, "pi_base: C-bar %.4f, v_full %.4f; no pi_MD was found.",
                  b.total_correlation_bound, b.reach_avoid);
    return text;
  }
  const PolicyFigures& m = *report.min_dependency_figures;
  std::snprintf(text, sizeof text,
                "pi_base: C-bar %.4f, v_full %.4f, Theorem 1 bound %.4f. pi_MD: C-bar %.4f, v_full "
                "%.4f, Theorem 1 bound %.4f.",
                b.total_correlation_bound, b.reach_avoid, report.baseline.imaginary_play_bound,
                m.metrics.total_correlation_bound, m.metrics.reach_avoid, m.imaginary_play_bound);
  return text;
}

std::string TimingLine(const RunPhysics& physics) {
  char text[256];
  std::snprintf(text, sizeof text,
                "Synthesis and grid evaluation %.1f s, physics %.1f s, all with rendering %.1f s.",
                physics.synthesis_seconds, physics.physics_seconds, physics.total_seconds);
  return text;
}

// Every warning of the run: the synthesis', then the physics sweep's.
std::vector<std::string> AllWarnings(const SynthesisReport& report, const RunPhysics& physics) {
  std::vector<std::string> warnings = report.warnings;
  warnings.insert(warnings.end(), physics.warnings.begin(), physics.warnings.end());
  return warnings;
}

std::string SummaryText(const WorldSpec& world, const SynthesisReport& report,
                        const RunPhysics& physics) {
  std::string text = "# hush run: " + world.name + "\n\n";
  text += WarningsMarkdown(AllWarnings(report, physics));
  text += "Success with Wilson 95% intervals; grid: " +
          std::to_string(report.evaluation.rollouts.episodes) + " episodes per figure, physics: " +
          std::to_string(physics.policies[0].physics[0].episodes) +
          " Box2D episodes per figure.\n\n";
  text += MarkdownTable(SummaryRows(physics)) + "\n";
  if (const std::string shared = SharedStreamsLine(physics); !shared.empty()) {
    text += shared + "\n\n";
  }
  text += FiguresLine(report) + "\n" + SwapsCountedNote(report) + "\n" + TimingLine(physics) +
          "\n\n" + VersionText() + "\n";
  return text;
}

std::string IndexHtml(const WorldSpec& world, const SynthesisReport& report,
                      const RunPhysics& physics) {
  std::string html = HtmlHead("hush run: " + world.name);
  html += "<h1>hush run: " + HtmlEscaped(world.name) + "</h1>\n" +
          WarningsHtml(AllWarnings(report, physics)) + "<p>" + HtmlEscaped(world.description) +
          "</p>\n<h2>Success</h2>\n" + HtmlTable(SummaryRows(physics));
  if (const std::string shared = SharedStreamsLine(physics); !shared.empty()) {
    html += "<p>" + HtmlEscaped(shared) + "</p>\n";
  }
  html += "<p>" + HtmlEscaped(FiguresLine(report)) + "</p>\n<p>" +
          HtmlEscaped(SwapsCountedNote(report)) + "</p>\n<p>" + HtmlEscaped(TimingLine(physics)) +
          "</p>\n";
  html += "<h2>Videos</h2>\n<p>" + HtmlEscaped(VideosNote(physics)) + "</p>\n" +
          Figures(physics.videos, "video", physics.video_format);
  html += "<h2>Plots</h2>\n" + Figures(physics.plots, "img");
  html += "<h2>Occupancy heatmaps</h2>\n" + Figures(physics.heatmaps, "img");
  html +=
      "<p>Files: <a href=\"report.json\">report.json</a>, <a href=\"summary.md\">summary.md</a>, "
      "<a href=\"world.yaml\">world.yaml</a>.</p>\n<p>" +
      HtmlEscaped(VersionText()) + "</p>\n</body></html>\n";
  return html;
}

Json FilesJson(const std::vector<RunFile>& files) {
  Json list = Json::array();
  for (const RunFile& f : files) list.push_back({{"caption", f.caption}, {"path", f.path}});
  return list;
}

Json PhysicsJson(const RunPhysics& physics) {
  Json json = Json::array();
  for (size_t p = 0; p < physics.policies.size(); ++p) {
    Json points = Json::array();
    for (size_t l = 0; l < physics.links.size(); ++l) {
      const ClosedLoopStatistics& s = physics.policies[p].physics[l];
      const SuccessEstimate& g = physics.policies[p].grid[l];
      const RunLink& link = physics.links[l];
      points.push_back(
          {{"link", link.name},
           {"q", link.q ? Json(*link.q) : Json(nullptr)},
           {"comm", LinkSpelling(link.model)},
           {"world_link", link.world_own},
           {"success",
            {{"physics", {{"rate", s.rate}, {"ci95", {s.ci_low, s.ci_high}}}},
             {"grid", {{"rate", g.rate}, {"ci95", {g.ci_low, g.ci_high}}}}}},
           {"episodes", s.episodes},
           {"contact", s.contact},
           {"separation", s.separation},
           {"water", s.water},
           {"stuck", s.stuck},
           {"timeout", s.timeout},
           {"swap_contacts", s.swap_contacts},
           {"closest_gap_median_m", s.closest_gap.median},
           {"mean_time_to_goal_s", s.successes > 0 ? Json(s.mean_time_to_goal) : Json(nullptr)}});
    }
    json.push_back({{"policy", physics.policies[p].name}, {"points", points}});
  }
  return json;
}

}  // namespace

std::vector<std::string> RunPhysicsWarnings(const GridAbstraction& problem,
                                            const RunPhysics& physics) {
  std::vector<std::string> warnings;
  if (auto noise_free = NoiseFreePhysicsWarning(problem)) warnings.push_back(*noise_free);
  for (size_t p = 0; p < physics.policies.size(); ++p) {
    std::vector<LinkFigures> links;
    for (size_t l = 0; l < physics.links.size(); ++l) {
      links.push_back(
          {physics.links[l].name, physics.policies[p].physics[l], physics.policies[p].grid[l]});
    }
    for (std::string& w :
         PolicyWarnings(physics.policies[p].name, links, problem.game.swaps_collide())) {
      warnings.push_back(std::move(w));
    }
  }
  return warnings;
}

void WriteRunMedia(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   RunPhysics& physics, const VideoFormat& format, VideoSelection selection,
                   int threads, const StageProgress& progress) {
  const SceneSpec scene = MakeScene(problem.physics);
  physics.video_format = format;
  spdlog::info("rendering heatmaps, plots and {} videos", ChosenVideos(physics, selection).size());
  WriteHeatmaps(output, problem, scene, physics);
  WritePlots(output, report, physics);
  WriteVideos(output, world, scene, physics, format, selection, threads, progress);
  output.Write("world.yaml", ReadFileText(world.source));
}

void WriteRunPages(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   const RunPhysics& physics) {
  Json json = ReportJson(report);
  json["command"] = "run";
  json["physics"] = PhysicsJson(physics);
  json["warnings"] = AllWarnings(report, physics);
  json["abstraction"] = AbstractionJson(problem);
  json["files"] = {{"heatmaps", FilesJson(physics.heatmaps)},
                   {"plots", FilesJson(physics.plots)},
                   {"videos", FilesJson(physics.videos)},
                   {"stills", FilesJson(physics.stills)},
                   {"records", FilesJson(physics.records)},
                   {"video_codec", physics.codec.empty() ? Json(nullptr) : Json(physics.codec)},
                   {"video_selection", VideoSelectionName(physics.video_selection)}};
  output.Write("report.json", json.dump(2) + "\n");
  output.Write("timings.json", TimingsJson(report, physics.total_seconds).dump(2) + "\n");
  output.Write("summary.md", SummaryText(world, report, physics));
  output.Write("index.html", IndexHtml(world, report, physics));
}

}  // namespace hush
