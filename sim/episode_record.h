// EpisodeRecord: what a renderer reads back from a continuous episode. Plain
// data: robot poses at recorded physics steps (float pairs, compact), one
// entry per decision epoch with each robot's believed teammate positions and
// the link state of every pair, and the physics events.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sim/geometry.h"
#include "sim/physics_world.h"

namespace hush {

// Index of the unordered robot pair {i, j}, i != j, among the n (n - 1) / 2
// pairs ordered (0,1), (0,2), ..., (0,n-1), (1,2), ...
int PairIndex(int i, int j, int robot_count);
int PairCount(int robot_count);

// The team's link from every pair's (`links`, by PairIndex): up when every
// pair's is, always with one robot. This is the link the decision step of
// Algorithms 1 and 2 sees at an epoch's start.
bool TeamLinkUp(std::span<const std::uint8_t> links);

// One decision epoch, filled by the closed loop.
struct EpochEntry {
  int epoch = 0;          // 0-based decision epoch
  std::int64_t step = 0;  // physics step at which the epoch began
  // believed[i * n + j]: where robot i believes robot j is (m); for i == j,
  // robot i's own observed position.
  std::vector<Vec2> believed;
  // links[PairIndex(i, j, n)]: 1 when the pair's link was up at the epoch's
  // start, when the decision step ran (its team link: TeamLinkUp(links)).
  std::vector<std::uint8_t> links;
};

struct EpisodeRecord {
  int robot_count = 0;
  double step_duration = 0.0;   // s per physics step
  int frame_every = 1;          // a frame every k-th physics step
  std::int64_t first_step = 0;  // physics step of frame 0
  int frame_count = 0;
  // Frame f shows the world after FrameStep(f) physics steps; robot i's
  // centre is (poses[2 (f n + i)], poses[2 (f n + i) + 1]) in m.
  std::vector<float> poses;
  std::vector<EpochEntry> epochs;
  std::vector<PhysicsEvent> events;

  std::int64_t FrameStep(int frame) const { return first_step + std::int64_t{frame} * frame_every; }
  Vec2 Pose(int frame, int robot) const;
};

// A record of `world` with its current poses as frame 0; frames then every
// `frame_every` (>= 1, else std::invalid_argument) physics steps. Passing the
// most steps the episode may take reserves the pose storage once (memory is
// only touched as frames arrive; within it, growing never copies).
EpisodeRecord StartRecord(const PhysicsWorld& world, int frame_every = 1,
                          std::int64_t max_steps = 0);

// Call after each PhysicsWorld::Step(): appends a frame every frame_every
// steps after first_step, and the events found since the last call.
void RecordStep(const PhysicsWorld& world, EpisodeRecord& record);

}  // namespace hush
