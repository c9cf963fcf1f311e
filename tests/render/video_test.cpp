#include "render/video.h"

#include <gtest/gtest.h>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/fixture.h"
#include "tests/render/render_fixture.h"

namespace hush {
namespace {

using testing::KnownScene;
using testing::RecordOf;
using testing::TempDir;

// n frames of robot a moving right at 1 m/s (60 Hz), b still.
EpisodeRecord Moving(int frames) {
  std::vector<std::vector<Vec2>> poses;
  for (int f = 0; f < frames; ++f) poses.push_back({{1.0 + f / 60.0, 1.5}, {2.5, 2.5}});
  return RecordOf(poses);
}

TEST(VideoFrames, SampleTheRecordAtTheVideoRateThenHold) {
  // 61 frames = 1 s; at 30 fps every second frame, 31 of them, then 15 held.
  const std::vector<int> frames = VideoFrames(Moving(61), {.fps = 30, .hold_seconds = 0.5});
  ASSERT_EQ(frames.size(), 31u + 15u);
  EXPECT_EQ(frames[0], 0);
  EXPECT_EQ(frames[1], 2);
  EXPECT_EQ(frames[30], 60);
  EXPECT_EQ(frames.back(), 60);
  // Twice the speed: half the frames.
  EXPECT_EQ(VideoFrames(Moving(61), {.fps = 30, .speed = 2, .hold_seconds = 0}).size(), 16u);
  EXPECT_THROW(VideoFrames(Moving(61), {.fps = 0}), std::invalid_argument);
  EXPECT_THROW(VideoFrames(EpisodeRecord{}, {}), std::invalid_argument);
}

// What an MP4 holds, read back with FFmpeg's demuxer and decoder: its video
// stream's codec, tag, profile, pixel format, size and frame count, and
// every frame decoded to 8-bit BGR (the encoder's BT.601 limited range).
struct DecodedVideo {
  AVCodecID codec = AV_CODEC_ID_NONE;
  std::string tag;  // the sample entry's four characters, e.g. "avc1"
  int profile = FF_PROFILE_UNKNOWN;
  AVPixelFormat pixel_format = AV_PIX_FMT_NONE;
  int width = 0, height = 0;
  std::int64_t stream_frames = 0;  // as the index counts them
  std::vector<cv::Mat> frames;
};

DecodedVideo Decode(const std::filesystem::path& path) {
  DecodedVideo video;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0) {
    ADD_FAILURE() << "cannot open " << path;
    return video;
  }
  avformat_find_stream_info(format, nullptr);
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  const AVCodecParameters* parameters = format->streams[index]->codecpar;
  video.codec = parameters->codec_id;
  for (int k = 0; k < 4; ++k) video.tag += static_cast<char>(parameters->codec_tag >> (8 * k));
  video.profile = parameters->profile;
  video.pixel_format = static_cast<AVPixelFormat>(parameters->format);
  video.width = parameters->width;
  video.height = parameters->height;
  video.stream_frames = format->streams[index]->nb_frames;
  AVCodecContext* decoder = avcodec_alloc_context3(avcodec_find_decoder(parameters->codec_id));
  avcodec_parameters_to_context(decoder, parameters);
  decoder->thread_count = 1;
  EXPECT_EQ(avcodec_open2(decoder, decoder->codec, nullptr), 0);
  SwsContext* scaler =
      sws_getContext(video.width, video.height, video.pixel_format, video.width, video.height,
                     AV_PIX_FMT_BGR24, SWS_POINT, nullptr, nullptr, nullptr);
  AVPacket* packet = av_packet_alloc();
  AVFrame* frame = av_frame_alloc();
  auto receive = [&] {
    while (avcodec_receive_frame(decoder, frame) == 0) {
      cv::Mat bgr(video.height, video.width, CV_8UC3);
      std::uint8_t* planes[] = {bgr.data};
      const int strides[] = {static_cast<int>(bgr.step[0])};
      sws_scale(scaler, frame->data, frame->linesize, 0, video.height, planes, strides);
      video.frames.push_back(bgr);
    }
  };
  while (av_read_frame(format, packet) >= 0) {
    if (packet->stream_index == index) avcodec_send_packet(decoder, packet);
    av_packet_unref(packet);
    receive();
  }
  avcodec_send_packet(decoder, nullptr);
  receive();
  av_frame_free(&frame);
  av_packet_free(&packet);
  sws_freeContext(scaler);
  avcodec_free_context(&decoder);
  avformat_close_input(&format);
  return video;
}

std::string FileBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The types of the top-level atoms of an MP4 file, in order.
std::vector<std::string> TopLevelAtoms(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> atoms;
  unsigned char header[8];
  std::uint64_t at = 0;
  while (in.seekg(static_cast<std::streamoff>(at)) && in.read(reinterpret_cast<char*>(header), 8)) {
    const std::uint64_t size =
        (std::uint64_t{header[0]} << 24) | (header[1] << 16) | (header[2] << 8) | header[3];
    atoms.emplace_back(reinterpret_cast<char*>(header + 4), 4);
    if (size < 8) break;
    at += size;
  }
  return atoms;
}

TEST(WriteEpisodeVideo, ReopensWithItsFramesSizeAndCodec) {
  const TempDir dir;
  SceneRenderer renderer(KnownScene(), {.width = 320, .height = 240});
  const EpisodeRecord first = Moving(61), second = Moving(31);
  const VideoOptions options{.fps = 30, .hold_seconds = 0.2};
  const VideoResult result =
      WriteEpisodeVideo(dir.path() / "two.mp4", renderer,
                        {{&first, {"w", "p", "full", "success"}}, {&second, {}}}, options);
  const auto expected = VideoFrames(first, options).size() + VideoFrames(second, options).size();
  EXPECT_EQ(result.frames, static_cast<int>(expected));
  // Debian's FFmpeg has libx264: H.264 it is, what browsers play, High
  // profile and 4:2:0 (the profile and pixel format browsers decode).
  EXPECT_EQ(result.codec, VideoCodec::kH264);
  const DecodedVideo video = Decode(dir.path() / "two.mp4");
  EXPECT_EQ(video.codec, AV_CODEC_ID_H264);
  EXPECT_EQ(video.tag, "avc1");
  EXPECT_EQ(video.profile, FF_PROFILE_H264_HIGH);
  EXPECT_EQ(video.pixel_format, AV_PIX_FMT_YUV420P);
  EXPECT_EQ(video.width, 320);
  EXPECT_EQ(video.height, 240);
  EXPECT_EQ(video.stream_frames, static_cast<std::int64_t>(expected));
  EXPECT_EQ(video.frames.size(), expected);
  // The index before the media data, for browsers.
  const std::vector<std::string> atoms = TopLevelAtoms(dir.path() / "two.mp4");
  const auto moov = std::find(atoms.begin(), atoms.end(), "moov");
  const auto mdat = std::find(atoms.begin(), atoms.end(), "mdat");
  ASSERT_NE(moov, atoms.end());
  ASSERT_NE(mdat, atoms.end());
  EXPECT_LT(moov - atoms.begin(), mdat - atoms.begin());
  // Only the video is left in the directory: no temporary file.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);
}

// The least PSNR of a decoded frame against the rendered one. On these
// 640x360 frames of sharp coloured edges 4:2:0 chroma alone costs most of
// it (a round trip through yuv420p without encoding: about 34 dB); the
// defaults (CRF 23, superfast) give 33.3 dB or more.
constexpr double kLeastPsnr = 32.0;

TEST(WriteEpisodeVideo, DecodedFramesAreCloseToTheRenderedOnes) {
  const TempDir dir;
  SceneRenderer renderer(KnownScene(), {.width = 640, .height = 360});
  const std::vector<Vec2> believed{{1.5, 1.5}, {0.5, 2.5}, {3.0, 1.5}, {2.5, 2.0}};
  std::vector<std::vector<Vec2>> poses;
  for (int f = 0; f < 91; ++f) poses.push_back({{1.0 + f / 60.0, 1.5}, {2.5, 2.5 - f / 90.0}});
  const EpisodeRecord record = RecordOf(poses, believed, {0});
  const Caption caption{"world", "pi_MD", "none", "success"};
  const VideoOptions options{.fps = 30, .hold_seconds = 0.2};
  WriteEpisodeVideo(dir.path() / "v.mp4", renderer, {{&record, caption}}, options);
  const std::vector<int> shown = VideoFrames(record, options);
  const DecodedVideo video = Decode(dir.path() / "v.mp4");
  ASSERT_EQ(video.frames.size(), shown.size());
  double least = 1e9;
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const double psnr = cv::PSNR(video.frames[k], renderer.Render(record, shown[k], caption));
    EXPECT_GT(psnr, kLeastPsnr) << "video frame " << k;
    least = std::min(least, psnr);
  }
  // Not some other frame of the episode: the robot moved by more than the noise.
  EXPECT_LT(cv::PSNR(video.frames.front(), renderer.Render(record, shown.back(), caption)),
            least - 3.0);
  RecordProperty("least_psnr_db", std::to_string(least));
}

