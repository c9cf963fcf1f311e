// `hush run [WORLD]`: the main job. Synthesizes pi_base and pi_MD, evaluates
// both on the grid and in the Box2D physics over the world's q list (and with
// full and no communication), and writes one output directory: report.json,
// summary.md, the policies, heatmaps/, plots/, videos/, records/ (for `hush
// render`), the world file, and index.html, a page that shows it all offline.
#pragma once

#include <filesystem>
#include <optional>

#include "app/run_options.h"

namespace hush {

// Returns the exit code (1 when no pi_MD was found). Throws as `hush
// synthesize` does; OutputError on a bad --out before any computation.
int RunRun(const RunOptions& options);

struct RenderOptions {
  std::filesystem::path run;                 // a `hush run` output directory
  std::optional<std::filesystem::path> out;  // default <run>-rendered
  bool force = false;
  std::optional<int> episode;  // records/ index; empty: all
  std::optional<int> frame;    // a still PNG of this recorded frame instead of videos
  int width = 960;
  int height = 540;
  double fps = 30.0;
  double speed = 3.0;
};

// `hush render RUN_DIR [--episode K]`: the videos of a run's saved records
// again, without simulating, into their own output directory (--out, by
// default RUN_DIR-rendered). Exit code 0; 2 for a directory that is not a run.
int RunRender(const RenderOptions& options);

}  // namespace hush
