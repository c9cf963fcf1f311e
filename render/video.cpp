#include "render/video.h"

#include <spdlog/spdlog.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
}

#include <cmath>
#include <cstring>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <system_error>

#include "render/output_file.h"

namespace hush {
namespace {

// Owners of FFmpeg's objects.
struct OutputCloser {
  void operator()(AVFormatContext* context) const {
    if (context->pb != nullptr) avio_closep(&context->pb);
    avformat_free_context(context);
  }
};
struct CodecCloser {
  void operator()(AVCodecContext* context) const { avcodec_free_context(&context); }
};
struct FrameFreer {
  void operator()(AVFrame* frame) const { av_frame_free(&frame); }
};
struct PacketFreer {
  void operator()(AVPacket* packet) const { av_packet_free(&packet); }
};

// FFmpeg's words for an error code.
std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

bool KnownPreset(const char* preset) {
  if (preset == nullptr) return false;
  for (const char* known : {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium",
                            "slow", "slower", "veryslow", "placebo"}) {
    if (std::strcmp(preset, known) == 0) return true;
  }
  return false;
}

// libx264 and the muxer report at the info level on stderr; only errors are
// worth a line in hush's log.
void QuietLibav() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_ERROR); });
}

}  // namespace

const char* ToString(VideoCodec codec) {
  return codec == VideoCodec::kH264 ? "h264 (avc1)" : "mpeg4 part 2 (mp4v)";
}

struct VideoEncoder::Impl {
  std::filesystem::path path;
  std::filesystem::path partial;
  cv::Size size;
  VideoCodec codec = VideoCodec::kH264;
  int frames = 0;
  bool finished = false;
  std::unique_ptr<AVFormatContext, OutputCloser> output;
  std::unique_ptr<AVCodecContext, CodecCloser> encoder;
  AVStream* stream = nullptr;  // owned by output
  cv::Mat planar;              // the frame as yuv420p: Y rows, then U, then V
  std::unique_ptr<AVFrame, FrameFreer> picture;
  std::unique_ptr<AVPacket, PacketFreer> packet;

  // Unfinished (also when the constructor threw): the file closed and removed.
  ~Impl() {
    if (finished || partial.empty()) return;
    output.reset();
    std::error_code error;
    std::filesystem::remove(partial, error);
  }

  [[noreturn]] void Fail(const std::string& what, int code) const {
    throw std::runtime_error("video " + path.string() + ": " + what + " (" + AvError(code) + ")");
  }

