#include "sim/episode_record.h"

#include <algorithm>
#include <stdexcept>

namespace hush {
namespace {

void AppendFrame(const PhysicsWorld& world, EpisodeRecord& record) {
  ++record.frame_count;
  for (int i = 0; i < world.robot_count(); ++i) {
    const Vec2 position = world.Position(RobotId{i});
    record.poses.push_back(static_cast<float>(position.x));
    record.poses.push_back(static_cast<float>(position.y));
  }
}

}  // namespace

int PairIndex(int i, int j, int robot_count) {
  if (j < i) std::swap(i, j);
  // Pairs before row i: (n - 1) + (n - 2) + ... + (n - i).
  return i * (2 * robot_count - i - 1) / 2 + (j - i - 1);
}

int PairCount(int robot_count) { return robot_count * (robot_count - 1) / 2; }

bool TeamLinkUp(std::span<const std::uint8_t> links) {
  return std::all_of(links.begin(), links.end(), [](std::uint8_t up) { return up != 0; });
}

Vec2 EpisodeRecord::Pose(int frame, int robot) const {
  const std::size_t k = 2 * (static_cast<std::size_t>(frame) * robot_count + robot);
  return {poses.at(k), poses.at(k + 1)};
}

EpisodeRecord StartRecord(const PhysicsWorld& world, int frame_every, std::int64_t max_steps) {
  if (frame_every < 1) throw std::invalid_argument("StartRecord: frame_every must be >= 1");
  EpisodeRecord record;
  const std::int64_t frames = 1 + std::max<std::int64_t>(max_steps, 0) / frame_every;
  record.poses.reserve(static_cast<std::size_t>(frames * 2 * world.robot_count()));
  record.robot_count = world.robot_count();
  record.step_duration = world.step_duration();
  record.frame_every = frame_every;
  record.first_step = world.step_count();
  AppendFrame(world, record);
  record.events = world.events();
  return record;
}

void RecordStep(const PhysicsWorld& world, EpisodeRecord& record) {
  if ((world.step_count() - record.first_step) % record.frame_every == 0) {
    AppendFrame(world, record);
  }
  const std::vector<PhysicsEvent>& events = world.events();
  record.events.insert(record.events.end(), events.begin() + record.events.size(), events.end());
}

}  // namespace hush
