// What `hush run` measured and the files it writes from it: heatmaps, plots,
// videos and saved records (media), and report.json, timings.json,
// summary.md and index.html (pages).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "abstraction/link_model.h"
#include "planning/policy.h"
#include "render/heatmap.h"
#include "study/output_directory.h"
#include "study/record_file.h"
#include "study/report.h"
#include "study/settings.h"
#include "study/video_format.h"

namespace hush {

inline constexpr int kHeatmapEpisodes =
    50;  // recorded episodes per policy for the physics heatmaps

// A link of the run's table and plots.
struct RunLink {
  std::string name;         // full | none | q = 0.3 | the world's own: LinkDescription
  std::optional<double> q;  // the paper's q (full 0, none 1, Bernoulli q); unset: not on the
                            // success-versus-q plot
  LinkModel model;
  bool world_own = false;  // the world's own link (its communication section)
  bool recorded = false;   // episode 0 of each policy is recorded: video_<policy>_<file>.mp4
  std::string file{};      // recorded: full | none | the kind of the world's own (los, loss,
                           // bernoulli)
};

struct RunPolicy {
  std::string name;  // pi_base | pi_MD
  const Policy* policy = nullptr;
  std::vector<ClosedLoopStatistics> physics{};  // per RunPhysics::links
  // Per RunPhysics::links, one Monte Carlo run each, used by the table and
  // the plot alike: full, none and each q from the synthesis report, the
  // world's own link (when not one of those) run on the grid here.
  std::vector<SuccessEstimate> grid{};
  std::vector<EpisodeRecord> visits{};  // no-communication episodes, for heatmaps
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
  std::vector<std::string> stems;      // per episode: its files' stem, video_<policy>_<link file>
  std::vector<RunFile> heatmaps, plots, videos, stills, records;
  std::string codec;         // of the videos; empty when none were written
  VideoFormat video_format;  // their frames, for the page's layout
  VideoSelection video_selection = VideoSelection::kAll;
  std::vector<std::string> warnings;  // RunPhysicsWarnings; the synthesis' are the report's
  double synthesis_seconds = 0.0;
  double physics_seconds = 0.0;
  double total_seconds = 0.0;
};

// Robot `agent`'s occupancy x(s^i) per cell of the grid under `policy`:
// expected visits (and the end), numbered as problem.cells.
std::vector<double> CellOccupancy(const GridAbstraction& problem, const Policy& policy, int agent);

// Robot `agent`'s heatmap on `problem`: titled "<policy>, <robot>: <what>",
// its start and goal outlined, the abstraction's mountain and water cells
// drawn as terrain.
HeatmapOptions RobotHeatmap(const GridAbstraction& problem, int agent, const std::string& policy,
                            const std::string& what);

// The file name of that heatmap: heatmap_<policy>_<robot>_<side>.png, side
// grid or physics.
std::string HeatmapFileName(const GridAbstraction& problem, int agent, const std::string& policy,
                            const std::string& side);

// "none", "one", "all".
const char* VideoSelectionName(VideoSelection selection);

// heatmaps/, plots/, the videos of `selection` with their stills, every
// recorded episode's record, and world.yaml; fills the file lists. The
// videos are rendered and encoded side by side on up to `threads` threads
// (0: all cores), one renderer and one single-threaded encoder each, so
// their bytes do not depend on `threads`. Reports the video frames encoded
// to `progress` (stage "video frames").
void WriteRunMedia(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   RunPhysics& physics, const VideoFormat& format, VideoSelection selection,
                   int threads, const StageProgress& progress = {});

// The physics sweep's warnings (abstraction/physics_warnings.h): physics
// without disturbances beside a grid that slips, and per policy (listing its
// links) swap contacts above 1% of the episodes and physics success below
// the grid's beyond both intervals. Needs physics.policies[p].physics filled.
std::vector<std::string> RunPhysicsWarnings(const GridAbstraction& problem,
                                            const RunPhysics& physics);

// report.json, timings.json, summary.md and index.html; each shows every
// warning of the run (report.warnings, then physics.warnings): summary.md in
// a section after the title, index.html in a box at the top of the page.
void WriteRunPages(const OutputDirectory& output, const WorldSpec& world,
                   const GridAbstraction& problem, const SynthesisReport& report,
                   const RunPhysics& physics);

}  // namespace hush
