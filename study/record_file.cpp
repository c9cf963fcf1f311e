#include "study/record_file.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

#include "study/output_directory.h"

namespace hush {
namespace {

using Json = nlohmann::json;

Json EpochJson(const EpochEntry& e) {
  std::vector<double> believed;
  for (const Vec2& p : e.believed) {
    believed.push_back(p.x);
    believed.push_back(p.y);
  }
  return {{"epoch", e.epoch}, {"step", e.step}, {"believed", believed}, {"links", e.links}};
}

Json EventJson(const PhysicsEvent& e) {
  return {{"kind", static_cast<int>(e.kind)},
          {"time", e.time},
          {"step", e.step},
          {"robot", e.robot.index},
          {"other", e.other.index},
          {"terrain", e.terrain},
          {"position", {e.position.x, e.position.y}}};
}

std::vector<Vec2> Points(const std::vector<double>& xy) {
  std::vector<Vec2> points;
  for (size_t k = 0; k + 1 < xy.size(); k += 2) points.push_back({xy[k], xy[k + 1]});
  return points;
}

EpisodeRecord RecordOf(const Json& j) {
  EpisodeRecord r;
  r.robot_count = j.at("robot_count").get<int>();
  r.step_duration = j.at("step_duration").get<double>();
  r.frame_every = j.at("frame_every").get<int>();
  r.first_step = j.at("first_step").get<std::int64_t>();
  r.frame_count = j.at("frame_count").get<int>();
  r.poses = j.at("poses").get<std::vector<float>>();
  for (const Json& e : j.at("epochs")) {
    r.epochs.push_back({e.at("epoch").get<int>(), e.at("step").get<std::int64_t>(),
                        Points(e.at("believed").get<std::vector<double>>()),
                        e.at("links").get<std::vector<std::uint8_t>>()});
  }
  for (const Json& e : j.at("events")) {
    PhysicsEvent event;
    event.kind = static_cast<EventKind>(e.at("kind").get<int>());
    event.time = e.at("time").get<double>();
    event.step = e.at("step").get<std::int64_t>();
    event.robot = {e.at("robot").get<int>()};
    event.other = {e.at("other").get<int>()};
    event.terrain = e.at("terrain").get<int>();
    event.position = {e.at("position").at(0).get<double>(), e.at("position").at(1).get<double>()};
    r.events.push_back(event);
  }
  return r;
}

void CheckRecordSizes(const EpisodeRecord& r) {
  if (r.robot_count < 1 || r.robot_count > 8 || r.frame_every < 1 || r.frame_count < 1 ||
      !(r.step_duration > 0.0) ||
      r.poses.size() != 2 * static_cast<size_t>(r.frame_count) * r.robot_count) {
    throw std::invalid_argument("the record's sizes do not match its robot and frame counts");
  }
  for (float v : r.poses) {
    if (!std::isfinite(v)) throw std::invalid_argument("a pose is not finite");
  }
  const size_t n = static_cast<size_t>(r.robot_count);
  for (const EpochEntry& e : r.epochs) {
    if (e.believed.size() != n * n || e.links.size() != n * (n - 1) / 2) {
      throw std::invalid_argument("epoch " + std::to_string(e.epoch) +
                                  " does not hold one belief per robot pair");
    }
  }
}

}  // namespace

nlohmann::json SavedEpisodeJson(const SavedEpisode& episode) {
  const EpisodeRecord& r = episode.record;
  Json epochs = Json::array(), events = Json::array();
  for (const EpochEntry& e : r.epochs) epochs.push_back(EpochJson(e));
  for (const PhysicsEvent& e : r.events) events.push_back(EventJson(e));
  return {{"policy", episode.policy},
          {"communication", episode.communication},
          {"outcome", episode.outcome},
          {"video", episode.video},
          {"record",
           {{"robot_count", r.robot_count},
            {"step_duration", r.step_duration},
            {"frame_every", r.frame_every},
            {"first_step", r.first_step},
            {"frame_count", r.frame_count},
            {"poses", r.poses},
            {"epochs", epochs},
            {"events", events}}}};
}

std::string VideoStem(const std::string& policy, const std::string& link) {
  return "video_" + FileName(policy + "_" + link);
}

SavedEpisode ReadSavedEpisode(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path.string() + ": cannot be read");
  try {
    const Json j = Json::parse(in);
    SavedEpisode episode{j.at("policy").get<std::string>(),
                         j.at("communication").get<std::string>(),
                         j.at("outcome").get<std::string>(), RecordOf(j.at("record")), ""};
    episode.video = j.contains("video") ? j.at("video").get<std::string>()
                                        : VideoStem(episode.policy, episode.communication);
    CheckRecordSizes(episode.record);
    return episode;
  } catch (const Json::exception& e) {
    throw std::invalid_argument(path.string() + ": not an episode record: " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path.string() + ": " + e.what());
  }
}

}  // namespace hush
