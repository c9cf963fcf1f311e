// hush.synthesize, hush.Policy, hush.evaluate, hush.rollout, hush.run and
// hush.Statistics: the commands `hush synthesize`, `hush evaluate` and `hush
// run` as functions, each one call into the library (api/policies.h,
// api/hush.h, study/run.h) with the GIL released while it works.
#include "api/policies.h"

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <string>
#include <vector>

#include "abstraction/calibration_cache.h"
#include "abstraction/world_settings.h"
#include "app/progress.h"
#include "planning/baseline.h"
#include "planning/bounds.h"
#include "planning/game_fingerprint.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "study/evaluate.h"
#include "study/run.h"
#include "study/run_page.h"

namespace hush::python {

PolicyObject MakePolicyObject(std::string name, std::shared_ptr<const GridAbstraction> problem,
                              Policy policy) {
  PolicyObject object{std::move(name), std::move(problem), std::move(policy), {}, 0.0, {}};
  object.metrics = EvaluatePolicy(object.problem->game, object.problem->analysis, object.policy);
  object.imaginary_play_bound =
      ImaginaryPlayBound(object.metrics.total_correlation_bound, object.metrics.reach_avoid);
  return object;
}

namespace {

// The synthesis' warnings in the library's log too (hush.set_log_level).
void LogWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& warning : warnings) spdlog::warn("{}", warning);
}

PolicyObject SynthesizeFor(const py::object& world_argument, const std::string& policy,
                           std::optional<double> correlation_weight,
                           std::optional<unsigned long long> seed, int threads) {
  if (policy != "baseline" && policy != "min_dependency") {
    throw std::invalid_argument("policy must be baseline or min_dependency, not '" + policy + "'");
  }
  if (threads < 0) throw std::invalid_argument("threads must be >= 0");
  const std::shared_ptr<World> world = WorldArgument(world_argument);
  WorldSpec spec = world->spec();
  if (correlation_weight) {
    if (!std::isfinite(*correlation_weight) || *correlation_weight < 0.0) {
      throw std::invalid_argument("correlation_weight must be finite and >= 0");
    }
    spec.synthesis.correlation_weight = *correlation_weight;
  }
  if (seed) spec.synthesis.seed = *seed;
  std::shared_ptr<const GridAbstraction> problem = world->grid();
  py::gil_scoped_release release;
  ObtainedPolicy obtained = ObtainPolicy(spec, *problem, policy, threads);
  LogWarnings(obtained.warnings);
  PolicyObject made = MakePolicyObject(policy, std::move(problem), std::move(obtained.policy));
  made.warnings = std::move(obtained.warnings);
  return made;
}

// pi(a | s) as a dense (joint states, joint actions) array.
py::array_t<double> Table(const PolicyObject& p) {
  const int states = p.policy.num_states(), actions = p.policy.num_actions();
  std::vector<double> table(static_cast<std::size_t>(states) * actions, 0.0);
  for (int s = 0; s < states; ++s) {
    for (const PolicyEntry& e : p.policy.Row(s)) {
      table[static_cast<std::size_t>(s) * actions + e.action] = e.probability;
    }
  }
  return MoveToArray(std::move(table), {states, actions});
}

// The policy of a dense table on the game's transient states, each row
// checked: finite, >= 0, summing to 1 within 1e-6.
Policy PolicyFromTable(const GridAbstraction& problem,
                       py::array_t<double, py::array::c_style | py::array::forcecast> table) {
  const MarkovGame& game = problem.game;
  const int actions = game.num_joint_actions();
  if (table.ndim() != 2 || table.shape(0) != game.num_joint_states() || table.shape(1) != actions) {
    throw std::invalid_argument("the policy table must have shape (" +
                                std::to_string(game.num_joint_states()) + ", " +
                                std::to_string(actions) + ") (joint states, joint actions)");
  }
  const auto view = table.unchecked<2>();
  std::vector<double> dense;
  dense.reserve(problem.analysis.transient.size() * actions);
  for (const int s : problem.analysis.transient) {
    double sum = 0.0;
    for (int a = 0; a < actions; ++a) {
      const double p = view(s, a);
      if (!std::isfinite(p) || p < 0.0) {
        throw std::invalid_argument("policy table row " + std::to_string(s) +
                                    ": probabilities must be finite and >= 0");
      }
      sum += p;
      dense.push_back(p);
    }
    if (std::abs(sum - 1.0) > 1e-6) {
      throw std::invalid_argument("policy table row " + std::to_string(s) + " sums to " +
                                  std::to_string(sum) + ", not 1 (a transient joint state)");
    }
  }
  return PolicyFromDense(game, problem.analysis, dense);
}

