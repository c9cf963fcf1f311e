// The C++ objects behind the Python module's classes: a loaded world (and
// its grid game, built once), a joint policy with its figures, and an
// evaluation's statistics. Shared pointers, so arrays that view their data
// (python/arrays.h) and objects made from them keep them alive.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "api/hush.h"
#include "planning/occupancy.h"
#include "planning/policy.h"
#include "sim/world_file.h"

namespace hush::python {

// hush.World: a world file, loaded.
class World {
 public:
  explicit World(WorldSpec spec);
  const WorldSpec& spec() const { return *spec_; }
  const ContinuousSpec& continuous() const { return continuous_; }
  // The grid game, built (BuildGridAbstraction, slip calibrations kept in
  // the cache the command line keeps them in) on first use, once whatever
  // the Python threads asking.
  const std::shared_ptr<const GridAbstraction>& grid() const;

 private:
  std::shared_ptr<const WorldSpec> spec_;
  ContinuousSpec continuous_;    // ContinuousForm(spec)
  mutable std::mutex building_;  // guards grid_
  mutable std::shared_ptr<const GridAbstraction> grid_;
};

// hush.Policy: a joint policy of a world's grid game and its exact figures.
struct PolicyObject {
  std::string name;  // baseline | min_dependency | a CSV path | table
  std::shared_ptr<const GridAbstraction> problem;
  Policy policy;
  PolicyMetrics metrics;              // v_full, l_full, C-bar
  double imaginary_play_bound{};      // Theorem 1: v - sqrt(1 - exp(-C-bar))
  std::vector<std::string> warnings;  // of its synthesis (ObtainedPolicy)
};

// The figures of `policy` on `problem` (EvaluatePolicy, ImaginaryPlayBound).
PolicyObject MakePolicyObject(std::string name, std::shared_ptr<const GridAbstraction> problem,
                              Policy policy);

// hush.Statistics: what EvaluateWorld measured, with the world it ran on.
struct StatisticsObject {
  std::shared_ptr<const WorldSpec> world;
  EvaluationRequest request;
  WorldStatistics statistics;
};

}  // namespace hush::python
