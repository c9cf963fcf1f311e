// RunOptions: the settings of `hush run`, the main job (app/run.h). In a
// header of their own so that the pages and media the job writes
// (app/run_page.h) read them without including the job that calls them.
#pragma once

#include <filesystem>
#include <optional>

#include "app/settings.h"

namespace hush {

struct RunOptions {
  std::filesystem::path world = "worlds/paper_two_agent.yaml";
  std::optional<std::filesystem::path> out;  // default runs/<world>-<timestamp>
  bool force = false;
  bool quiet = false;                // no progress bars
  SettingOverrides overrides;        // --seed, --episodes (grid), --iterations, ...
  long long physics_episodes = 300;  // per policy and link
  int threads = 0;
  int width = 960;  // video frames, px (even)
  int height = 540;
  double fps = 30.0;
  double speed = 3.0;  // simulated seconds per second of video
};

}  // namespace hush
