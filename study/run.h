// The main job (`hush run [WORLD]`): synthesizes pi_base and pi_MD,
// evaluates both on the grid and in the Box2D physics over the world's q
// list (and with full, no and the world's own communication), and writes one
// output directory: report.json, summary.md, the policies, heatmaps/,
// plots/, videos/, records/ (for RenderRun), the world file, and index.html,
// a page that shows it all offline. Also the videos of a run's saved
// records again (`hush render`).
#pragma once

#include <filesystem>
#include <optional>

#include "sim/world_file.h"
#include "study/settings.h"
#include "study/status.h"
#include "study/video_format.h"

namespace hush {

struct MainJobOptions {
  std::optional<std::filesystem::path> out;  // default runs/<world>-<timestamp>
  bool force = false;                        // write beside files hush did not write
  bool wait = false;                 // wait for another process writing out instead of refusing
  long long physics_episodes = 300;  // per policy and link
  std::optional<double> min_reach;   // pi_MD's constrained form, as SynthesizeOptions
  std::optional<double> min_reach_fraction;  // ... as a fraction of the maximum
  int threads = 0;  // 0: all cores; the figures and the files do not depend on it
  VideoFormat video;
  VideoSelection videos = VideoSelection::kAll;
  StageProgress progress;  // "slip calibration of ...", "physics episodes"
};

struct MainJobResult {
  Status status = Status::kDone;  // kFailed when no pi_MD was found (the output says so)
  std::filesystem::path out;      // the output directory written
  double seconds = 0.0;           // the whole job
};

// The main job on `world` (loaded, and possibly edited: its settings are
// the job's). Throws as SynthesizeAndEvaluate does, WorldError on a world
// the abstraction refuses, OutputError on a bad `out` (before any
// computation) and OutputWriteError on a failed write (the directory is then
// left as it was).
MainJobResult RunMainJob(const WorldSpec& world, const MainJobOptions& options);

struct RenderOptions {
  std::filesystem::path run;                 // a RunMainJob output directory
  std::optional<std::filesystem::path> out;  // default <run>-rendered
  bool force = false;
  bool wait = false;           // wait for another process writing out instead of refusing
  std::optional<int> episode;  // records/ index; empty: all
  std::optional<int> frame;    // a still PNG of this recorded frame instead of videos
  VideoFormat video;
};

// The videos of a run's saved records again, without simulating, into
// their own output directory (out, by default RUN-rendered). Throws
// std::invalid_argument for a directory that is not a run, or an episode or
// frame it does not have; OutputError on a bad out.
void RenderRun(const RenderOptions& options);

}  // namespace hush
