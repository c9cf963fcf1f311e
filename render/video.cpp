#include "render/video.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "render/internal/mp4_faststart.h"
#include "render/output_file.h"

namespace hush {

const char* ToString(VideoCodec codec) {
  return codec == VideoCodec::kH264 ? "h264 (avc1)" : "mpeg4 part 2 (mp4v)";
}

struct VideoEncoder::Impl {
  std::filesystem::path path;
  std::filesystem::path partial;
  cv::Size size;
  cv::VideoWriter writer;
  VideoCodec codec = VideoCodec::kH264;
  int frames = 0;
  bool finished = false;

  bool Open(VideoCodec candidate, double fps) {
    const int fourcc = candidate == VideoCodec::kH264 ? cv::VideoWriter::fourcc('a', 'v', 'c', '1')
                                                      : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
    try {
      writer.open(partial.string(), cv::CAP_FFMPEG, fourcc, fps, size, true);
    } catch (const cv::Exception&) {
      return false;
    }
    codec = candidate;
    return writer.isOpened();
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, cv::Size size, double fps)
    : impl_(std::make_unique<Impl>()) {
  if (path.extension() != ".mp4") {
    throw std::invalid_argument("video " + path.string() + " does not end in .mp4");
  }
  if (!(fps > 0.0 && fps <= 240.0)) {
    throw std::invalid_argument("video fps " + std::to_string(fps) + " outside (0, 240]");
  }
  if (size.width < 16 || size.height < 16 || size.width % 2 != 0 || size.height % 2 != 0) {
    throw std::invalid_argument("video frame size " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) +
                                " px: H.264 needs even sizes of at least 16x16");
  }
  const std::filesystem::path directory = path.parent_path();
  if (!directory.empty() && !std::filesystem::is_directory(directory)) {
    throw std::runtime_error("video " + path.string() + ": no directory " + directory.string());
  }
  impl_->path = path;
  impl_->partial = PartialPath(path);
  impl_->size = size;
  if (impl_->Open(VideoCodec::kH264, fps)) return;
  spdlog::warn(
      "H.264 (avc1) is not available to OpenCV's FFmpeg; writing {} as MPEG-4 Part 2 "
      "(mp4v), which some browsers do not play",
      path.string());
  if (!impl_->Open(VideoCodec::kMpeg4Part2, fps)) {
    throw std::runtime_error("cannot open a video writer (avc1 or mp4v) for " + path.string());
  }
}

VideoEncoder::~VideoEncoder() {
  if (impl_->finished) return;
  impl_->writer.release();
  std::error_code error;
  std::filesystem::remove(impl_->partial, error);
}

VideoCodec VideoEncoder::codec() const { return impl_->codec; }
int VideoEncoder::frames() const { return impl_->frames; }

void VideoEncoder::Write(const cv::Mat& frame) {
  if (frame.type() != CV_8UC3 || frame.size() != impl_->size) {
    throw std::invalid_argument("video frame of " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + " px (8-bit BGR expected, " +
                                std::to_string(impl_->size.width) + "x" +
                                std::to_string(impl_->size.height) + ")");
  }
  impl_->writer.write(frame);
  ++impl_->frames;
}

void VideoEncoder::Finish() {
  impl_->writer.release();
  // The index first, for browsers; should that fail, the file as written.
  std::filesystem::path indexed = impl_->partial;
  indexed.replace_extension(".indexed.mp4");
  const std::string problem = internal::RemuxIndexFirst(impl_->partial, indexed);
  std::error_code error;
  if (problem.empty()) {
    std::filesystem::rename(indexed, impl_->partial, error);
  } else {
    spdlog::warn("{}: could not move the MP4 index to the front ({}); kept it at the end",
                 impl_->path.string(), problem);
  }
  std::filesystem::remove(indexed, error);
  CommitPartial(impl_->partial, impl_->path);
  impl_->finished = true;
}

std::vector<int> VideoFrames(const EpisodeRecord& record, const VideoOptions& options) {
  if (!(options.fps > 0.0) || !(options.speed > 0.0) || !(options.hold_seconds >= 0.0)) {
    throw std::invalid_argument("video options: fps and speed must be > 0, hold_seconds >= 0");
  }
  if (record.frame_count < 1 || !(record.step_duration > 0.0) || record.frame_every < 1) {
    throw std::invalid_argument("episode record without frames");
  }
  const double frame_seconds = record.step_duration * record.frame_every;
  const double duration = frame_seconds * (record.frame_count - 1);
  const double step = options.speed / options.fps;  // simulated s per video frame
  std::vector<int> frames;
  for (long long k = 0; k * step <= duration + 1e-9; ++k) {
    const auto frame = static_cast<int>(std::floor(k * step / frame_seconds + 1e-9));
    frames.push_back(std::min(frame, record.frame_count - 1));
  }
  if (frames.back() != record.frame_count - 1) frames.push_back(record.frame_count - 1);
  const auto hold = static_cast<long long>(std::lround(options.hold_seconds * options.fps));
  frames.insert(frames.end(), static_cast<std::size_t>(hold), record.frame_count - 1);
  return frames;
}

VideoResult WriteEpisodeVideo(const std::filesystem::path& path, SceneRenderer& renderer,
                              const std::vector<VideoEpisode>& episodes,
                              const VideoOptions& options) {
  if (episodes.empty()) throw std::invalid_argument("video " + path.string() + ": no episodes");
  std::vector<std::vector<int>> frames;
  for (const VideoEpisode& episode : episodes) {
    if (episode.record == nullptr) throw std::invalid_argument("video episode without a record");
    CheckRecord(*episode.record, static_cast<int>(renderer.scene().physics.robots.size()));
    frames.push_back(VideoFrames(*episode.record, options));
  }
  VideoEncoder encoder(path, {renderer.options().width, renderer.options().height}, options.fps);
  cv::Mat image;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    int shown = -1;  // a held frame is rendered once
    for (const int frame : frames[e]) {
      if (frame != shown) renderer.Render(*episodes[e].record, frame, episodes[e].caption, image);
      shown = frame;
      encoder.Write(image);
    }
  }
  encoder.Finish();
  return {encoder.codec(), encoder.frames()};
}

void WriteFramePng(const std::filesystem::path& path, SceneRenderer& renderer,
                   const EpisodeRecord& record, int frame, const Caption& caption) {
  WritePng(path, renderer.Render(record, frame, caption));
}

}  // namespace hush
