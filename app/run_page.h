// What `hush run` measured and the files it writes from it: heatmaps, plots,
// videos and saved records (media), and report.json, timings.json,
// summary.md and index.html (pages).
#pragma once

#include <string>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "abstraction/link_model.h"
#include "app/output_directory.h"
#include "app/record_file.h"
#include "app/report.h"
#include "app/run.h"
#include "planning/policy.h"

namespace hush {

inline constexpr int kHeatmapEpisodes =
    50;  // recorded episodes per policy for the physics heatmaps

struct RunLink {
  std::string name;  // full | none | q = 0.3
  double q = 0.0;    // probability that the link is down at an epoch
  LinkModel model;
};

struct RunPolicy {
  std::string name;  // pi_base | pi_MD
  const Policy* policy = nullptr;
  std::vector<ClosedLoopStatistics> physics;  // per RunPhysics::links
  std::vector<EpisodeRecord> visits;          // no-communication episodes, for heatmaps
};

// A file of the run with its caption.
struct RunFile {
  std::string caption;
  std::string path;  // relative to the run directory
};

struct RunPhysics {
  std::vector<RunLink> links;
  std::vector<RunPolicy> policies;
  std::vector<SavedEpisode> episodes;  // recorded for the videos
  std::vector<RunFile> heatmaps, plots, videos, stills, records;
  std::string codec;                  // of the videos
  std::vector<std::string> warnings;  // RunPhysicsWarnings; the synthesis' are the report's
  double synthesis_seconds = 0.0;
  double physics_seconds = 0.0;
  double total_seconds = 0.0;
};

// Robot `agent`'s occupancy x(s^i) per cell of the grid under `policy`:
// expected visits (and the end), numbered as problem.cells.
std::vector<double> CellOccupancy(const GridAbstraction& problem, const Policy& policy, int agent);

// `text` as a file name: every character but letters and digits made '_'.
std::string FileName(std::string text);

// heatmaps/, plots/, videos/, records/ and world.yaml; fills the file lists.
void WriteRunMedia(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   RunPhysics& physics, const RunOptions& options);

// The physics sweep's warnings (abstraction/physics_warnings.h): physics
// without disturbances beside a grid that slips, and per policy (listing its
// links) swap contacts above 1% of the episodes and physics success below
// the grid's beyond both intervals. Needs physics.policies[p].physics filled.
std::vector<std::string> RunPhysicsWarnings(const GridAbstraction& problem,
                                            const SynthesisReport& report,
                                            const RunPhysics& physics);

// report.json, timings.json, summary.md and index.html; each shows every
// warning of the run (report.warnings, then physics.warnings): summary.md in
// a section after the title, index.html in a box at the top of the page.
void WriteRunPages(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   const RunPhysics& physics);

}  // namespace hush
