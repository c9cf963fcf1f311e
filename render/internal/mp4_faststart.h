// Moving an MP4's index (the moov atom) to the front, as FFmpeg's
// `-movflags +faststart` does, so that a browser starts playing before the
// whole file has arrived. OpenCV's VideoWriter writes the index last.
#pragma once

#include <filesystem>
#include <string>

namespace hush::internal {

// Remuxes `input` into `output` (packets copied, nothing re-encoded) with
// the index first. Returns an empty string when done, else what failed
// (`output` then may be partly written; the caller removes it).
std::string RemuxIndexFirst(const std::filesystem::path& input,
                            const std::filesystem::path& output);

}  // namespace hush::internal