TEST(VideoEncoder, SameFramesSameBytes) {
  const TempDir dir;
  SceneRenderer renderer(KnownScene(), {.width = 320, .height = 240});
  const EpisodeRecord record = Moving(61);
  for (const int threads : {1, 2}) {
    const VideoOptions options{.fps = 30, .encoder = {.threads = threads}};
    const std::string name = "t" + std::to_string(threads);
    WriteEpisodeVideo(dir.path() / (name + "a.mp4"), renderer, {{&record, {"w"}}}, options);
    WriteEpisodeVideo(dir.path() / (name + "b.mp4"), renderer, {{&record, {"w"}}}, options);
    const std::string a = FileBytes(dir.path() / (name + "a.mp4"));
    EXPECT_GT(a.size(), 1000u);
    EXPECT_EQ(a, FileBytes(dir.path() / (name + "b.mp4"))) << threads << " encoder threads";
  }
}

TEST(WriteEpisodeVideo, RefusesBadInputAndLeavesNothing) {
  const TempDir dir;
  SceneRenderer renderer(KnownScene(), {.width = 320, .height = 240});
  const EpisodeRecord record = Moving(5);
  EXPECT_THROW(WriteEpisodeVideo(dir.path() / "v.mp4", renderer, {}), std::invalid_argument);
  EXPECT_THROW(WriteEpisodeVideo(dir.path() / "v.avi", renderer, {{&record, {}}}),
               std::invalid_argument);
  EXPECT_THROW(WriteEpisodeVideo(dir.path() / "no" / "such" / "v.mp4", renderer, {{&record, {}}}),
               std::runtime_error);
  const EpisodeRecord one_robot = RecordOf({{{1, 1}}});
  EXPECT_THROW(WriteEpisodeVideo(dir.path() / "v.mp4", renderer, {{&one_robot, {}}}),
               std::invalid_argument);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 0);
}

