// The stepping core of hush.ParallelEnv (python/hush/__init__.py): one
// physics episode driven epoch by epoch from Python through the closed
// loop's own ClosedLoopEpisodeRun (abstraction/closed_loop.h), so the
// streams, links, waypoints, physics and outcomes are the closed loop's.
// Python holds the agents and the dicts; this core holds the episode.
//
// Per epoch: the robots observe their cells and the links of this epoch are
// drawn (what each robot hears: its teammates' poses and cells, kept with
// the epoch heard), Python reads the observations and gives the actions,
// and Step runs the epoch (waypoints of the grid actions, or held
// velocities), then observes the next boundary.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "abstraction/closed_loop.h"
#include "abstraction/physics_slip.h"
#include "abstraction/world_settings.h"
#include "python/arrays.h"
#include "python/bindings.h"
#include "render/scene.h"

namespace hush::python {
namespace {

// What robot i last heard from robot j.
struct Heard {
  Vec2 position;  // m
  int cell = 0;
  int epoch = 0;  // the epoch it was heard at
};

constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct EnvSettings {
  std::string comm;               // empty: the world's link
  bool velocity = false;          // action mode velocity (else cell)
  int max_steps = 0;              // 0: the world's evaluation.max_steps
  int stuck_epochs = 20;          // ClosedLoopOptions::stuck_epochs
  bool render = false;            // keep a record of the episode for render()
  int width = 640, height = 360;  // px, render()'s frames
};

class EnvCore {
 public:
  EnvCore(std::shared_ptr<World> world, const EnvSettings& settings);

  int robot_count() const { return n_; }
  int observation_size() const { return 5 + 5 * (n_ - 1); }
  py::array_t<float> ObservationLow() const;
  py::array_t<float> ObservationHigh() const;

  py::array_t<float> Reset(std::uint64_t seed);
  // Runs one epoch of `actions` ((n,) grid actions or (n, 2) velocities);
  // returns (observations, outcome or None, infos).
  py::tuple Step(const py::array& actions);
  py::object Render();
  bool done() const { return !run_ || run_->done(); }

 private:
  void Listen();
  py::array_t<float> Observations() const;
  py::list Infos(std::size_t first_event) const;

  std::shared_ptr<World> world_;
  std::shared_ptr<const GridAbstraction> problem_;
  EnvSettings settings_;
  int n_;
  CommSetting comm_;
  Policy unused_;  // the loop's policy (no rows); actions come from Python
  std::unique_ptr<ClosedLoop> loop_;
  ClosedLoopOptions options_;
  EpisodeRecord record_;
  std::unique_ptr<ClosedLoopEpisodeRun> run_;
  std::vector<Heard> heard_;  // [i * n + j]
  std::unique_ptr<SceneRenderer> renderer_;
};

EnvCore::EnvCore(std::shared_ptr<World> world, const EnvSettings& settings)
    : world_(std::move(world)),
      problem_(world_->grid()),
      settings_(settings),
      n_(problem_->game.num_agents()),
      comm_(settings.comm.empty() ? WorldComm(world_->spec())
                                  : ParseComm(settings.comm, WorldLink(world_->spec()).range)),
      unused_(problem_->game.num_joint_actions(),
              std::vector<std::vector<PolicyEntry>>(problem_->game.num_joint_states())) {
  const GridAbstraction& p = *problem_;
  if (settings.max_steps < 0) throw std::invalid_argument("max_steps must be >= 0");
  if (settings.stuck_epochs < 0) throw std::invalid_argument("stuck_epochs must be >= 0");
  loop_ = std::make_unique<ClosedLoop>(p.physics.physics, p.cells, p.map, p.game, p.analysis,
                                       unused_, PhysicsGridSlip(p.physics));
  options_.episodes = 1;
  options_.max_epochs =
      settings.max_steps > 0 ? settings.max_steps : world_->spec().evaluation.max_steps;
  options_.stuck_epochs = settings.stuck_epochs;
  options_.epoch_duration = p.physics.epoch;
  options_.believed_end = ToBelievedEnd(world_->spec().evaluation.believed_end);
}

py::array_t<float> EnvCore::ObservationLow() const {
  const Box& b = problem_->physics.physics.bounds;
  std::vector<float> low{float(b.min.x), float(b.min.y), -kInfinity, -kInfinity, 0.0f};
  for (int j = 1; j < n_; ++j)
    low.insert(low.end(), {0.0f, float(b.min.x), float(b.min.y), 0.0f, 0.0f});
  return MoveToArray(std::move(low), {observation_size()});
}

py::array_t<float> EnvCore::ObservationHigh() const {
  const Box& b = problem_->physics.physics.bounds;
  const float last_cell = float(problem_->cells.cell_count() - 1);
  const float age = float(options_.max_epochs);
  std::vector<float> high{float(b.max.x), float(b.max.y), kInfinity, kInfinity, last_cell};
  for (int j = 1; j < n_; ++j)
    high.insert(high.end(), {1.0f, float(b.max.x), float(b.max.y), last_cell, age});
  return MoveToArray(std::move(high), {observation_size()});
}

// The links of this epoch, and what each robot hears over them.
void EnvCore::Listen() {
  run_->ExchangeLinks();
  const std::span<const std::uint8_t> links = run_->links();
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      if (i == j || !links[PairIndex(i, j, n_)]) continue;
      heard_[i * n_ + j] = {run_->world().Position(RobotId{j}), run_->cells()[j], run_->epoch()};
    }
  }
}

