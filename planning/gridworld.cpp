#include "planning/gridworld.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <utility>

namespace hush {
namespace {

constexpr int kRowStep[kNumGridActions] = {0, -1, 0, 1, 0};
constexpr int kColStep[kNumGridActions] = {1, 0, -1, 0, 0};

void CheckMap(const GridMap& map) {
  if (map.rows <= 0 || map.cols <= 0 ||
      map.terrain.size() != static_cast<size_t>(map.rows) * map.cols) {
    throw std::invalid_argument("grid map terrain does not match its size");
  }
}

// Per agent pair (i * n + j), whether cells a and b collide: a table over
// the cell offset (|dr|, |dc|) for kCentreDistance, the fixed rules otherwise.
class CollisionTest {
 public:
  CollisionTest(const GridMap& map, const CollisionModel& model, int agents)
      : model_(model), cols_(map.cols), agents_(agents) {
    if (!Geometric(model.rule)) return;
    Check(model, agents);
    threshold2_.resize(static_cast<size_t>(agents) * agents);
    for (int i = 0; i < agents; ++i) {
      for (int j = 0; j < agents; ++j) {
        const double reach = model.radius[i] + model.radius[j] + model.min_separation;
        threshold2_[i * agents + j] = reach * reach;
      }
    }
  }

  bool Collide(int i, int cell_i, int j, int cell_j) const {
    if (cell_i == cell_j) return true;
    const int dr = std::abs(cell_i / cols_ - cell_j / cols_);
    const int dc = std::abs(cell_i % cols_ - cell_j % cols_);
    switch (model_.rule) {
      case CollisionRule::kSameCell:
      case CollisionRule::kSameCellOrSwap:
        return false;
      case CollisionRule::kAdjacent:
        return dr + dc == 1;
      case CollisionRule::kCentreDistance:
        return Closer(i, j, dr, dc);
      case CollisionRule::kNoSwap:
        return dr + dc == 1 || Closer(i, j, dr, dc);
    }
    return false;
  }

  static bool Geometric(CollisionRule rule) {
    return rule == CollisionRule::kCentreDistance || rule == CollisionRule::kNoSwap;
  }

 private:
  // Whether cell centres dr rows and dc columns apart are closer than the
  // pair's discs plus the margin.
  bool Closer(int i, int j, int dr, int dc) const {
    const double y = dr * model_.cell_height, x = dc * model_.cell_width;
    return x * x + y * y < threshold2_[i * agents_ + j];
  }

  static void Check(const CollisionModel& model, int agents) {
    if (static_cast<int>(model.radius.size()) != agents) {
      throw std::invalid_argument("centre-distance collisions need one radius per agent");
    }
    for (double r : model.radius) {
      if (!std::isfinite(r) || r < 0.0) {
        throw std::invalid_argument("centre-distance collisions: radius must be finite and >= 0");
      }
    }
    if (!std::isfinite(model.cell_width) || !(model.cell_width > 0.0) ||
        !std::isfinite(model.cell_height) || !(model.cell_height > 0.0)) {
      throw std::invalid_argument("centre-distance collisions: cell sizes must be > 0 m");
    }
    if (!std::isfinite(model.min_separation) || model.min_separation < 0.0) {
      throw std::invalid_argument(
          "centre-distance collisions: min_separation must be finite and >= 0");
    }
  }

