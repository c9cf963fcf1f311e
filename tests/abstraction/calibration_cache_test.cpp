#include "abstraction/calibration_cache.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "abstraction/cell_classification.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// A 2 x 3 world of 1 m cells, a mountain over (0, 1), one robot; 20 Hz.
PhysicsSpec World() {
  PhysicsSpec spec;
  spec.bounds = {{0, 0}, {3, 2}};
  spec.rate = 20.0;
  spec.terrain = {{TerrainKind::kMountain, Box{{1, 1}, {2, 2}}}};
  spec.disturbances = {.velocity_noise = 0.2};
  RobotSpec robot;
  robot.name = "a";
  robot.start = {0.5, 0.5};
  spec.robots = {robot};
  return spec;
}

std::vector<int> Flat(const SlipCalibration& c) {
  std::vector<int> numbers{c.trials};
  for (std::size_t row = 0; row < c.counts.size(); ++row) {
    numbers.push_back(c.water_entries[row]);
    for (const CellCount& n : c.counts[row]) numbers.insert(numbers.end(), {n.cell, n.count});
    numbers.push_back(-1);
  }
  return numbers;
}

std::vector<std::filesystem::path> Files(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files.push_back(entry.path());
  return files;
}

std::string Text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

struct Inputs {
  PhysicsSpec spec = World();
  CellGrid grid{spec.bounds, 2, 3};
  GridMap map = ClassifyCells(grid, spec.terrain).map;
  CalibrationOptions options{.trials = 6, .seed = 2};
};

TEST(CachedCalibrateSlip, TheSecondRunReadsWhatTheFirstWrote) {
  const Inputs s;
  testing::TempDir dir;
  const std::filesystem::path cache = dir.path() / "cache";  // created when missing
  const SlipCalibration fresh = CalibrateSlip(s.spec, 0, s.grid, s.map, s.options);
  const SlipCalibration first = CachedCalibrateSlip(cache, s.spec, 0, s.grid, s.map, s.options);
  EXPECT_EQ(Flat(first), Flat(fresh));
  ASSERT_EQ(Files(cache).size(), 1u);
  const std::filesystem::path file = Files(cache)[0];
  EXPECT_EQ(file.filename().string().rfind("calibration-", 0), 0u);
  // The file holds its key; the second run reads it.
  const std::string key = CalibrationKey(s.spec, 0, s.grid, s.map, s.options);
  EXPECT_EQ(Text(file).rfind(key + "end key\n", 0), 0u);
  const SlipCalibration second = CachedCalibrateSlip(cache, s.spec, 0, s.grid, s.map, s.options);
  EXPECT_EQ(Flat(second), Flat(fresh));
  EXPECT_EQ(second.epoch_duration, fresh.epoch_duration);
  for (int cell = 0; cell < s.grid.cell_count(); ++cell) {
    for (int a = 0; a < kNumGridActions; ++a) {
      const auto x = second.mdp.Successors(cell, a), y = fresh.mdp.Successors(cell, a);
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(x[k].probability, y[k].probability);
    }
  }
  // Another seed is another key, another file; threads are not in the key.
  CalibrationOptions other = s.options;
  other.seed = 3;
  CachedCalibrateSlip(cache, s.spec, 0, s.grid, s.map, other);
  EXPECT_EQ(Files(cache).size(), 2u);
  other = s.options;
  other.threads = 1;
  EXPECT_EQ(CalibrationKey(s.spec, 0, s.grid, s.map, other),
            CalibrationKey(s.spec, 0, s.grid, s.map, s.options));
}