// The table of a callable f(cells) -> joint action index or probabilities,
// called once per transient joint state.
py::array_t<double> TableOfCallable(const GridAbstraction& problem, const py::function& f) {
  const MarkovGame& game = problem.game;
  const int actions = game.num_joint_actions();
  std::vector<double> table(static_cast<std::size_t>(game.num_joint_states()) * actions, 0.0);
  std::vector<int> cells(game.num_agents());
  for (const int s : problem.analysis.transient) {
    game.DecodeState(s, cells);
    const py::object out = f(py::tuple(py::cast(cells)));
    double* row = table.data() + static_cast<std::size_t>(s) * actions;
    if (py::isinstance<py::int_>(out)) {
      const int a = out.cast<int>();
      if (a < 0 || a >= actions) {
        throw std::invalid_argument("the policy function gave joint action " + std::to_string(a) +
                                    " at state " + std::to_string(s) + " (0.." +
                                    std::to_string(actions - 1) + ")");
      }
      row[a] = 1.0;
      continue;
    }
    const auto probabilities = out.cast<std::vector<double>>();
    if (static_cast<int>(probabilities.size()) != actions) {
      throw std::invalid_argument(
          "the policy function gave " + std::to_string(probabilities.size()) +
          " probabilities at state " + std::to_string(s) + ", not " + std::to_string(actions));
    }
    std::copy(probabilities.begin(), probabilities.end(), row);
  }
  return MoveToArray(std::move(table), {game.num_joint_states(), actions});
}

// A Policy object, a table or a callable as a policy of `world`'s game.
PolicyObject PolicyArgument(const World& world, const py::object& policy) {
  const std::shared_ptr<const GridAbstraction>& problem = world.grid();
  if (py::isinstance<PolicyObject>(policy)) {
    const auto& given = policy.cast<const PolicyObject&>();
    if (GameFingerprint(given.problem->game) != GameFingerprint(problem->game)) {
      throw std::invalid_argument("the policy '" + given.name +
                                  "' is of another game than world '" + world.spec().name + "'s");
    }
    return given;
  }
  if (py::isinstance<py::function>(policy)) {
    return MakePolicyObject("callable", problem,
                            PolicyFromTable(*problem, TableOfCallable(*problem, policy)));
  }
  return MakePolicyObject("table", problem, PolicyFromTable(*problem, policy.cast<py::array>()));
}

EvaluationRequest Request(const std::string& name, const std::optional<std::string>& comm,
                          long long episodes, std::optional<std::uint64_t> seed, int threads,
                          std::optional<int> max_epochs, std::optional<int> calibrate) {
  EvaluationRequest request;
  request.policy = name;
  request.comm = comm.value_or("");
  request.episodes = episodes;
  request.seed = seed;
  request.threads = threads;
  request.max_epochs = max_epochs;
  request.calibrate = calibrate;
  request.calibration_cache = DefaultCalibrationCache().value_or(std::filesystem::path());
  return request;
}

StatisticsObject Evaluate(const py::object& world_argument, const py::object& policy,
                          const std::optional<std::string>& comm, long long episodes,
                          std::optional<std::uint64_t> seed, int threads,
                          std::optional<int> max_epochs, std::optional<int> calibrate) {
  const std::shared_ptr<World> world = WorldArgument(world_argument);
  if (py::isinstance<py::str>(policy)) {
    EvaluationRequest request =
        Request(policy.cast<std::string>(), comm, episodes, seed, threads, max_epochs, calibrate);
    py::gil_scoped_release release;
    WorldStatistics stats = EvaluateWorld(world->spec(), request);
    LogWarnings(stats.synthesis_warnings);
    return {std::make_shared<const WorldSpec>(world->spec()), std::move(request), std::move(stats)};
  }
  const PolicyObject given = PolicyArgument(*world, policy);
  EvaluationRequest request =
      Request(given.name, comm, episodes, seed, threads, max_epochs, calibrate);
  py::gil_scoped_release release;
  WorldStatistics stats = EvaluateWorld(world->spec(), request, given.policy);
  stats.synthesis_warnings = given.warnings;  // a hush.Policy keeps its synthesis' warnings
  return {std::make_shared<const WorldSpec>(world->spec()), std::move(request), std::move(stats)};
}

