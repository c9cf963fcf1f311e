// Videos and stills of recorded episodes. MP4 files through OpenCV's
// VideoWriter (FFmpeg): H.264 ('avc1', yuv420p), which browsers play;
// MPEG-4 Part 2 ('mp4v') only when H.264 cannot be opened, with a logged
// warning. The index (moov) is moved to the front, so playback starts
// before the whole file is loaded.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "render/scene.h"

namespace hush {

enum class VideoCodec { kH264, kMpeg4Part2 };
const char* ToString(VideoCodec codec);  // "h264 (avc1)", "mpeg4 part 2 (mp4v)"

// An MP4 file being written: frames go to a temporary file beside `path`,
// renamed to `path` by Finish(); destroyed unfinished, it leaves nothing.
class VideoEncoder {
 public:
  // Throws std::invalid_argument when `path` does not end in .mp4, fps is
  // outside (0, 240], or the size is odd or below 16x16 px;
  // std::runtime_error naming the path when its directory does not exist or
  // neither codec can be opened there.
  VideoEncoder(const std::filesystem::path& path, cv::Size size, double fps);
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  VideoCodec codec() const;
  int frames() const;  // written so far

  // Appends an 8-bit BGR frame of the encoder's size (else std::invalid_argument).
  void Write(const cv::Mat& frame);
  // Closes the file, moves its index to the front (on failure: a logged
  // warning, the index stays last) and renames it into place
  // (std::runtime_error when the rename fails).
  void Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct VideoOptions {
  double fps = 30.0;          // video frames per second
  double speed = 1.0;         // simulated seconds per second of video (> 0)
  double hold_seconds = 1.0;  // s of video the last frame of each episode stays (>= 0)
};

// One episode of a video. `record` is not owned and must outlive the call.
struct VideoEpisode {
  const EpisodeRecord* record = nullptr;
  Caption caption{};
};

// The record frames that video frames show, in order: video frame k shows
// the recorded frame nearest (at or before) simulated time k * speed / fps,
// through the last frame, which then stays for hold_seconds * fps frames.
// Throws std::invalid_argument on bad options or an empty record.
std::vector<int> VideoFrames(const EpisodeRecord& record, const VideoOptions& options = {});

struct VideoResult {
  VideoCodec codec = VideoCodec::kH264;
  int frames = 0;  // video frames written
};

// Writes the episodes one after another into an MP4 at `path` (temp +
// rename), each frame by `renderer`. Throws std::invalid_argument on no
// episodes, a null record, or what VideoFrames, VideoEncoder and
// SceneRenderer::Render throw.
VideoResult WriteEpisodeVideo(const std::filesystem::path& path, SceneRenderer& renderer,
                              const std::vector<VideoEpisode>& episodes,
                              const VideoOptions& options = {});

// Frame `frame` of `record` as a PNG at `path` (temp + rename); throws what
// SceneRenderer::Render and WritePng throw.
void WriteFramePng(const std::filesystem::path& path, SceneRenderer& renderer,
                   const EpisodeRecord& record, int frame, const Caption& caption);

}  // namespace hush