TEST(CachedCalibrateSlip, EveryInputIsInTheKey) {
  const Inputs s;
  const std::string key = CalibrationKey(s.spec, 0, s.grid, s.map, s.options);
  EXPECT_NE(key.find("hush "), std::string::npos);  // the version
  auto differs = [&](auto change) {
    Inputs t;
    change(t);
    return CalibrationKey(t.spec, 0, t.grid, t.map, t.options) != key;
  };
  EXPECT_TRUE(differs([](Inputs& t) { t.options.trials = 7; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.options.epoch_duration = 2.0; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.options.grid_slip = 0.05; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.spec.robots[0].radius = 0.2; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.spec.robots[0].limits.max_speed = 0.9; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.spec.rate = 30.0; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.spec.disturbances.push_speed = 0.1; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.spec.terrain[0].shape = Box{{1, 1}, {2, 1.9}}; }));
  EXPECT_TRUE(differs([](Inputs& t) { t.map.terrain[0] = Terrain::kWater; }));
  // The robot's name and start are not inputs.
  EXPECT_FALSE(differs([](Inputs& t) {
    t.spec.robots[0].name = "b";
    t.spec.robots[0].start = {2.5, 0.5};
  }));
}

TEST(CachedCalibrateSlip, ADamagedFileIsLeftAloneAndCostsACalibration) {
  const Inputs s;
  testing::TempDir dir;
  CachedCalibrateSlip(dir.path(), s.spec, 0, s.grid, s.map, s.options);
  ASSERT_EQ(Files(dir.path()).size(), 1u);
  const std::filesystem::path file = Files(dir.path())[0];
  const std::string whole = Text(file);
  const std::string damaged = whole.substr(0, whole.size() - 10);
  std::ofstream(file, std::ios::binary | std::ios::trunc) << damaged;
  const SlipCalibration c = CachedCalibrateSlip(dir.path(), s.spec, 0, s.grid, s.map, s.options);
  EXPECT_EQ(Flat(c), Flat(CalibrateSlip(s.spec, 0, s.grid, s.map, s.options)));
  EXPECT_EQ(Text(file), damaged);           // never replaced
  EXPECT_EQ(Files(dir.path()).size(), 1u);  // no temporary file left
}

TEST(CalibrationFromCounts, RefusesCountsThatDoNotFitTheMap) {
  const Inputs s;
  const SlipCalibration c = CalibrateSlip(s.spec, 0, s.grid, s.map, s.options);
  EXPECT_THROW(CalibrationFromCounts(s.map, c.trials + 1, 1.0, c.counts, c.water_entries),
               std::invalid_argument);
  std::vector<std::vector<CellCount>> fewer(c.counts.begin(), c.counts.end() - 1);
  EXPECT_THROW(CalibrationFromCounts(s.map, c.trials, 1.0, fewer, c.water_entries),
               std::invalid_argument);
}

TEST(DefaultCalibrationCache, FollowsTheEnvironment) {
  // Restores the variables it changes.
  struct Saved {
    std::string name;
    std::optional<std::string> value;
  };
  std::vector<Saved> saved;
  for (const char* name : {"HUSH_CACHE_DIR", "XDG_CACHE_HOME", "HOME"}) {
    const char* value = std::getenv(name);
    saved.push_back({name, value ? std::optional<std::string>(value) : std::nullopt});
  }
  setenv("HUSH_CACHE_DIR", "/tmp/hush-cache-here", 1);
  EXPECT_EQ(DefaultCalibrationCache(), std::filesystem::path("/tmp/hush-cache-here"));
  setenv("HUSH_CACHE_DIR", "off", 1);
  EXPECT_EQ(DefaultCalibrationCache(), std::nullopt);
  unsetenv("HUSH_CACHE_DIR");
  setenv("XDG_CACHE_HOME", "/var/cache/me", 1);
  setenv("HOME", "/home/me", 1);
  EXPECT_EQ(DefaultCalibrationCache(), std::filesystem::path("/var/cache/me/hush"));
  setenv("XDG_CACHE_HOME", "relative", 1);  // not absolute: ignored, as XDG says
  EXPECT_EQ(DefaultCalibrationCache(), std::filesystem::path("/home/me/.cache/hush"));
  unsetenv("XDG_CACHE_HOME");
  unsetenv("HOME");
  EXPECT_EQ(DefaultCalibrationCache(), std::nullopt);
  for (const Saved& s : saved) {
    if (s.value) {
      setenv(s.name.c_str(), s.value->c_str(), 1);
    } else {
      unsetenv(s.name.c_str());
    }
  }
}

}  // namespace
}  // namespace hush
