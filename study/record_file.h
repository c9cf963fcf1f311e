// Episode records on disk: what `hush run` saves so that `hush render` can
// draw an episode again without simulating it. One JSON file per episode:
// the caption parts, the record (poses, epochs with beliefs and links,
// events), all as EpisodeRecord holds them.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "sim/episode_record.h"

namespace hush {

struct SavedEpisode {
  std::string policy;         // pi_base | pi_MD
  std::string communication;  // as the run named it
  std::string outcome;        // ToString(ClosedLoopOutcome)
  EpisodeRecord record;
  // The stem of the episode's video ("video_pi_MD_none"), which `hush
  // render` names its video by too; records without one get
  // VideoStem(policy, communication).
  std::string video;
};

// "video_<policy>_<link>", each as a file name (FileName: letters and digits).
std::string VideoStem(const std::string& policy, const std::string& link);

nlohmann::json SavedEpisodeJson(const SavedEpisode& episode);

// Throws std::invalid_argument naming the file and what is malformed (a
// missing field, sizes that do not match, a non-finite pose).
SavedEpisode ReadSavedEpisode(const std::filesystem::path& path);

}  // namespace hush
