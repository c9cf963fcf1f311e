#include "planning/ipopt_program.h"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

#include "planning/occupancy.h"
#include "planning/transition_kernel.h"

namespace hush {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class OccupancyNlp : public Ipopt::TNLP {
 public:
  OccupancyNlp(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
               const TransientTables& tables, std::span<const double> reward, double weight,
               std::optional<double> max_length, const ProgramSolution* warm)
      : game_(game),
        analysis_(analysis),
        tables_(tables),
        reward_(reward),
        weight_(weight),
        max_length_(max_length),
        warm_(warm),
        states_(static_cast<Index>(analysis.transient.size())),
        actions_(game.num_joint_actions()),
        num_x_(states_ * actions_),
        has_y_(weight > 0.0) {
    BuildJacobian();
  }

  ProgramSolution result;
  Ipopt::SolverReturn ipopt_status = Ipopt::INTERNAL_ERROR;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_hess,
                    IndexStyleEnum& style) override {
    n = num_x_ + (has_y_ ? states_ : 0);
    m = static_cast<Index>(rows_);
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_hess = has_y_ ? 2 * num_x_ + states_ : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index k = 0; k < n; ++k) {
      x_l[k] = 0.0;
      x_u[k] = 2e19;
    }
    for (Index r = 0; r < m; ++r) g_l[r] = g_u[r] = 0.0;
    const Index flow = has_y_ ? states_ : 0;
    const int start = analysis_.transient_slot[game_.initial_state()];
    g_l[flow + start] = g_u[flow + start] = 1.0;
    if (max_length_) {
      g_l[m - 1] = -2e19;
      g_u[m - 1] = *max_length_;
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l, Number* z_u,
                          Index, bool init_lambda, Number*) override {
    if (init_x) {
      std::vector<double> policy;
      std::vector<double> visits;
      if (warm_ && warm_->visits.size() == static_cast<size_t>(states_)) {
        policy = warm_->policy;
        visits = warm_->visits;
      } else {
        policy.assign(static_cast<size_t>(num_x_), 1.0 / actions_);
        visits = TransientVisits(game_, analysis_, policy);
      }
      for (Index j = 0; j < states_; ++j) {
        for (Index a = 0; a < actions_; ++a) {
          x[j * actions_ + a] = std::max(1e-12, visits[j] * policy[j * actions_ + a]);
        }
        if (has_y_) {
          double sum = 0.0;
          for (Index a = 0; a < actions_; ++a) sum += x[j * actions_ + a];
          x[num_x_ + j] = sum;
        }
      }
    }
    if (init_z) {
      for (Index k = 0; k < n; ++k) z_l[k] = z_u[k] = 0.0;
    }
    return !init_lambda;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    double value = 0.0;
    for (Index k = 0; k < num_x_; ++k) value += reward_[k] * x[k];
    if (has_y_) {
      for (Index j = 0; j < states_; ++j) {
        const double y = x[num_x_ + j];
        for (Index a = 0; a < actions_; ++a) {
          const double xa = x[j * actions_ + a];
          if (xa > 0.0) value += weight_ * xa * (std::log(y) - std::log(xa));
        }
      }
    }
    f = -value;
    return std::isfinite(f);
  }

