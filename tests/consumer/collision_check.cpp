// A collision-statistics check written against the installed hush package:
// pi_MD without communication, 300 episodes in the physics and as many on the
// grid, and one expectation on the figures.
//
//   collision_check WORLD [EXPECTATION]   (default "collision_rate<=0.05")
//
// Prints the figure and whether the expectation holds (its whole Wilson 95%
// interval on the expected side); exit code 0 when it holds, 1 when it does
// not, 2 on a bad world file or expectation.
#include <exception>
#include <iostream>

#include "api/hush.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::cerr << "usage: collision_check WORLD [EXPECTATION]\n";
    return 2;
  }
  try {
    const hush::Expectation expectation =
        hush::ParseExpectation(argc == 3 ? argv[2] : "collision_rate<=0.05");
    hush::EvaluationRequest request;
    request.policy = "min_dependency";
    request.comm = "none";
    request.episodes = 300;
    request.seed = 1;
    const hush::WorldStatistics stats = hush::EvaluateWorld(argv[1], request);
    const hush::ExpectationResult result = hush::Check(expectation, stats);
    std::cout << stats.world << ", " << stats.policy << ", comm " << stats.comm.text << ": "
              << hush::Describe(result) << "\n";
    return result.holds ? 0 : 1;
  } catch (const std::exception& error) {
    std::cerr << "error: " << error.what() << "\n";
    return 2;
  }
}