// The main job (RunMainJob) on a copy of the world with the grid episodes
// and seed given; progress bars on stderr unless quiet.
MainJobResult Run(const py::object& world, const std::optional<std::filesystem::path>& out,
                  long long physics_episodes, std::optional<long long> episodes,
                  std::optional<unsigned long long> seed, int threads, bool force, bool quiet) {
  WorldSpec spec = py::isinstance<World>(world) ? world.cast<const World&>().spec()
                                                : LoadWorld(world.cast<std::filesystem::path>());
  if (episodes) spec.evaluation.episodes = *episodes;
  if (seed) spec.evaluation.seed = *seed;
  MainJobOptions options;
  options.out = out;
  options.physics_episodes = physics_episodes;
  options.threads = threads;
  options.force = force;
  py::gil_scoped_release release;
  StagedProgress bar(quiet);
  options.progress = [&bar](const std::string& stage, long long done, long long total) {
    bar.Update(stage, done, total);
  };
  MainJobResult result = RunMainJob(spec, options);
  bar.Finish();
  return result;
}

void BindPolicy(py::module_& m) {
  py::class_<PolicyObject>(m, "Policy", R"doc(
A joint policy of a world's grid game (hush.synthesize) with its exact
figures under full communication.)doc")
      .def_readonly("name", &PolicyObject::name)
      .def_readonly("warnings", &PolicyObject::warnings,
                    "The synthesis' warnings, each with the fix it suggests (pi_MD: a fail-fast "
                    "optimum, a low reach-avoid value); empty for pi_base and given tables.")
      .def_property_readonly("table", &Table,
                             "pi(a | s) as a (joint states, joint actions) float64 array; rows of "
                             "absorbing states are 0.")
      .def_property_readonly(
          "v", [](const PolicyObject& p) { return p.metrics.reach_avoid; },
          "v_full: the reach-avoid probability with full communication.")
      .def_property_readonly("expected_length",
                             [](const PolicyObject& p) { return p.metrics.expected_length; })
      .def_property_readonly(
          "total_correlation",
          [](const PolicyObject& p) { return p.metrics.total_correlation_bound; },
          "C-bar: the bound on the total correlation between the robots (nats).")
      .def_readonly("bound", &PolicyObject::imaginary_play_bound,
                    "Theorem 1: v - sqrt(1 - exp(-C-bar)), a lower bound on the reach-avoid "
                    "probability under any communication.")
      .def_property_readonly(
          "occupancy",
          [](const PolicyObject& p) {
            py::list out;
            for (int i = 0; i < p.problem->game.num_agents(); ++i) {
              out.append(MoveToArray(CellOccupancy(*p.problem, p.policy, i),
                                     {p.problem->map.rows, p.problem->map.cols}));
            }
            return out;
          },
          "Per robot, its occupancy measure x(s) summed over its actions: a (rows, cols) "
          "float64 array of expected visits (the heatmaps of `hush run`).")
      .def(
          "to_csv",
          [](const PolicyObject& p, const std::filesystem::path& path) {
            WritePolicyCsv(p.policy, p.problem->game, path);
          },
          py::arg("path"),
          "Writes the policy CSV `hush synthesize` writes (readable by `hush evaluate --policy "
          "FILE` and hush.evaluate(world, policy=FILE)).")
      .def("__repr__", [](const PolicyObject& p) {
        return "<hush.Policy " + p.name + ": v " + std::to_string(p.metrics.reach_avoid) +
               ", C-bar " + std::to_string(p.metrics.total_correlation_bound) + ">";
      });

  m.def("synthesize", &SynthesizeFor, py::arg("world"), py::arg("policy") = "min_dependency",
        py::arg("correlation_weight") = py::none(), py::arg("seed") = py::none(),
        py::arg("threads") = 0, R"doc(
Synthesizes pi_base (policy="baseline") or pi_MD (policy="min_dependency")
on the world's grid game as `hush synthesize` does. world: a World or a path.
correlation_weight: beta of the CCP (default the world's); seed: the random
CCP starts' (synthesis.seed); threads: 0 all cores (results do not depend on
it). Raises hush.SolverError when no policy is found.)doc");
}

// A figure of both sides: the physics' and the grid's (None where the grid
// has none, e.g. separation and stuck).
struct Sides {
  Fraction physics;
  std::optional<Fraction> grid;
};

