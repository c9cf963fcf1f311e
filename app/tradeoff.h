// `hush tradeoff`: sweeps the correlation weight beta and tabulates, for each
// point, v_full, the success rate without communication (Monte Carlo, Wilson
// 95% interval), the expected length and C-bar: the curve a researcher reads
// to choose beta. Writes DIR/tradeoff.csv and DIR/tradeoff.dat (pgfplots).
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "app/settings.h"

namespace hush {

struct TradeoffOptions {
  std::filesystem::path world;
  std::filesystem::path out;
  bool force = false;  // --force: write beside foreign files in out
  std::vector<double> betas = {0.05, 0.1, 0.2, 0.4, 0.8, 1.6};
  SettingOverrides overrides;  // flags that replace the world file's settings
  int threads = 0;             // 0: all cores
};

// Returns the exit code (0); throws WorldError / std::invalid_argument on bad input,
// OutputError on a bad `out` (before any computation) or a failed write.
int RunTradeoff(const TradeoffOptions& options);

}  // namespace hush
