// Frames per second of hush_render at 1280x720 (or another size) on a real
// world (LoadWorld, BuildGridAbstraction: its continuous form and cells): one
// episode of the world's greedy baseline in the physics, the link
// a Bernoulli(0.5) draw per epoch (so ghosts and broken links show), every
// physics step recorded. Then
//   (a) render alone: SceneRenderer::Render into one reused image, every
//       recorded frame in turn;
//   (b) render + encode: the same frames through VideoEncoder (H.264 when
//       available, the encoder's defaults unless --preset, --crf or
//       --encoder-threads say otherwise) into a temporary MP4;
//   (c) encode alone: the same frames, rendered beforehand into memory,
//       through VideoEncoder.
// Prints the median over repetitions of each, its processor time per frame
// (every thread of the process: llvmpipe's and x264's too), and the MP4's size.
//
//   ./build/bench/render_bench [WORLD] [FRAMES] [REPETITIONS] [--size WxH] [--samples S]
//                              [--preset P] [--crf C] [--encoder-threads N] [--out DIR]
// --out DIR also writes DIR/frame.png (the middle frame) and DIR/episode.mp4.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/grid_abstraction.h"
#include "planning/baseline.h"
#include "planning/transient_program.h"
#include "render/scene.h"
#include "render/video.h"
#include "sim/world_file.h"

namespace hush {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// The process's processor time so far (all threads: llvmpipe's and x264's too), s.
double ProcessorSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec +
         1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// One recorded episode of the world's greedy baseline under Bernoulli(0.5) links.
EpisodeRecord RecordEpisode(const GridAbstraction& world, std::uint64_t episode) {
  const TransientTables tables = BuildTransientTables(world.game, world.analysis);
  const Policy policy = GreedyBaseline(world.game, world.analysis, tables,
                                       SolveMaxReachAvoid(world.game, world.analysis, tables));
  const ClosedLoop loop(world.physics.physics, world.cells, world.map, world.game, world.analysis,
                        policy, PhysicsGridSlip(world.physics));
  EpisodeRecord record;
  loop.RunEpisode(LinkModel::Bernoulli(0.5),
                  {.epoch_duration = world.physics.epoch, .frame_every = 1}, episode, &record);
  return record;
}

struct Arguments {
  std::filesystem::path world = "worlds/paper_two_agent_continuous.yaml";
  int frames = 600;
  int repetitions = 5;
  FrameOptions frame;
  EncoderOptions encoder;
  std::string preset = EncoderOptions{}.preset;
  std::filesystem::path out;
};

bool Parse(int argc, char** argv, Arguments& arguments) {
  int positional = 0;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--size" && k + 1 < argc) {
      if (std::sscanf(argv[++k], "%dx%d", &arguments.frame.width, &arguments.frame.height) != 2) {
        return false;
      }
    } else if (arg == "--samples" && k + 1 < argc) {
      arguments.frame.samples = std::atoi(argv[++k]);
    } else if (arg == "--preset" && k + 1 < argc) {
      arguments.preset = argv[++k];
    } else if (arg == "--crf" && k + 1 < argc) {
      arguments.encoder.crf = std::atof(argv[++k]);
    } else if (arg == "--encoder-threads" && k + 1 < argc) {
      arguments.encoder.threads = std::atoi(argv[++k]);
    } else if (arg == "--out" && k + 1 < argc) {
      arguments.out = argv[++k];
    } else if (positional == 0 && arg.rfind("--", 0) != 0) {
      arguments.world = arg;
      ++positional;
    } else if (positional == 1) {
      arguments.frames = std::atoi(arg.c_str());
      ++positional;
    } else if (positional == 2) {
      arguments.repetitions = std::atoi(arg.c_str());
      ++positional;
    } else {
      return false;
    }
  }
  arguments.encoder.preset = arguments.preset.c_str();
  return arguments.frames >= 1 && arguments.repetitions >= 1;
}

