#include "abstraction/calibration_cache.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <variant>

#include "base/fnv1a.h"

namespace hush {
namespace {

constexpr const char* kFormat = "hush slip calibration 1";

// Exact text of a double (hex float).
std::string Exact(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", value);
  return text;
}

void WriteShape(std::ostringstream& key, const Shape& shape) {
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    key << " circle " << Exact(circle->center.x) << ' ' << Exact(circle->center.y) << ' '
        << Exact(circle->radius);
  } else if (const auto* box = std::get_if<Box>(&shape)) {
    key << " box " << Exact(box->min.x) << ' ' << Exact(box->min.y) << ' ' << Exact(box->max.x)
        << ' ' << Exact(box->max.y);
  } else {
    key << " polygon";
    for (Vec2 v : std::get<Polygon>(shape).vertices) key << ' ' << Exact(v.x) << ' ' << Exact(v.y);
  }
}

std::filesystem::path FileOf(const std::filesystem::path& directory, const std::string& key) {
  return directory / ("calibration-" + Fnv1aHex(key) + ".txt");
}

// The counts of `c` after its key: trials, epoch, then one line per row.
std::string Body(const SlipCalibration& c) {
  std::ostringstream text;
  text << "trials " << c.trials << "\nepoch " << Exact(c.epoch_duration) << "\nrows "
       << c.counts.size() << '\n';
  for (std::size_t row = 0; row < c.counts.size(); ++row) {
    text << c.water_entries[row] << ' ' << c.counts[row].size();
    for (const CellCount& n : c.counts[row]) text << ' ' << n.cell << ' ' << n.count;
    text << '\n';
  }
  return text.str();
}

// The calibration in `file` when it holds `key`; std::nullopt when absent
// or another key's; throws std::runtime_error when it is not one of ours.
std::optional<SlipCalibration> Read(const std::filesystem::path& file, const std::string& key,
                                    const GridMap& map) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();
  const std::string text = bytes.str();
  const std::string head = key + "end key\n";
  if (text.compare(0, head.size(), head) != 0) return std::nullopt;
  std::istringstream body(text.substr(head.size()));
  std::string word, epoch;
  int trials = 0;
  std::size_t rows = 0;
  body >> word >> trials;
  if (word != "trials") throw std::runtime_error("no trials");
  body >> word >> epoch;
  if (word != "epoch") throw std::runtime_error("no epoch");
  body >> word >> rows;
  if (word != "rows" || !body) throw std::runtime_error("no rows");
  std::vector<std::vector<CellCount>> counts(rows);
  std::vector<int> water(rows, 0);
  for (std::size_t row = 0; row < rows; ++row) {
    std::size_t ends = 0;
    body >> water[row] >> ends;
    counts[row].resize(body ? ends : 0);
    for (CellCount& n : counts[row]) body >> n.cell >> n.count;
  }
  if (!body) throw std::runtime_error("truncated counts");
  for (const auto& row : counts) {
    for (const CellCount& n : row) {
      if (n.cell < 0 || n.cell >= map.rows * map.cols) throw std::runtime_error("a bad cell");
    }
  }
  return CalibrationFromCounts(map, trials, std::strtod(epoch.c_str(), nullptr), std::move(counts),
                               std::move(water));
}

// Writes `text` to `file` through a temporary file linked into its name
// only when the name is free; false (and the reason) when that failed.
bool Store(const std::filesystem::path& file, const std::string& text, std::string& why) {
  std::error_code error;
  std::filesystem::create_directories(file.parent_path(), error);
  if (error) {
    why = error.message();
    return false;
  }
  const std::filesystem::path temporary =
      file.string() + ".tmp-" + std::to_string(::getpid()) + "-" + Fnv1aHex(text).substr(0, 8);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      why = "cannot write " + temporary.string();
      out.close();
      std::filesystem::remove(temporary, error);
      return false;
    }
  }
  const bool linked = ::link(temporary.c_str(), file.c_str()) == 0 || errno == EEXIST;
  if (!linked) why = std::error_code(errno, std::generic_category()).message();
  std::filesystem::remove(temporary, error);
  return linked;
}

}  // namespace

