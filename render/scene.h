// SceneRenderer: frames of a continuous episode, drawn offscreen (OSMesa):
// the terrain's real shapes in the paper's colours (grass, mountain, water),
// the abstraction's grid lines, the goals (a flag in the robot's colour),
// each robot as a solid disc of its radius with its name and its trail, its
// imagined teammates as ghosts (EpochEntry::believed: a dashed ring in the
// imagining robot's colour around a diamond in the imagined one's), the link
// of every pair as the epoch's decision step saw it at the epoch's start (a
// solid line when up, dashed when down; with more than two robots also the
// team's link, up when every pair's is, which is what Algorithms 1 and 2
// see), the physics events (a cross where a robot hit water or another
// robot, drawn over everything else), and a title naming world, policy,
// communication and outcome. Name labels are placed so that they cover
// neither each other nor an event mark where there is room. Layout: the
// title across the top, the map on the left, a panel on the right with the
// time, the robots, the links and a legend of every kind of mark.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "abstraction/cell_grid.h"
#include "sim/episode_record.h"
#include "sim/physics_world.h"
#include "sim/world_file.h"

namespace hush {

// What a picture of a world shows that does not move.
struct SceneSpec {
  PhysicsSpec physics{};           // bounds, terrain, robots (names, radii)
  std::vector<Shape> goals{};      // goals[i]: robot i's goal region (Box or Circle); may be empty
  std::optional<CellGrid> grid{};  // the abstraction's cells; grid lines drawn when set
};

// The scene of a continuous world: its physics, goals and abstraction grid
// (abstraction.rows x abstraction.cols over the bounds).
SceneSpec MakeScene(const ContinuousSpec& world);

struct FrameOptions {
  int width = 1280;        // px, 160..8192
  int height = 720;        // px, 120..8192
  int samples = 4;         // anti-aliasing samples per pixel of the static layers, 1 (off)..16;
                           // moving parts are drawn once per pixel, with feathered edges
  bool grid_lines = true;  // the cells of SceneSpec::grid
  bool trails = true;      // each robot's path so far
  bool ghosts = true;      // imagined teammates
  bool links = true;       // link state of every pair
};

// The title of a frame; empty parts are left out.
struct Caption {
  std::string world{};          // world name
  std::string policy{};         // e.g. "pi_base", "pi_MD"
  std::string communication{};  // e.g. "full", "none", "bernoulli q = 0.5"
  std::string outcome{};        // e.g. "success", "contact at 7.2 s"
  friend bool operator==(const Caption&, const Caption&) = default;
};

class SceneRenderer {
 public:
  // Throws std::invalid_argument when the options are out of range, the
  // bounds are not a valid box, goals are given but not one per robot, or the
  // grid is invalid (CheckCellGrid); std::runtime_error when the offscreen
  // context or the font cannot be made.
  explicit SceneRenderer(SceneSpec scene, const FrameOptions& options = {});
  ~SceneRenderer();
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;

  const SceneSpec& scene() const;
  const FrameOptions& options() const;

  // Frame `frame` of `record` into `image` (8-bit BGR, height x width;
  // reallocated only when its size differs). Ghosts and links are those of
  // the last decision epoch begun by the frame's physics step. Throws
  // std::invalid_argument when the record does not match the scene (robot
  // count, pose or epoch sizes) or `frame` is outside [0, frame_count).
  void Render(const EpisodeRecord& record, int frame, const Caption& caption, cv::Mat& image);
  cv::Mat Render(const EpisodeRecord& record, int frame, const Caption& caption);

  // The boxes (px) of the robots' name labels in frame `frame`, robot by
  // robot: each beside its disc, covering no other label and no event mark
  // where the frame has room. Throws as Render does on a record that does
  // not fit.
  std::vector<cv::Rect2d> LabelBoxes(const EpisodeRecord& record, int frame) const;

  // Where a world point (m) lands in the frames (px, x right, y down), and
  // the map scale (px per m).
  cv::Point2d PixelOf(Vec2 point) const;
  double pixels_per_metre() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Throws std::invalid_argument, naming what differs, when `record` cannot be
// drawn over a scene of `robot_count` robots: its robot count, pose storage,
// step duration, frame spacing, or an epoch's believed or link sizes.
void CheckRecord(const EpisodeRecord& record, int robot_count);

}  // namespace hush