int Main(int argc, char** argv) {
  Arguments arguments;
  if (!Parse(argc, argv, arguments)) {
    std::fprintf(stderr,
                 "usage: render_bench [WORLD] [FRAMES >= 1] [REPETITIONS >= 1] [--size WxH] "
                 "[--samples S] [--preset P] [--crf C] [--encoder-threads N] [--out DIR]\n");
    return 2;
  }
  const WorldSpec world = LoadWorld(arguments.world);
  const GridAbstraction abstraction = BuildGridAbstraction(world);
  const EpisodeRecord record = RecordEpisode(abstraction, 3);
  SceneRenderer renderer(MakeScene(abstraction.physics), arguments.frame);
  const Caption caption{world.name, "pi_base", "bernoulli q = 0.5", "benchmark"};
  const std::filesystem::path video =
      std::filesystem::temp_directory_path() / "hush-render-bench.mp4";
  cv::Mat image;
  // frames/s; processor ms/frame
  std::vector<double> alone, encoded, coded, alone_cpu, encoded_cpu, coded_cpu;
  std::vector<cv::Mat> rendered(std::min(arguments.frames, record.frame_count));
  for (int f = 0; f < std::ssize(rendered); ++f) rendered[f] = renderer.Render(record, f, caption);
  VideoCodec codec = VideoCodec::kH264;
  std::uintmax_t bytes = 0;
  for (int r = 0; r < arguments.repetitions; ++r) {
    auto start = std::chrono::steady_clock::now();
    double cpu = ProcessorSeconds();
    for (int f = 0; f < arguments.frames; ++f) {
      renderer.Render(record, f % record.frame_count, caption, image);
    }
    alone.push_back(arguments.frames / Seconds(start));
    alone_cpu.push_back(1e3 * (ProcessorSeconds() - cpu) / arguments.frames);
    start = std::chrono::steady_clock::now();
    cpu = ProcessorSeconds();
    VideoEncoder encoder(video, image.size(), 30.0, arguments.encoder);
    for (int f = 0; f < arguments.frames; ++f) {
      renderer.Render(record, f % record.frame_count, caption, image);
      encoder.Write(image);
    }
    encoder.Finish();
    codec = encoder.codec();
    encoded.push_back(arguments.frames / Seconds(start));
    encoded_cpu.push_back(1e3 * (ProcessorSeconds() - cpu) / arguments.frames);
    bytes = std::filesystem::file_size(video);
    start = std::chrono::steady_clock::now();
    cpu = ProcessorSeconds();
    VideoEncoder only(video, image.size(), 30.0, arguments.encoder);
    for (int f = 0; f < arguments.frames; ++f) only.Write(rendered[f % rendered.size()]);
    only.Finish();
    coded.push_back(arguments.frames / Seconds(start));
    coded_cpu.push_back(1e3 * (ProcessorSeconds() - cpu) / arguments.frames);
    std::printf("repetition %d: (a) %.0f frames/s  (b) %.0f frames/s  (c) %.0f frames/s\n", r,
                alone.back(), encoded.back(), coded.back());
  }
  std::filesystem::remove(video);
  std::printf("world %s, %d robots, episode of %d frames (%.1f s), %dx%d px, %d samples/px\n",
              world.name.c_str(), record.robot_count, record.frame_count,
              (record.frame_count - 1) * record.step_duration, arguments.frame.width,
              arguments.frame.height, arguments.frame.samples);
  std::printf("%d frames x %d repetitions; codec %s, preset %s, crf %g, %d encoder threads\n",
              arguments.frames, arguments.repetitions, ToString(codec), arguments.encoder.preset,
              arguments.encoder.crf, arguments.encoder.threads);
  std::printf(
      "(a) render alone    : median %.0f frames/s (target >= 200), %.2f processor ms/frame\n",
      Median(alone), Median(alone_cpu));
  std::printf(
      "(b) render + encode : median %.0f frames/s, %.2f of (a), %.2f processor ms/frame; MP4 %ju "
      "bytes\n",
      Median(encoded), Median(encoded) / Median(alone), Median(encoded_cpu), bytes);
  std::printf("(c) encode alone    : median %.0f frames/s, %.2f processor ms/frame\n",
              Median(coded), Median(coded_cpu));
  if (!arguments.out.empty()) {
    std::filesystem::create_directories(arguments.out);
    WriteFramePng(arguments.out / "frame.png", renderer, record, record.frame_count / 2, caption);
    const VideoResult result =
        WriteEpisodeVideo(arguments.out / "episode.mp4", renderer, {{&record, caption}},
                          {.encoder = arguments.encoder});
    std::printf("wrote %s/frame.png and episode.mp4 (%d frames)\n", arguments.out.c_str(),
                result.frames);
  }
  return 0;
}

}  // namespace
}  // namespace hush

int main(int argc, char** argv) { return hush::Main(argc, argv); }