std::optional<std::filesystem::path> DefaultCalibrationCache() {
  if (const char* dir = std::getenv("HUSH_CACHE_DIR"); dir != nullptr && *dir != '\0') {
    if (std::string_view(dir) == "off") return std::nullopt;
    return std::filesystem::path(dir);
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && xdg[0] == '/') {
    return std::filesystem::path(xdg) / "hush";
  }
  if (const char* home = std::getenv("HOME"); home != nullptr && home[0] == '/') {
    return std::filesystem::path(home) / ".cache" / "hush";
  }
  return std::nullopt;
}

std::string CalibrationKey(const PhysicsSpec& physics, int robot, const CellGrid& grid,
                           const GridMap& map, const CalibrationOptions& options) {
  if (robot < 0 || robot >= static_cast<int>(physics.robots.size())) {
    throw std::invalid_argument("CalibrationKey: no robot " + std::to_string(robot));
  }
  const RobotSpec& body = physics.robots[robot];
  const DisturbanceOptions& d = physics.disturbances;
  std::ostringstream key;
  key << kFormat << "\nhush " << HUSH_VERSION << ' ' << HUSH_COMMIT << "\ntrials " << options.trials
      << " seed " << options.seed << " epoch " << Exact(options.epoch_duration) << " grid_slip "
      << Exact(options.grid_slip) << " entry_attempts " << kEntryAttempts << "\nbody "
      << Exact(body.radius) << ' ' << Exact(body.density) << ' ' << Exact(body.limits.max_speed)
      << ' ' << Exact(body.limits.max_acceleration) << "\nphysics " << Exact(physics.rate) << ' '
      << physics.velocity_iterations << ' ' << physics.position_iterations << "\ndisturbances "
      << Exact(d.velocity_noise) << ' ' << Exact(d.slip_probability) << ' '
      << Exact(d.slip_distance) << ' ' << d.slip_directions << ' ' << Exact(d.push_probability)
      << ' ' << Exact(d.push_speed) << "\ncells " << Exact(grid.bounds.min.x) << ' '
      << Exact(grid.bounds.min.y) << ' ' << Exact(grid.bounds.max.x) << ' '
      << Exact(grid.bounds.max.y) << ' ' << grid.rows << ' ' << grid.cols << ' ';
  for (Terrain t : map.terrain) key << static_cast<int>(t);
  key << "\nwalls " << Exact(physics.bounds.min.x) << ' ' << Exact(physics.bounds.min.y) << ' '
      << Exact(physics.bounds.max.x) << ' ' << Exact(physics.bounds.max.y) << '\n';
  for (const TerrainSpec& t : physics.terrain) {
    key << (t.kind == TerrainKind::kMountain ? "mountain" : "water");
    WriteShape(key, t.shape);
    key << '\n';
  }
  return key.str();
}

SlipCalibration CachedCalibrateSlip(const std::filesystem::path& directory,
                                    const PhysicsSpec& physics, int robot, const CellGrid& grid,
                                    const GridMap& map, const CalibrationOptions& options) {
  if (directory.empty()) return CalibrateSlip(physics, robot, grid, map, options);
  const std::string key = CalibrationKey(physics, robot, grid, map, options);
  const std::filesystem::path file = FileOf(directory, key);
  try {
    if (std::optional<SlipCalibration> cached = Read(file, key, map)) {
      spdlog::info("slip calibration of '{}': read from {}", physics.robots[robot].name,
                   file.string());
      return std::move(*cached);
    }
  } catch (const std::exception& error) {
    spdlog::warn("slip calibration cache: {} is damaged ({}); calibrating without it",
                 file.string(), error.what());
    return CalibrateSlip(physics, robot, grid, map, options);
  }
  SlipCalibration calibration = CalibrateSlip(physics, robot, grid, map, options);
  std::string why;
  if (Store(file, key + "end key\n" + Body(calibration), why)) {
    spdlog::info("slip calibration of '{}': kept in {}", physics.robots[robot].name, file.string());
  } else {
    spdlog::warn("slip calibration cache: cannot write {} ({})", file.string(), why);
  }
  return calibration;
}

}  // namespace hush
