#include "render/colour.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace hush {

Rgb RobotColour(int index) {
  static constexpr std::array<Rgb, 8> kRobots{{{220, 30, 40},
                                               {130, 60, 200},
                                               {255, 130, 0},
                                               {230, 40, 150},
                                               {250, 215, 30},
                                               {40, 40, 40},
                                               {20, 200, 210},
                                               {250, 250, 250}}};
  return kRobots[static_cast<std::size_t>(std::max(index, 0)) % kRobots.size()];
}

Rgb Viridis(double t) {
  // matplotlib's viridis at t = 0, 1/8, ..., 1.
  static constexpr std::array<Rgb, 9> kStops{{{68, 1, 84},
                                              {71, 44, 122},
                                              {59, 81, 139},
                                              {44, 113, 142},
                                              {33, 144, 141},
                                              {39, 173, 129},
                                              {92, 200, 99},
                                              {170, 220, 50},
                                              {253, 231, 37}}};
  const double position = std::clamp(std::isnan(t) ? 0.0 : t, 0.0, 1.0) * (kStops.size() - 1);
  const auto low = std::min(static_cast<std::size_t>(position), kStops.size() - 2);
  const double f = position - static_cast<double>(low);
  auto mix = [f](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + f * (b - a)));
  };
  const Rgb a = kStops[low], b = kStops[low + 1];
  return {mix(a.r, b.r), mix(a.g, b.g), mix(a.b, b.b)};
}

}  // namespace hush
