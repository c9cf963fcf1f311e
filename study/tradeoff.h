// `hush tradeoff`: sweeps the correlation weight beta and tabulates, for each
// point, v_full, the success rate without communication (Monte Carlo, Wilson
// 95% interval), the expected length and C-bar: the curve a researcher reads
// to choose beta. Writes DIR/tradeoff.csv, DIR/tradeoff.dat (pgfplots) and
// DIR/tradeoff.png (the curve and C-bar against beta).
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "study/settings.h"

namespace hush {

struct TradeoffOptions {
  std::filesystem::path out;
  bool force = false;  // write beside files hush did not write in out
  bool wait = false;   // wait for another process writing out instead of refusing
  std::vector<double> betas = {0.05, 0.1, 0.2, 0.4, 0.8, 1.6};
  int threads = 0;  // 0: all cores
};

// Sweeps and writes `out`. Throws WorldError / std::invalid_argument on bad
// input, OutputError on a bad `out` (before any computation) or a failed
// write, SolverError when the baseline fails.
void RunTradeoff(const WorldSpec& world, const TradeoffOptions& options);

}  // namespace hush