Sides SidesOf(const StatisticsObject& s, const std::string& metric, bool grid) {
  Sides sides{FigureOf(s.statistics, metric), std::nullopt};
  if (grid) sides.grid = FigureOf(s.statistics, metric + ".grid");
  return sides;
}

// A part of report.json (EvaluationReport) as Python objects.
py::object ReportPart(const StatisticsObject& s, const char* key) {
  const std::string text = EvaluationReport(*s.world, s.statistics, s.request, {})[key].dump();
  return py::module_::import("json").attr("loads")(text);
}

void BindSides(py::class_<StatisticsObject>& c) {
  const std::pair<const char*, bool> metrics[] = {
      {"success", true},    {"collision_rate", true}, {"separation_rate", false},
      {"water_rate", true}, {"stuck_rate", false},    {"timeout_rate", true},
      {"swap_rate", true},  {"failure_rate", false}};
  for (const auto& [metric, grid] : metrics) {
    const std::string name = metric;
    const bool both = grid;
    c.def_property_readonly(
        metric, [name, both](const StatisticsObject& s) { return SidesOf(s, name, both); },
        ("The figure " + name + " of the physics (.physics) and the grid (.grid" +
         (both ? "" : ", None") + "), Fractions with Wilson 95% intervals.")
            .c_str());
  }
  for (const char* key : {"failures", "per_episode", "closest_gap_m", "to_goal"}) {
    c.def_property_readonly(
        key, [key](const StatisticsObject& s) { return ReportPart(s, key); },
        (std::string("report.json's \"") + key + "\" as a dict.").c_str());
  }
}

void BindStatistics(py::module_& m) {
  py::class_<Sides>(m, "Sides", "A figure of the physics and of the grid.")
      .def_readonly("physics", &Sides::physics)
      .def_readonly("grid", &Sides::grid)
      .def("__repr__", [](const Sides& s) {
        return "<hush.Sides physics " + std::to_string(s.physics.value) + ", grid " +
               (s.grid ? std::to_string(s.grid->value) : std::string("-")) + ">";
      });
  py::class_<Fraction>(m, "Fraction", "A fraction of the episodes with its Wilson 95% interval.")
      .def_readonly("rate", &Fraction::value)
      .def_readonly("low", &Fraction::low)
      .def_readonly("high", &Fraction::high)
      .def_readonly("count", &Fraction::count)
      .def_readonly("episodes", &Fraction::episodes)
      .def("__repr__", [](const Fraction& f) {
        return "<hush.Fraction " + std::to_string(f.value) + " [" + std::to_string(f.low) + ", " +
               std::to_string(f.high) + "] of " + std::to_string(f.episodes) + ">";
      });
  py::class_<ExpectationResult>(m, "ExpectationResult",
                                "An expectation checked (Statistics.check); truthy when it holds.")
      .def_property_readonly("text", [](const ExpectationResult& r) { return r.expectation.text; })
      .def_readonly("holds", &ExpectationResult::holds)
      .def_readonly("figure", &ExpectationResult::figure)
      .def("__bool__", [](const ExpectationResult& r) { return r.holds; })
      .def("__str__", [](const ExpectationResult& r) { return Describe(r); });
  py::class_<StatisticsObject> statistics(m, "Statistics", R"doc(
What hush.evaluate / hush.rollout measured: the fields of `hush evaluate`'s
report.json (Statistics.report() is that dict), the rates as Fractions.)doc");
  BindSides(statistics);
  statistics
      .def_property_readonly("world", [](const StatisticsObject& s) { return s.statistics.world; })
      .def_property_readonly("policy",
                             [](const StatisticsObject& s) { return s.statistics.policy; })
      .def_property_readonly("comm",
                             [](const StatisticsObject& s) { return s.statistics.comm.text; })
      .def_property_readonly("episodes",
                             [](const StatisticsObject& s) { return s.statistics.episodes; })
      .def_property_readonly("seed", [](const StatisticsObject& s) { return s.statistics.seed; })
      .def_property_readonly("max_epochs",
                             [](const StatisticsObject& s) { return s.statistics.max_epochs; })
      .def(
          "figure",
          [](const StatisticsObject& s, const std::string& metric) {
            return FigureOf(s.statistics, metric);
          },
          py::arg("metric"),
          "The Fraction of a metric of `hush evaluate --expect` (e.g. collision_rate.grid).")
      .def(
          "check",
          [](const StatisticsObject& s, const std::string& text) {
            return Check(ParseExpectation(text), s.statistics);
          },
          py::arg("expectation"), R"doc(
Checks "METRIC OP VALUE" (e.g. "success>=0.9"): holds only when the whole
Wilson 95% interval lies on the expected side. Truthy when it holds.)doc")
      .def(
          "report",
          [](const StatisticsObject& s) {
            const std::string text = EvaluationReport(*s.world, s.statistics, s.request, {}).dump();
            return py::module_::import("json").attr("loads")(text);
          },
          "report.json of `hush evaluate` as a dict (the version fields included).")
      .def(
          "summary", [](const StatisticsObject& s) { return EvaluationSummary(s.statistics, {}); },
          "summary.md of `hush evaluate`: the figures side by side, the warnings.")
      .def_property_readonly(
          "warnings", [](const StatisticsObject& s) { return EvaluationWarnings(s.statistics); })
      .def_property_readonly(
          "physics_outcomes",
          [](const StatisticsObject& s) {
            std::vector<std::string> out;
            for (const ClosedLoopEpisode& e : s.statistics.physics_episodes)
              out.emplace_back(ToString(e.outcome));
            return out;
          },
          "Each physics episode's outcome (success, contact, separation, water, stuck, timeout).");
}

