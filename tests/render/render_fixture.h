// Shared helpers of the render tests: a small known world, hand-made
// episode records, and pixel checks.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/core.hpp>
#include <vector>

#include "render/colour.h"
#include "render/scene.h"

namespace hush::testing {

// A 4 x 4 m world cut into 4 x 4 cells: water in the top-left cell, a
// mountain in the bottom-right one, robots "a" (radius 0.4 m) and "b"
// (0.3 m) at (1.5, 1.5) and (2.5, 2.5), goals in the other corners.
inline SceneSpec KnownScene() {
  SceneSpec scene;
  scene.physics.bounds = {{0, 0}, {4, 4}};
  scene.physics.terrain = {{TerrainKind::kWater, Box{{0, 3}, {1, 4}}},
                           {TerrainKind::kMountain, Box{{3, 0}, {4, 1}}}};
  RobotSpec a, b;
  a.name = "a";
  a.radius = 0.4;
  a.start = {1.5, 1.5};
  b.name = "b";
  b.radius = 0.3;
  b.start = {2.5, 2.5};
  scene.physics.robots = {a, b};
  scene.goals = {Box{{3, 3}, {4, 4}}, Circle{{0.5, 0.5}, 0.3}};
  scene.grid = CellGrid{scene.physics.bounds, 4, 4};
  return scene;
}

// A record of `frames`, each a list of robot centres (m), at 60 Hz, a frame
// every step; one epoch at step 0 with `believed` (n x n) and `links`.
inline EpisodeRecord RecordOf(const std::vector<std::vector<Vec2>>& frames,
                              std::vector<Vec2> believed = {},
                              std::vector<std::uint8_t> links = {}) {
  EpisodeRecord record;
  record.robot_count = static_cast<int>(frames.front().size());
  record.step_duration = 1.0 / 60.0;
  record.frame_count = static_cast<int>(frames.size());
  for (const auto& frame : frames) {
    for (const Vec2& pose : frame) {
      record.poses.push_back(static_cast<float>(pose.x));
      record.poses.push_back(static_cast<float>(pose.y));
    }
  }
  if (!believed.empty()) record.epochs.push_back({0, 0, std::move(believed), std::move(links)});
  return record;
}

inline cv::Vec3b At(const cv::Mat& image, cv::Point2d pixel) {
  return image.at<cv::Vec3b>(static_cast<int>(pixel.y), static_cast<int>(pixel.x));
}

// Whether a BGR pixel is within `tolerance` of `colour` on every channel.
inline bool Near(cv::Vec3b pixel, Rgb colour, int tolerance = 4) {
  return std::abs(pixel[0] - colour.b) <= tolerance && std::abs(pixel[1] - colour.g) <= tolerance &&
         std::abs(pixel[2] - colour.r) <= tolerance;
}

inline ::testing::AssertionResult HasColour(const cv::Mat& image, cv::Point2d pixel, Rgb colour,
                                            int tolerance = 4) {
  const cv::Vec3b found = At(image, pixel);
  if (Near(found, colour, tolerance)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "pixel (" << pixel.x << ", " << pixel.y << ") is BGR (" << int{found[0]} << ", "
         << int{found[1]} << ", " << int{found[2]} << "), expected RGB (" << int{colour.r} << ", "
         << int{colour.g} << ", " << int{colour.b} << ")";
}

}  // namespace hush::testing