  // The encoder of `candidate` opened on a fresh MP4 muxer writing to
  // `partial`, its header written; an empty string when done, else why not.
  std::string Open(VideoCodec candidate, double fps, const EncoderOptions& options) {
    output.reset();
    encoder.reset();
    const AVCodec* found = candidate == VideoCodec::kH264 ? avcodec_find_encoder_by_name("libx264")
                                                          : avcodec_find_encoder(AV_CODEC_ID_MPEG4);
    if (found == nullptr) return "no encoder in this FFmpeg";
    AVFormatContext* format = nullptr;
    if (const int code = avformat_alloc_output_context2(&format, nullptr, "mp4", partial.c_str());
        code < 0) {
      return "no MP4 muxer: " + AvError(code);
    }
    output.reset(format);
    encoder.reset(avcodec_alloc_context3(found));
    if (encoder == nullptr) return "out of memory";
    AVCodecContext& c = *encoder;
    c.width = size.width;
    c.height = size.height;
    c.pix_fmt = AV_PIX_FMT_YUV420P;
    c.framerate = av_d2q(fps, 100000);
    c.time_base = av_inv_q(c.framerate);
    c.thread_count = options.threads;
    // The matrix and range that the BGR to YUV conversion below uses.
    c.colorspace = AVCOL_SPC_SMPTE170M;
    c.color_range = AVCOL_RANGE_MPEG;
    if (output->oformat->flags & AVFMT_GLOBALHEADER) c.flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    AVDictionary* settings = nullptr;
    if (candidate == VideoCodec::kH264) {
      av_dict_set(&settings, "preset", options.preset, 0);
      av_dict_set(&settings, "profile", "high", 0);
      av_dict_set(&settings, "crf", std::to_string(options.crf).c_str(), 0);
    } else {
      c.flags |= AV_CODEC_FLAG_QSCALE;
      c.global_quality = FF_QP2LAMBDA * 3;
    }
    const int opened = avcodec_open2(&c, found, &settings);
    av_dict_free(&settings);
    if (opened < 0) return "cannot open the encoder: " + AvError(opened);
    stream = avformat_new_stream(format, nullptr);
    if (stream == nullptr) return "out of memory";
    if (const int code = avcodec_parameters_from_context(stream->codecpar, &c); code < 0) {
      return AvError(code);
    }
    stream->time_base = c.time_base;
    stream->avg_frame_rate = c.framerate;
    if (const int code = avio_open(&format->pb, partial.c_str(), AVIO_FLAG_WRITE); code < 0) {
      return "cannot create " + partial.string() + ": " + AvError(code);
    }
    // The index first: the muxer moves it there when the file is finished.
    AVDictionary* muxing = nullptr;
    av_dict_set(&muxing, "movflags", "+faststart", 0);
    const int header = avformat_write_header(format, &muxing);
    av_dict_free(&muxing);
    if (header < 0) return "cannot write the MP4 header: " + AvError(header);
    codec = candidate;
    return "";
  }

  // Every packet the encoder has ready, into the file.
  void Drain() {
    for (;;) {
      const int received = avcodec_receive_packet(encoder.get(), packet.get());
      if (received == AVERROR(EAGAIN) || received == AVERROR_EOF) return;
      if (received < 0) Fail("the encoder failed", received);
      av_packet_rescale_ts(packet.get(), encoder->time_base, stream->time_base);
      packet->stream_index = stream->index;
      if (const int code = av_interleaved_write_frame(output.get(), packet.get()); code < 0) {
        Fail("cannot write to " + partial.string(), code);
      }
    }
  }
};

VideoEncoder::VideoEncoder(const std::filesystem::path& path, cv::Size size, double fps,
                           const EncoderOptions& options)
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
  if (!(options.crf >= 0.0 && options.crf <= 51.0) || options.threads < 1 ||
      !KnownPreset(options.preset)) {
    throw std::invalid_argument(
        "video encoder options: crf in [0, 51], threads >= 1 and one of x264's presets "
        "(ultrafast .. placebo)");
  }
  const std::filesystem::path directory = path.parent_path();
  if (!directory.empty() && !std::filesystem::is_directory(directory)) {
    throw std::runtime_error("video " + path.string() + ": no directory " + directory.string());
  }
  QuietLibav();
  Impl& impl = *impl_;
  impl.path = path;
  impl.partial = PartialPath(path);
  impl.size = size;
  std::string problem = impl.Open(VideoCodec::kH264, fps, options);
  if (!problem.empty()) {
    spdlog::warn(
        "H.264 (libx264) cannot be opened ({}); writing {} as MPEG-4 Part 2 (mp4v), which some "
        "browsers do not play",
        problem, path.string());
    const std::string fallback = impl.Open(VideoCodec::kMpeg4Part2, fps, options);
    if (!fallback.empty()) {
      throw std::runtime_error("cannot open a video encoder for " + path.string() +
                               ": H.264: " + problem + "; MPEG-4 Part 2: " + fallback);
    }
  }
  impl.picture.reset(av_frame_alloc());
  impl.packet.reset(av_packet_alloc());
  if (impl.picture == nullptr || impl.packet == nullptr) {
    throw std::runtime_error("video " + path.string() + ": out of memory");
  }
  impl.picture->format = AV_PIX_FMT_YUV420P;
  impl.picture->width = size.width;
  impl.picture->height = size.height;
  if (const int code = av_frame_get_buffer(impl.picture.get(), 0); code < 0) {
    impl.Fail("no frame buffer", code);
  }
}

