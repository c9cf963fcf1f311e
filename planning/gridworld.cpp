#include "planning/gridworld.h"

#include <cstdlib>
#include <stdexcept>

namespace hush {
namespace {

constexpr int kRowStep[kNumGridActions] = {0, -1, 0, 1, 0};
constexpr int kColStep[kNumGridActions] = {1, 0, -1, 0, 0};

}  // namespace

LocalMdp MakeGridMdp(const GridMap& map, double slip) {
  if (!(slip >= 0.0 && slip < 1.0)) throw std::invalid_argument("slip must be in [0, 1)");
  if (map.rows <= 0 || map.cols <= 0 ||
      map.terrain.size() != static_cast<size_t>(map.rows) * map.cols) {
    throw std::invalid_argument("grid map terrain does not match its size");
  }
  const int cells = map.rows * map.cols;
  std::vector<std::vector<Successor>> rows(static_cast<size_t>(cells) * kNumGridActions);
  for (int r = 0; r < map.rows; ++r) {
    for (int c = 0; c < map.cols; ++c) {
      const int cell = r * map.cols + c;
      if (map.at(r, c) == Terrain::kMountain) {
        for (int a = 0; a < kNumGridActions; ++a) rows[cell * kNumGridActions + a] = {{cell, 1.0}};
        continue;
      }
      // Destination of each action, -1 when the move is not valid.
      int destination[kNumGridActions];
      int valid = 0;
      for (int a = 0; a < kNumGridActions; ++a) {
        const int nr = r + kRowStep[a];
        const int nc = c + kColStep[a];
        const bool ok = nr >= 0 && nr < map.rows && nc >= 0 && nc < map.cols &&
                        map.at(nr, nc) != Terrain::kMountain;
        destination[a] = ok ? nr * map.cols + nc : -1;
        valid += ok ? 1 : 0;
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
  }
  return LocalMdp(cells, kNumGridActions, rows);
}

MarkovGame MakeGridGame(const GridMap& map, const std::vector<GridAgent>& agents, double slip,
                        CollisionRule rule) {
  if (agents.empty()) throw std::invalid_argument("a grid game needs at least one agent");
  LocalMdp local = MakeGridMdp(map, slip);
  const int n = static_cast<int>(agents.size());
  std::vector<LocalMdp> mdps(n, local);
  std::vector<int> starts(n);
  for (int i = 0; i < n; ++i) starts[i] = map.index(agents[i].start);

  // Joint state count, then classify every joint state.
  long long total = 1;
  for (int i = 0; i < n; ++i) total *= local.num_states();
  std::vector<std::uint8_t> target(total, 0);
  std::vector<AvoidCause> avoid(total, AvoidCause::kNone);
  std::vector<int> cell(n);
  for (long long s = 0; s < total; ++s) {
    long long rest = s;
    for (int i = n - 1; i >= 0; --i) {
      cell[i] = static_cast<int>(rest % local.num_states());
      rest /= local.num_states();
    }
    bool all_at_goal = true;
    bool water = false;
    bool collision = false;
    for (int i = 0; i < n; ++i) {
      all_at_goal = all_at_goal && cell[i] == map.index(agents[i].goal);
      water = water || map.terrain[cell[i]] == Terrain::kWater;
      for (int j = i + 1; j < n; ++j) {
        const int dr = std::abs(cell[i] / map.cols - cell[j] / map.cols);
        const int dc = std::abs(cell[i] % map.cols - cell[j] % map.cols);
        collision =
            collision || cell[i] == cell[j] || (rule == CollisionRule::kAdjacent && dr + dc == 1);
      }
    }
    if (collision) {
      avoid[s] = AvoidCause::kCollision;
    } else if (water) {
      avoid[s] = AvoidCause::kWater;
    } else if (all_at_goal) {
      target[s] = 1;
    }
  }
  return MarkovGame(std::move(mdps), std::move(starts), std::move(target), std::move(avoid));
}

}  // namespace hush