  bool eval_grad_f(Index, const Number* x, bool, Number* grad) override {
    for (Index k = 0; k < num_x_; ++k) grad[k] = -reward_[k];
    if (has_y_) {
      for (Index j = 0; j < states_; ++j) {
        const double y = x[num_x_ + j];
        double sum = 0.0;
        for (Index a = 0; a < actions_; ++a) {
          const double xa = std::max(x[j * actions_ + a], 1e-300);
          grad[j * actions_ + a] -= weight_ * (std::log(y) - std::log(xa) - 1.0);
          sum += xa;
        }
        grad[num_x_ + j] = -weight_ * sum / y;
      }
    }
    return true;
  }

  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    std::fill(g, g + m, 0.0);
    for (size_t k = 0; k < jac_rows_.size(); ++k) {
      g[jac_rows_[k]] += jac_values_[k] * x[jac_cols_[k]];
    }
    return true;
  }

  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
      std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
    } else {
      std::copy(jac_values_.begin(), jac_values_.end(), values);
    }
    return true;
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number*, bool, Index,
              Index* rows, Index* cols, Number* values) override {
    if (!has_y_) return true;
    // Per term w x log(y/x) of -f: d2/dx2 = -1/x, d2/dxdy = 1/y, d2/dy2 = -x/y^2.
    Index k = 0;
    if (values == nullptr) {
      for (Index v = 0; v < num_x_; ++v, ++k) rows[k] = cols[k] = v;
      for (Index v = 0; v < num_x_; ++v, ++k) {
        rows[k] = num_x_ + v / actions_;
        cols[k] = v;
      }
      for (Index j = 0; j < states_; ++j, ++k) rows[k] = cols[k] = num_x_ + j;
      return true;
    }
    const double w = obj_factor * weight_;
    for (Index v = 0; v < num_x_; ++v, ++k) values[k] = w / std::max(x[v], 1e-300);
    for (Index v = 0; v < num_x_; ++v, ++k) values[k] = -w / x[num_x_ + v / actions_];
    for (Index j = 0; j < states_; ++j, ++k) {
      const double y = x[num_x_ + j];
      double sum = 0.0;
      for (Index a = 0; a < actions_; ++a) sum += x[j * actions_ + a];
      values[k] = w * sum / (y * y);
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj_value,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    ipopt_status = status;
    result.objective = -obj_value;
    result.policy.assign(static_cast<size_t>(num_x_), 0.0);
    for (Index j = 0; j < states_; ++j) {
      double sum = 0.0;
      for (Index a = 0; a < actions_; ++a) sum += std::max(0.0, x[j * actions_ + a]);
      for (Index a = 0; a < actions_; ++a) {
        result.policy[j * actions_ + a] =
            sum > 0.0 ? std::max(0.0, x[j * actions_ + a]) / sum : 1.0 / actions_;
      }
    }
  }

 private:
  void BuildJacobian() {
    // Column (j, a) enters: its own state's row with +1 (LP) or the y-tie row
    // with -1, and the flow rows of its transient successors with -T.
    const Index flow = has_y_ ? states_ : 0;
    std::vector<int> locals(game_.num_agents());
    std::map<Index, double> entries;
    for (Index j = 0; j < states_; ++j) {
      game_.DecodeState(analysis_.transient[j], locals);
      for (Index a = 0; a < actions_; ++a) {
        const Index column = j * actions_ + a;
        entries.clear();
        if (has_y_) {
          entries[j] += -1.0;
        } else {
          entries[j] += 1.0;
        }
        ForEachJointSuccessor(game_, locals, a, [&](int next, double p) {
          const int slot = analysis_.transient_slot[next];
          if (slot >= 0) entries[flow + slot] -= p;
        });
        for (const auto& [row, value] : entries) {
          if (value == 0.0) continue;
          jac_rows_.push_back(row);
          jac_cols_.push_back(column);
          jac_values_.push_back(value);
        }
        if (max_length_) {
          jac_rows_.push_back(flow + states_);
          jac_cols_.push_back(column);
          jac_values_.push_back(tables_.step_length[column]);
        }
      }
    }
    if (has_y_) {
      for (Index j = 0; j < states_; ++j) {
        for (Index row : {j, flow + j}) {
          jac_rows_.push_back(row);
          jac_cols_.push_back(num_x_ + j);
          jac_values_.push_back(1.0);
        }
      }
    }
    rows_ = static_cast<size_t>(flow + states_) + (max_length_ ? 1 : 0);
  }

  const MarkovGame& game_;
  const ReachAvoidAnalysis& analysis_;
  const TransientTables& tables_;
  std::span<const double> reward_;
  double weight_;
  std::optional<double> max_length_;
  const ProgramSolution* warm_;
  Index states_;
  Index actions_;
  Index num_x_;
  bool has_y_;
  size_t rows_ = 0;
  std::vector<Index> jac_rows_;
  std::vector<Index> jac_cols_;
  std::vector<double> jac_values_;
};

// Debian's sequential MUMPS, Ipopt's linear solver, keeps global state and is
// not thread-safe: every Ipopt application of the process lives under this
// lock, from its creation to its destruction.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

ProgramSolution SolveWithIpopt(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                               const TransientTables& tables, std::span<const double> reward,
                               double weight, std::optional<double> max_length,
                               const ProgramSolution* warm, const IpoptOptions& options) {
  // Declared first, so released after `app` and `nlp` are destroyed.
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  const auto started = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<OccupancyNlp> nlp =
      new OccupancyNlp(game, analysis, tables, reward, weight, max_length, warm);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  if (weight == 0.0) {
    app->Options()->SetStringValue("hessian_constant", "yes");
    app->Options()->SetStringValue("jac_c_constant", "yes");
    app->Options()->SetStringValue("jac_d_constant", "yes");
  }
  if (warm != nullptr && options.warm_start && !warm->visits.empty()) {
    // Primal warm start from the previous iterate (interior by construction).
    app->Options()->SetNumericValue("bound_push", 1e-10);
    app->Options()->SetNumericValue("bound_frac", 1e-10);
    app->Options()->SetNumericValue("mu_init", 1e-5);
  }
  ProgramSolution solution;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    solution.message = "Ipopt failed to initialize";
    return solution;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
  solution = nlp->result;
  solution.iterations = IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
      solution.status = SolveStatus::kConverged;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
      solution.status = SolveStatus::kIterationLimit;
      break;
    case Ipopt::Diverging_Iterates:
      solution.status = SolveStatus::kDiverged;
      break;
    default:
      solution.status = SolveStatus::kSolverFailure;
  }
  solution.message = "ipopt status " + std::to_string(static_cast<int>(status));
  if (!solution.policy.empty()) solution.visits = TransientVisits(game, analysis, solution.policy);
  solution.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return solution;
}

}  // namespace hush
