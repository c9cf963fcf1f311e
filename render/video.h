// Videos and stills of recorded episodes. MP4 files through FFmpeg's
// libavcodec and libavformat: H.264 (libx264, High profile, yuv420p,
// 'avc1'), which browsers play; MPEG-4 Part 2 ('mp4v') only when H.264
// cannot be opened, with a logged warning. The index (moov) comes before the
// media data (the muxer's faststart), so playback starts before the whole
// file is loaded.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "render/scene.h"

namespace hush {

enum class VideoCodec { kH264, kMpeg4Part2 };
const char* ToString(VideoCodec codec);  // "h264 (avc1)", "mpeg4 part 2 (mp4v)"

// How H.264 is encoded. The defaults are a picture where the difference to
// the rendered frame is not visible (bench/RESULTS.md: PSNR, sizes, speed).
struct EncoderOptions {
  double crf = 23.0;                 // x264's constant rate factor, 0 (lossless) to 51
  const char* preset = "superfast";  // x264's speed preset (ultrafast .. placebo)
  // Encoder threads, >= 1. The bytes of a video depend on it (and only on
  // it and the frames): keep it fixed and run videos side by side instead.
  int threads = 1;
};

// An MP4 file being written: frames go to a temporary file beside `path`,
// renamed to `path` by Finish(); destroyed unfinished, it leaves nothing.
// The same frames with the same options give the same bytes.
class VideoEncoder {
 public:
  // Throws std::invalid_argument when `path` does not end in .mp4, fps is
  // outside (0, 240], the size is odd or below 16x16 px, or the options are
  // out of range; std::runtime_error naming the path when its directory
  // does not exist or neither codec can be opened there.
  VideoEncoder(const std::filesystem::path& path, cv::Size size, double fps,
               const EncoderOptions& options = {});
  ~VideoEncoder();
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  VideoCodec codec() const;
  int frames() const;  // written so far

  // Appends an 8-bit BGR frame of the encoder's size (else
  // std::invalid_argument); std::runtime_error naming the path when the
  // encoder or the file refuses it, std::logic_error after Finish().
  void Write(const cv::Mat& frame);
  // Encodes what is left, writes the index at the front, closes the file and
  // renames it into place. Throws std::runtime_error naming the path when
  // any of that fails (nothing is left then), std::logic_error when called
  // twice.
  void Finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct VideoOptions {
  double fps = 30.0;          // video frames per second
  double speed = 1.0;         // simulated seconds per second of video (> 0)
  double hold_seconds = 1.0;  // s of video the last frame of each episode stays (>= 0)
  EncoderOptions encoder{};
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
// `on_frame`, when set, is called after each video frame is encoded (for
// progress; VideoFrames gives their count beforehand).
VideoResult WriteEpisodeVideo(const std::filesystem::path& path, SceneRenderer& renderer,
                              const std::vector<VideoEpisode>& episodes,
                              const VideoOptions& options = {},
                              const std::function<void()>& on_frame = {});

// Frame `frame` of `record` as a PNG at `path` (temp + rename); throws what
// SceneRenderer::Render and WritePng throw.
void WriteFramePng(const std::filesystem::path& path, SceneRenderer& renderer,
                   const EpisodeRecord& record, int frame, const Caption& caption);

}  // namespace hush
