// The main job and a rendered episode, written against the installed hush
// package: `hush run` as a library call on the user's own world, then one
// episode of pi_MD without communication recorded in the physics and drawn
// by hush's renderer as a still PNG and an MP4.
//
//   main_job WORLD OUT
//
// OUT receives the main job's directory (OUT/run, with index.html) and
// OUT/episode.png, OUT/episode.mp4. Exit code 0 when all were written, 1
// when no pi_MD was found, 2 on bad input.
#include <exception>
#include <filesystem>
#include <iostream>

#include "abstraction/world_closed_loop.h"
#include "api/hush.h"
#include "render/scene.h"
#include "render/video.h"
#include "study/run.h"

namespace {

// A quick main job: few episodes, small videos.
hush::MainJobResult RunQuickMainJob(hush::WorldSpec world, const std::filesystem::path& out) {
  world.evaluation.episodes = 200;
  hush::MainJobOptions options;
  options.out = out;
  options.physics_episodes = 20;
  options.video = {.width = 320, .height = 180, .fps = 15.0, .speed = 3.0};
  return hush::RunMainJob(world, options);
}

// Episode 0 of pi_MD without communication, recorded, as a still of its last
// frame and a video.
void RenderOneEpisode(const hush::WorldSpec& world, const std::filesystem::path& out) {
  hush::EvaluationRequest request;
  request.policy = "min_dependency";
  request.episodes = 1;
  const hush::WorldStatistics stats = hush::EvaluateWorld(world, request);
  const hush::GridAbstraction& problem = *stats.planning;
  const hush::ClosedLoop loop = hush::MakeClosedLoop(problem, stats.joint_policy);
  const hush::ClosedLoopOptions options = hush::ClosedLoopOptionsFromWorld(world, problem);
  hush::EpisodeRecord record;
  const hush::ClosedLoopEpisode episode =
      loop.RunEpisode(hush::LinkModel::Never(), options, 0, &record);
  hush::FrameOptions frame;
  frame.width = 320;
  frame.height = 180;
  hush::SceneRenderer renderer(hush::MakeScene(problem.physics), frame);
  const hush::Caption caption{world.name, "pi_MD", "none", hush::ToString(episode.outcome)};
  hush::WriteFramePng(out / "episode.png", renderer, record, record.frame_count - 1, caption);
  const hush::VideoResult video =
      hush::WriteEpisodeVideo(out / "episode.mp4", renderer, {{&record, caption}});
  std::cout << "episode 0: " << caption.outcome << ", " << video.frames << " video frames\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: main_job WORLD OUT\n";
    return 2;
  }
  try {
    const hush::WorldSpec world = hush::LoadWorld(argv[1]);
    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    const hush::MainJobResult result = RunQuickMainJob(world, out / "run");
    std::cout << "main job: " << result.out.string() << " in " << result.seconds << " s\n";
    RenderOneEpisode(world, out);
    return result.status == hush::Status::kDone ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 2;
  }
}