// Row i: x, y, vx, vy, cell; per teammate j != i in order: link up, the
// heard x, y and cell, and the epochs since heard.
py::array_t<float> EnvCore::Observations() const {
  std::vector<float> obs;
  obs.reserve(static_cast<std::size_t>(n_) * observation_size());
  const std::span<const std::uint8_t> links = run_->links();
  for (int i = 0; i < n_; ++i) {
    const Vec2 x = run_->world().Position(RobotId{i}), v = run_->world().Velocity(RobotId{i});
    obs.insert(obs.end(),
               {float(x.x), float(x.y), float(v.x), float(v.y), float(run_->cells()[i])});
    for (int j = 0; j < n_; ++j) {
      if (j == i) continue;
      const Heard& h = heard_[i * n_ + j];
      const float up = links[PairIndex(i, j, n_)] ? 1.0f : 0.0f;  // the last epoch's when done
      obs.insert(obs.end(), {up, float(h.position.x), float(h.position.y), float(h.cell),
                             float(run_->epoch() - h.epoch)});
    }
  }
  return MoveToArray(std::move(obs), {n_, observation_size()});
}

py::array_t<float> EnvCore::Reset(std::uint64_t seed) {
  options_.seed = seed;
  run_.reset();
  run_ = std::make_unique<ClosedLoopEpisodeRun>(*loop_, comm_.link, options_, 0,
                                                settings_.render ? &record_ : nullptr);
  heard_.assign(static_cast<std::size_t>(n_) * n_, {});
  for (int i = 0; i < n_; ++i) {
    for (int j = 0; j < n_; ++j) {
      heard_[i * n_ + j] = {run_->world().Position(RobotId{j}),
                            problem_->game.initial_local_states()[j], 0};
    }
  }
  if (!run_->Observe()) Listen();
  return Observations();
}

// Per robot: its events of the epoch, its gaps to the teammates and links.
py::list EnvCore::Infos(std::size_t first_event) const {
  const std::vector<PhysicsEvent>& events = run_->world().events();
  const std::string outcome = run_->done() ? ToString(*run_->outcome()) : "";
  py::list infos;
  for (int i = 0; i < n_; ++i) {
    int contacts = 0, separations = 0;
    bool water = false;
    for (std::size_t k = first_event; k < events.size(); ++k) {
      const PhysicsEvent& e = events[k];
      const bool mine = e.robot.index == i || e.other.index == i;
      contacts += mine && e.kind == EventKind::kRobotContact ? 1 : 0;
      separations += mine && e.kind == EventKind::kSeparation ? 1 : 0;
      water = water || (mine && e.kind == EventKind::kWaterEntry);
    }
    py::dict info;
    info["cell"] = run_->cells()[i];
    info["epoch"] = run_->epoch();
    info["contacts"] = contacts;
    info["separations"] = separations;
    info["water"] = water;
    py::list links, gaps;
    const Vec2 x = run_->world().Position(RobotId{i});
    const double r = problem_->physics.physics.robots[i].radius;
    for (int j = 0; j < n_; ++j) {
      if (j == i) continue;
      links.append(run_->links()[PairIndex(i, j, n_)] != 0);
      gaps.append(Distance(x, run_->world().Position(RobotId{j})) - r -
                  problem_->physics.physics.robots[j].radius);
    }
    info["links"] = links;
    info["gaps"] = gaps;
    info["outcome"] = outcome.empty() ? py::object(py::none()) : py::str(outcome);
    infos.append(info);
  }
  return infos;
}

