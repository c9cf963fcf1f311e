// Shared helpers for hush's tests: the shipped worlds, tiny games, temp dirs.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "planning/gridworld.h"
#include "planning/markov_game.h"
#include "sim/world_file.h"

namespace hush::testing {

inline std::filesystem::path SourceDir() { return HUSH_SOURCE_DIR; }
inline std::filesystem::path WorldPath(const std::string& name) {
  return SourceDir() / "worlds" / (name + ".yaml");
}
inline std::filesystem::path ReferencePolicy(const std::string& name) {
  return SourceDir() / "tests" / "data" / "reference-policies" / (name + "_baseline.csv");
}
inline GridAbstraction LoadAbstraction(const std::string& name) {
  return BuildGridAbstraction(LoadWorld(WorldPath(name)));
}
// A shipped grid world with its slip replaced (0: deterministic moves).
inline GridAbstraction LoadAbstraction(const std::string& name, double slip) {
  WorldSpec world = LoadWorld(WorldPath(name));
  world.grid.slip = slip;
  return BuildGridAbstraction(world);
}

// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device device;
    path_ = std::filesystem::temp_directory_path() /
            ("hush-test-" + std::to_string(device()) + std::to_string(device()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path Write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

// A random rows x cols map: each cell a mountain with probability 1/odds,
// water with 1/odds, free otherwise; `free` gets the free cells, shuffled.
inline GridMap RandomGridMap(std::mt19937_64& rng, int rows, int cols, int odds,
                             std::vector<int>& free) {
  GridMap map{rows, cols, std::vector<Terrain>(rows * cols, Terrain::kFree)};
  for (int c = 0; c < rows * cols; ++c) {
    const auto roll = rng() % odds;
    map.terrain[c] = roll == 0 ? Terrain::kMountain : roll == 1 ? Terrain::kWater : Terrain::kFree;
  }
  free.clear();
  for (int c = 0; c < rows * cols; ++c) {
    if (map.terrain[c] == Terrain::kFree) free.push_back(c);
  }
  std::shuffle(free.begin(), free.end(), rng);
  return map;
}

// Three standard errors of a success rate estimated from n rollouts.
inline double ThreeSigma(double p, long long n) {
  return 3.0 * std::sqrt(std::max(p * (1.0 - p), 1e-4) / static_cast<double>(n));
}

}  // namespace hush::testing