VideoEncoder::~VideoEncoder() = default;

VideoCodec VideoEncoder::codec() const { return impl_->codec; }
int VideoEncoder::frames() const { return impl_->frames; }

void VideoEncoder::Write(const cv::Mat& frame) {
  Impl& impl = *impl_;
  if (impl.finished) throw std::logic_error("video " + impl.path.string() + ": already finished");
  if (frame.type() != CV_8UC3 || frame.size() != impl.size) {
    throw std::invalid_argument("video frame of " + std::to_string(frame.cols) + "x" +
                                std::to_string(frame.rows) + " px (8-bit BGR expected, " +
                                std::to_string(impl.size.width) + "x" +
                                std::to_string(impl.size.height) + ")");
  }
  // The encoder may still hold the last picture: a buffer of its own then.
  if (const int code = av_frame_make_writable(impl.picture.get()); code < 0) {
    impl.Fail("no frame buffer", code);
  }
  // BGR to yuv420p (BT.601, limited range) by OpenCV's SIMD conversion,
  // twice as fast here as libswscale's; then into the encoder's planes.
  cv::cvtColor(frame, impl.planar, cv::COLOR_BGR2YUV_I420);
  const int w = impl.size.width, h = impl.size.height;
  const std::uint8_t* y = impl.planar.data;
  const std::uint8_t* planes[] = {y, y + w * h, y + w * h + (w / 2) * (h / 2)};
  const int strides[] = {w, w / 2, w / 2};
  av_image_copy(impl.picture->data, impl.picture->linesize, planes, strides, AV_PIX_FMT_YUV420P, w,
                h);
  impl.picture->pts = impl.frames;
  if (const int code = avcodec_send_frame(impl.encoder.get(), impl.picture.get()); code < 0) {
    impl.Fail("the encoder refused frame " + std::to_string(impl.frames), code);
  }
  impl.Drain();
  ++impl.frames;
}

void VideoEncoder::Finish() {
  Impl& impl = *impl_;
  if (impl.finished) throw std::logic_error("video " + impl.path.string() + ": already finished");
  if (const int code = avcodec_send_frame(impl.encoder.get(), nullptr); code < 0) {
    impl.Fail("the encoder cannot finish", code);
  }
  impl.Drain();
  // The trailer moves the index to the front (faststart) and closes the file.
  if (const int code = av_write_trailer(impl.output.get()); code < 0) {
    impl.Fail("cannot finish " + impl.partial.string(), code);
  }
  if (const int code = avio_closep(&impl.output->pb); code < 0) {
    impl.Fail("cannot close " + impl.partial.string(), code);
  }
  impl.output.reset();
  CommitPartial(impl.partial, impl.path);
  impl.finished = true;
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
                              const VideoOptions& options, const std::function<void()>& on_frame) {
  if (episodes.empty()) throw std::invalid_argument("video " + path.string() + ": no episodes");
  std::vector<std::vector<int>> frames;
  for (const VideoEpisode& episode : episodes) {
    if (episode.record == nullptr) throw std::invalid_argument("video episode without a record");
    CheckRecord(*episode.record, static_cast<int>(renderer.scene().physics.robots.size()));
    frames.push_back(VideoFrames(*episode.record, options));
  }
  VideoEncoder encoder(path, {renderer.options().width, renderer.options().height}, options.fps,
                       options.encoder);
  cv::Mat image;
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    int shown = -1;  // a held frame is rendered once
    for (const int frame : frames[e]) {
      if (frame != shown) renderer.Render(*episodes[e].record, frame, episodes[e].caption, image);
      shown = frame;
      encoder.Write(image);
      if (on_frame) on_frame();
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