py::tuple EnvCore::Step(const py::array& actions) {
  if (done()) throw std::runtime_error("the episode is over: call reset()");
  const std::size_t first_event = run_->world().events().size();
  if (settings_.velocity) {
    const auto v = actions.cast<py::array_t<double, py::array::c_style | py::array::forcecast>>();
    if (v.ndim() != 2 || v.shape(0) != n_ || v.shape(1) != 2) {
      throw std::invalid_argument("velocity actions: one (vx, vy) per robot");
    }
    std::vector<Vec2> velocities(n_);
    for (int i = 0; i < n_; ++i) velocities[i] = {v.at(i, 0), v.at(i, 1)};
    py::gil_scoped_release release;
    run_->MoveAtVelocities(velocities);
  } else {
    const auto a = actions.cast<py::array_t<int, py::array::c_style | py::array::forcecast>>();
    if (a.ndim() != 1 || a.shape(0) != n_)
      throw std::invalid_argument("cell actions: one per robot");
    run_->SetActions({a.data(), static_cast<std::size_t>(n_)});
    py::gil_scoped_release release;
    run_->Move();
  }
  if (!run_->Observe()) Listen();
  const py::object outcome =
      run_->done() ? py::object(py::str(ToString(*run_->outcome()))) : py::object(py::none());
  return py::make_tuple(Observations(), outcome, Infos(first_event));
}

py::object EnvCore::Render() {
  if (!settings_.render) return py::none();
  if (!run_) throw std::runtime_error("render() before reset()");
  if (!renderer_) {
    FrameOptions frame;
    frame.width = settings_.width;
    frame.height = settings_.height;
    frame.ghosts = false;  // the teammates Python's agents imagine are not known here
    renderer_ = std::make_unique<SceneRenderer>(MakeScene(problem_->physics), frame);
  }
  const std::string outcome = run_->done() ? ToString(*run_->outcome()) : "";
  cv::Mat bgr;
  renderer_->Render(record_, record_.frame_count - 1,
                    {world_->spec().name, "python", comm_.text, outcome}, bgr);
  std::vector<std::uint8_t> rgb(bgr.total() * 3);
  cv::Mat out(bgr.rows, bgr.cols, CV_8UC3, rgb.data());
  cv::cvtColor(bgr, out, cv::COLOR_BGR2RGB);
  return MoveToArray(std::move(rgb), {bgr.rows, bgr.cols, 3});
}

}  // namespace

void BindEnv(py::module_& m) {
  py::class_<EnvCore>(m, "_EnvCore", "The C++ episode behind hush.ParallelEnv.")
      .def(py::init([](const py::object& world, const std::string& comm, const std::string& mode,
                       int max_steps, int stuck_epochs, bool render, int width, int height) {
             if (mode != "cell" && mode != "velocity") {
               throw std::invalid_argument("action_mode must be cell or velocity, not '" + mode +
                                           "'");
             }
             return std::make_unique<EnvCore>(WorldArgument(world),
                                              EnvSettings{comm, mode == "velocity", max_steps,
                                                          stuck_epochs, render, width, height});
           }),
           py::arg("world"), py::arg("comm"), py::arg("action_mode"), py::arg("max_steps"),
           py::arg("stuck_epochs"), py::arg("render"), py::arg("width"), py::arg("height"))
      .def_property_readonly("robot_count", &EnvCore::robot_count)
      .def_property_readonly("observation_low", &EnvCore::ObservationLow)
      .def_property_readonly("observation_high", &EnvCore::ObservationHigh)
      .def_property_readonly("done", &EnvCore::done)
      .def("reset", &EnvCore::Reset, py::arg("seed"))
      .def("step", &EnvCore::Step, py::arg("actions"))
      .def("render", &EnvCore::Render);
}

}  // namespace hush::python