  const CollisionModel& model_;
  int cols_;
  int agents_;
  std::vector<double> threshold2_;  // (r_i + r_j + min_separation)^2, m^2
};

}  // namespace

int GridDestination(const GridMap& map, int cell, int action) {
  const int nr = cell / map.cols + kRowStep[action];
  const int nc = cell % map.cols + kColStep[action];
  const bool ok =
      nr >= 0 && nr < map.rows && nc >= 0 && nc < map.cols && map.at(nr, nc) != Terrain::kMountain;
  return ok ? nr * map.cols + nc : -1;
}

LocalMdp MakeGridMdp(const GridMap& map, double slip) {
  if (!(slip >= 0.0 && slip < 1.0)) throw std::invalid_argument("slip must be in [0, 1)");
  CheckMap(map);
  const int cells = map.rows * map.cols;
  std::vector<std::vector<Successor>> rows(static_cast<size_t>(cells) * kNumGridActions);
  for (int cell = 0; cell < cells; ++cell) {
    if (map.terrain[cell] == Terrain::kMountain) {
      for (int a = 0; a < kNumGridActions; ++a) rows[cell * kNumGridActions + a] = {{cell, 1.0}};
      continue;
    }
    // Destination of each action, -1 when the move is not valid.
    int destination[kNumGridActions];
    int valid = 0;
    for (int a = 0; a < kNumGridActions; ++a) {
      destination[a] = GridDestination(map, cell, a);
      valid += destination[a] >= 0 ? 1 : 0;
    }
    for (int a = 0; a < kNumGridActions; ++a) {
      std::vector<Successor>& row = rows[cell * kNumGridActions + a];
      for (int b = 0; b < kNumGridActions; ++b) {
        if (destination[b] < 0) continue;
        double p;
        if (destination[a] < 0) {
          p = 1.0 / valid;
        } else if (valid == 1) {
          p = 1.0;
        } else {
          p = (a == b) ? 1.0 - slip : slip / (valid - 1);
        }
        if (p > 0.0) row.push_back({destination[b], p});
      }
    }
  }
  return LocalMdp(cells, kNumGridActions, rows);
}

MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents, double slip,
                        CollisionRule rule) {
  if (CollisionTest::Geometric(rule)) {
    throw std::invalid_argument("centre-distance and no-swap collisions need a CollisionModel");
  }
  if (agents.empty()) throw std::invalid_argument("a grid game needs at least one agent");
  const LocalMdp local = MakeGridMdp(map, slip);
  return MakeGridGame(map, agents, std::vector<LocalMdp>(agents.size(), local),
                      CollisionModel{.rule = rule});
}

MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents,
                        std::vector<LocalMdp> local_mdps, const CollisionModel& collision) {
  if (agents.empty()) throw std::invalid_argument("a grid game needs at least one agent");
  CheckMap(map);
  const int n = static_cast<int>(agents.size());
  const int cells = map.rows * map.cols;
  if (static_cast<int>(local_mdps.size()) != n) {
    throw std::invalid_argument("a grid game needs one local MDP per agent");
  }
  for (const LocalMdp& mdp : local_mdps) {
    if (mdp.num_states() != cells || mdp.num_actions() != kNumGridActions) {
      throw std::invalid_argument("a local MDP of a grid game needs one state per cell and " +
                                  std::to_string(kNumGridActions) + " actions");
    }
  }
  const CollisionTest collides(map, collision, n);
  std::vector<int> starts(n);
  for (int i = 0; i < n; ++i) starts[i] = map.index(agents[i].start);

  // Joint state count, then classify every joint state.
  long long total = 1;
  for (int i = 0; i < n; ++i) total *= cells;
  std::vector<std::uint8_t> target(total, 0);
  std::vector<AvoidCause> avoid(total, AvoidCause::kNone);
  std::vector<int> cell(n);
  for (long long s = 0; s < total; ++s) {
    long long rest = s;
    for (int i = n - 1; i >= 0; --i) {
      cell[i] = static_cast<int>(rest % cells);
      rest /= cells;
    }
    bool all_at_goal = true;
    bool water = false;
    bool collision_found = false;
    for (int i = 0; i < n; ++i) {
      all_at_goal = all_at_goal && cell[i] == map.index(agents[i].goal);
      water = water || map.terrain[cell[i]] == Terrain::kWater;
      for (int j = i + 1; j < n; ++j) {
        collision_found = collision_found || collides.Collide(i, cell[i], j, cell[j]);
      }
    }
    if (collision_found) {
      avoid[s] = AvoidCause::kCollision;
    } else if (water) {
      avoid[s] = AvoidCause::kWater;
    } else if (all_at_goal) {
      target[s] = 1;
    }
  }
  return MarkovGame(std::move(local_mdps), std::move(starts), std::move(target), std::move(avoid),
                    collision.rule == CollisionRule::kSameCellOrSwap);
}

}  // namespace hush