void BindFunctions(py::module_& m) {
  m.def("evaluate", &Evaluate, py::arg("world"), py::arg("policy") = "min_dependency",
        py::arg("comm") = py::none(), py::arg("episodes") = 1000, py::arg("seed") = py::none(),
        py::arg("threads") = 0, py::arg("max_epochs") = py::none(),
        py::arg("calibrate") = py::none(), R"doc(
Runs a policy in Box2D and on the grid game, as `hush evaluate` does, and
returns hush.Statistics. world: a World or a path. policy: "baseline",
"min_dependency", a policy CSV path, or a hush.Policy / table / callable (as
hush.rollout). comm: full | none | bernoulli:Q | loss:P | los[:RANGE]
(default the world's). seed: default the world's evaluation.seed. threads: 0
all cores (figures do not depend on it).)doc");
  m.def(
      "rollout",
      [](const py::object& world, const py::object& policy, long long episodes, int threads,
         const std::optional<std::string>& comm, std::optional<std::uint64_t> seed,
         std::optional<int> max_epochs) {
        return Evaluate(world, policy, comm, episodes, seed, threads, max_epochs, std::nullopt);
      },
      py::arg("world"), py::arg("policy"), py::arg("episodes") = 1000, py::arg("threads") = 0,
      py::arg("comm") = py::none(), py::arg("seed") = py::none(),
      py::arg("max_epochs") = py::none(),
      R"doc(
Runs `episodes` episodes of a joint policy in C++ threads (physics and grid)
and returns hush.Statistics. policy: a hush.Policy, a (joint states, joint
actions) NumPy table (rows of transient states summing to 1), or a callable
f(cells) -> joint action index or probabilities, with cells the tuple of the
robots' cells, called once per transient joint state up front to build the
table (no Python call per step).)doc");
  py::class_<MainJobResult>(m, "RunResult", "What hush.run wrote.")
      .def_readonly("out", &MainJobResult::out, "the run directory (pathlib.Path)")
      .def_property_readonly(
          "min_dependency_found", [](const MainJobResult& r) { return r.status == Status::kDone; },
          "False when no pi_MD was found (report.json and the page say why)")
      .def_readonly("seconds", &MainJobResult::seconds, "the whole job's wall time")
      .def("__repr__", [](const MainJobResult& r) {
        return "RunResult(out='" + r.out.string() +
               "', min_dependency_found=" + (r.status == Status::kDone ? "True" : "False") + ")";
      });
  m.def("run", &Run, py::arg("world"), py::arg("out") = py::none(),
        py::arg("physics_episodes") = 300, py::arg("episodes") = py::none(),
        py::arg("seed") = py::none(), py::arg("threads") = 0, py::arg("force") = false,
        py::arg("quiet") = true, R"doc(
The main job, as `hush run WORLD --out OUT` does: synthesizes both policies,
evaluates them on the grid (episodes: default the world's) and in Box2D
(physics_episodes per policy and link) and writes the run directory (default
runs/<world>-<timestamp>; the rules of README's "output directory"; force as
--force). Returns a RunResult: out (the directory), min_dependency_found,
seconds. Raises
hush.OutputError for a refused out, before any work.)doc");
}

}  // namespace

void BindPolicies(py::module_& m) {
  BindPolicy(m);
  BindStatistics(m);
  BindFunctions(m);
}

}  // namespace hush::python
