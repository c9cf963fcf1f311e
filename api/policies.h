// The policies of a world: the maximum reach-avoid probability, the baseline
// pi_base and the minimum-dependency policy pi_MD on its grid game, as the
// world file's synthesis section asks for them. `hush synthesize`, `hush
// evaluate` and EvaluateWorld (api/hush.h) all obtain their policies here.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>

#include "abstraction/grid_abstraction.h"
#include "planning/baseline.h"
#include "planning/policy.h"
#include "planning/reach_avoid.h"
#include "planning/synthesis.h"
#include "planning/transient_program.h"

namespace hush {

// A solver failure that leaves nothing to report (e.g. the baseline LP);
// the commands exit with 1 (app/errors.h).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where pi_base came from.
struct BaselineSource {
  std::string kind;             // greedy | lp | file
  std::string file;             // kind file: the CSV as given
  BaselineSynthesis synthesis;  // kinds greedy and lp
};

// The exact maximum reach-avoid probability (value iteration), logged.
MaxReachAvoid SolveOptimum(const GridAbstraction& problem, const TransientTables& tables,
                           int threads);

// pi_base: read from `file` (a policy CSV) when given, else synthesized by
// the world's method. Throws SolverError when the method fails.
BaselineSource ChooseBaseline(const WorldSpec& world,
                              const std::optional<std::filesystem::path>& file,
                              const GridAbstraction& problem, const TransientTables& tables,
                              const MaxReachAvoid& optimum);

// Progress of the CCP in units of work: `done` of `total` (thread-safe).
// A CCP iteration is one unit; the paper's initial guess, a search over the
// length multiplier of a dozen solves, counts as kInitialGuessUnits: on the
// streamed path (four robots and more) one as each of its solves ends, the
// rest when it ends.
using CcpWorkProgress = std::function<void(long long done, long long total)>;
inline constexpr long long kInitialGuessUnits = 20;

// pi_MD by the request's CCP, logging every tenth iteration of a single
// start and every start, its progress to `progress` (not called for the
// constrained form).
MinDependencySynthesis SynthesizePiMd(const GridAbstraction& problem, const TransientTables& tables,
                                      const MinDependencyRequest& request, const Policy& baseline,
                                      double max_reach_avoid,
                                      const CcpWorkProgress& progress = nullptr);

// A policy and the warnings of its synthesis (pi_MD's: a fail-fast optimum,
// a low reach-avoid value; none for pi_base or a policy file).
struct ObtainedPolicy {
  Policy policy;
  std::vector<std::string> warnings;
};

// The policy `policy` names: a policy CSV of the game (ReadPolicyCsv), or
// "baseline" / "min_dependency" synthesized by the world's settings. The
// warnings are returned, not logged: the caller says whose they are. Throws
// SolverError when the synthesis fails.
ObtainedPolicy ObtainPolicy(const WorldSpec& world, const GridAbstraction& problem,
                            const std::string& policy, int threads);

}  // namespace hush
