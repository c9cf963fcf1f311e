#include "planning/memory_estimate.h"

#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <limits>

#include "base/parallel.h"

namespace hush {

double EstimatePeakBytes(const GameDimensions& game, const SynthesisFootprint& synthesis) {
  const double pairs = game.transient_states * game.joint_actions;
  const double dense = 8.0 * pairs;  // D
  const double chain = 40.0 * game.transient_states * (game.successors + 1.0);
  const double runs = std::max(1, synthesis.ccp_runs);
  const int threads = synthesis.threads > 0 ? synthesis.threads : HardwareThreads();
  const double concurrent = std::min(runs, static_cast<double>(std::max(1, threads)));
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
  return 100.0 * game.joint_states + std::max({synthesis_phase, baseline_phase, report_phase});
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
