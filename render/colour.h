// Colours of hush's pictures: the terrain as in the paper's figure (grass,
// mountain, water), one colour per robot, and the viridis colour map of the
// heatmaps. 8-bit sRGB; alpha in [0, 1] where a colour is translucent.
#pragma once

#include <cstdint>

namespace hush {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend constexpr bool operator==(Rgb, Rgb) = default;
};

inline constexpr Rgb kGrassColour{150, 200, 112};
inline constexpr Rgb kMountainColour{140, 110, 82};
inline constexpr Rgb kWaterColour{72, 140, 222};

// Robot `index` (>= 0; wraps after 8): red, purple, orange, magenta, yellow,
// near-black, cyan, white; none of them grass, mountain or water.
Rgb RobotColour(int index);

// Viridis (perceptually uniform, dark purple at 0 to yellow at 1) at `t`,
// clamped to [0, 1]; linear between 9 sampled stops of the matplotlib map.
// Its luminance grows with t.
Rgb Viridis(double t);

}  // namespace hush