TEST(VideoEncoder, UnfinishedLeavesNoFile) {
  const TempDir dir;
  {
    VideoEncoder encoder(dir.path() / "v.mp4", {64, 48}, 30);
    encoder.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)));
    EXPECT_THROW(encoder.Write(cv::Mat(10, 10, CV_8UC3)), std::invalid_argument);
  }
  EXPECT_THROW(VideoEncoder(dir.path() / "odd.mp4", {65, 48}, 30), std::invalid_argument);
  EXPECT_THROW(VideoEncoder(dir.path() / "fast.mp4", {64, 48}, 1000), std::invalid_argument);
  EXPECT_THROW(VideoEncoder(dir.path() / "crf.mp4", {64, 48}, 30, {.crf = 52}),
               std::invalid_argument);
  EXPECT_THROW(VideoEncoder(dir.path() / "t.mp4", {64, 48}, 30, {.threads = 0}),
               std::invalid_argument);
  EXPECT_THROW(VideoEncoder(dir.path() / "p.mp4", {64, 48}, 30, {.preset = "warp"}),
               std::invalid_argument);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 0);
}

TEST(VideoEncoder, FinishesOnce) {
  const TempDir dir;
  VideoEncoder encoder(dir.path() / "v.mp4", {64, 48}, 30);
  encoder.Write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(40, 120, 200)));
  encoder.Finish();
  EXPECT_TRUE(std::filesystem::is_regular_file(dir.path() / "v.mp4"));
  EXPECT_THROW(encoder.Finish(), std::logic_error);
  EXPECT_THROW(encoder.Write(cv::Mat(48, 64, CV_8UC3)), std::logic_error);
  EXPECT_EQ(Decode(dir.path() / "v.mp4").frames.size(), 1u);
}

TEST(WriteFramePng, WritesTheRenderedFrame) {
  const TempDir dir;
  SceneRenderer renderer(KnownScene(), {.width = 320, .height = 240});
  const EpisodeRecord record = Moving(10);
  WriteFramePng(dir.path() / "still.png", renderer, record, 7, {"w"});
  const cv::Mat read = cv::imread((dir.path() / "still.png").string());
  EXPECT_EQ(cv::norm(read, renderer.Render(record, 7, {"w"}), cv::NORM_INF), 0.0);
  EXPECT_THROW(WriteFramePng(dir.path() / "still.jpg", renderer, record, 7, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace hush
