// The parts of the extension hush._hush, each binding one concern
// (docs/python.md documents what Python sees).
#pragma once

#include <pybind11/pybind11.h>

#include <memory>

#include "python/objects.h"

namespace hush::python {

namespace py = pybind11;

void BindWorld(py::module_& module);     // World, Grid, load_world
void BindPolicies(py::module_& module);  // Policy, synthesize, evaluate, rollout, run, Statistics
void BindEnv(py::module_& module);       // the stepping core of ParallelEnv

// A World argument, or a world file's path (loaded; WorldError on a bad file).
std::shared_ptr<World> WorldArgument(const py::object& world);

}  // namespace hush::python
