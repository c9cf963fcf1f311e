// The frames and pace of the videos a study writes, and which it writes.
#pragma once

namespace hush {

struct VideoFormat {
  int width = 960;  // px, even, 160..8192
  int height = 540;
  double fps = 30.0;
  double speed = 3.0;  // simulated seconds per second of video
};

// Which videos the main job writes (each with its still).
enum class VideoSelection {
  kNone,  // none; the episodes' records are still saved (`hush render` draws them)
  kOne,   // pi_MD without communication (pi_base when there is no pi_MD)
  kAll,   // both policies with full, no and the world's own communication
};

}  // namespace hush
