#include "render/video.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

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

std::string FourCc(double code) {
  const auto value = static_cast<int>(code);
  std::string text(4, ' ');
  for (int k = 0; k < 4; ++k) text[k] = static_cast<char>((value >> (8 * k)) & 0xff);
  return text;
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
  cv::VideoCapture capture((dir.path() / "two.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 320);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 240);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_COUNT), static_cast<double>(expected));
  const std::string fourcc = FourCc(capture.get(cv::CAP_PROP_FOURCC));
  EXPECT_EQ(fourcc, result.codec == VideoCodec::kH264 ? "avc1" : "mp4v");
  // Debian's FFmpeg has libx264: H.264 it is, what browsers play.
  EXPECT_EQ(result.codec, VideoCodec::kH264);
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame);) ++decoded;
  EXPECT_EQ(decoded, static_cast<int>(expected));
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
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 0);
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
