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
};

nlohmann::json SavedEpisodeJson(const SavedEpisode& episode);

// Throws std::invalid_argument naming the file and what is malformed (a
// missing field, sizes that do not match, a non-finite pose).
SavedEpisode ReadSavedEpisode(const std::filesystem::path& path);

}  // namespace hush
