#include "planning/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "base/parallel.h"
#include "planning/transient_program.h"

namespace hush {

namespace {

double DenseLayoutPeak(const GameDimensions& game, const SynthesisFootprint& synthesis, double runs,
                       double concurrent) {
  const double pairs = game.transient_states * game.joint_actions;
  const double dense = 8.0 * pairs;  // D
  const double chain = 40.0 * game.transient_states * (game.successors + 1.0);
  // Ipopt: Jacobian (a diagonal and the successors per column), Hessian (two
  // entries per x, one per y) and the variables.
  const double ipopt =
      100.0 * (pairs * (game.successors + 1.0) + 3.0 * pairs + game.transient_states);
  const double tables = 3.0 * dense;

  // Multi-start: the policies of finished runs, the entropy start in its
  // capped initial guess and the other runs in flight.
  const double capped_run = 7.0 * dense + chain;
  const double other_run = (synthesis.capped ? 7.0 : 3.0) * dense + chain;
  const double synthesis_phase = tables + (runs - concurrent) * dense + capped_run +
                                 (concurrent - 1.0) * other_run +
                                 (synthesis.ipopt ? concurrent * ipopt : 0.0);
  const double baseline_phase = tables + (synthesis.lp_baseline ? ipopt + 2.0 * dense : 0.0);
  // Report: the kept policies, the best copied, its sparse form and alias
  // tables, and a chain to evaluate it.
  const double report_phase = tables + runs * dense + dense + 4.0 * dense + chain;
  return std::max({synthesis_phase, baseline_phase, report_phase});
}

// Per transient slot, what the streamed path holds (internal/streamed_ccp.h):
// a run in flight its values, visits, per-slot summaries and BiCGSTAB
// vectors; a finished run its two value vectors. Each run's reward also has
// two end values per joint state.
constexpr double kStreamedRunBytesPerSlot = 600.0;
constexpr double kStreamedKeptBytesPerSlot = 16.0;

double StreamedLayoutPeak(const GameDimensions& game, double runs, double concurrent) {
  const double slots = game.transient_states;
  const double entries = slots * (game.successors + 1.0);
  const double pattern = 8.0 * entries + 64.0 * slots;
  const double reward = 16.0 * game.joint_states;
  const double run = 8.0 * entries + kStreamedRunBytesPerSlot * slots + reward;
  const double kept = kStreamedKeptBytesPerSlot * slots + reward;
  const double synthesis_phase = pattern + runs * kept + concurrent * run;
  // Report: pi_MD's rows list every joint action (8 bytes an entry), its
  // sampler's alias tables (12 bytes an entry), and a chain to evaluate it.
  const double report_phase = pattern + runs * kept + 20.0 * slots * game.joint_actions + run;
  return std::max(synthesis_phase, report_phase);
}

}  // namespace

double EstimatePeakBytes(const GameDimensions& game, const SynthesisFootprint& synthesis) {
  const double runs = std::max(1, synthesis.ccp_runs);
  const int threads = synthesis.threads > 0 ? synthesis.threads : HardwareThreads();
  const double concurrent = std::min(runs, static_cast<double>(std::max(1, threads)));
  const bool streamed =
      !synthesis.ipopt && game.transient_states * game.joint_actions > kStreamedPairs;
  return 100.0 * game.joint_states + (streamed
                                          ? StreamedLayoutPeak(game, runs, concurrent)
                                          : DenseLayoutPeak(game, synthesis, runs, concurrent));
}

double DefaultMemoryLimit() {
  static const double limit = [] {
    const long pages = sysconf(_SC_PHYS_PAGES);
    const long page_size = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page_size <= 0) return std::numeric_limits<double>::infinity();
    double bytes = static_cast<double>(pages) * static_cast<double>(page_size);
    // A cgroup v2 limit reads as a number of bytes, or "max" when there is none.
    std::ifstream cgroup("/sys/fs/cgroup/memory.max");
    double cgroup_bytes = 0.0;
    if (cgroup >> cgroup_bytes && cgroup_bytes > 0.0) bytes = std::min(bytes, cgroup_bytes);
    return 0.75 * bytes;
  }();
  return limit;
}

}  // namespace hush
