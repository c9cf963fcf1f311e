// The frames and pace of the videos a study writes.
#pragma once

namespace hush {

struct VideoFormat {
  int width = 960;  // px, even, 160..8192
  int height = 540;
  double fps = 30.0;
  double speed = 3.0;  // simulated seconds per second of video
};

}  // namespace hush
