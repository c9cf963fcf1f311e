// The extension hush._hush: its exceptions, its logging, and the bindings
// of world.cpp, policies.cpp and env.cpp. The package python/hush/ re-exports
// it (docs/python.md).
#include <pybind11/pybind11.h>
#include <spdlog/spdlog.h>

#include <stdexcept>
#include <string>

#include "api/policies.h"
#include "python/bindings.h"
#include "sim/world_file.h"
#include "study/output_directory.h"

namespace hush::python {
namespace {

// hush's errors as Python exceptions, with the command line's message
// (file:line:column for world files): WorldError (a ValueError),
// SolverError (a RuntimeError), OutputError (a ValueError: a refused
// output directory), OutputWriteError (OSError); std::invalid_argument is
// pybind11's ValueError.
void RegisterExceptions(py::module_& m) {
  static py::exception<WorldError> world_error(m, "WorldError", PyExc_ValueError);
  static py::exception<SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_ValueError);
  world_error.attr("__doc__") = "A bad world file: 'file:line:column: message' (a ValueError).";
  solver_error.attr("__doc__") = "A solver failure that leaves no policy (a RuntimeError).";
  output_error.attr("__doc__") = "A refused output directory, before any work (a ValueError).";
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const WorldError& e) {
      world_error(e.what());
    } catch (const SolverError& e) {
      solver_error(e.what());
    } catch (const OutputWriteError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const OutputError& e) {
      output_error(e.what());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_hush, m) {
  m.doc() = "hush: multi-robot navigation that plans not to talk (docs/python.md)";
  RegisterExceptions(m);
  // The library logs its progress through spdlog; Python callers see
  // warnings and errors unless they ask for more.
  spdlog::set_level(spdlog::level::warn);
  m.def(
      "set_log_level",
      [](const std::string& level) {
        const auto parsed = spdlog::level::from_str(level);
        if (parsed == spdlog::level::off && level != "off") {
          throw std::invalid_argument("unknown log level '" + level +
                                      "' (trace, debug, info, warn, error, off)");
        }
        spdlog::set_level(parsed);
      },
      py::arg("level"), "The library's log level: trace, debug, info, warn (default), error, off.");
  BindWorld(m);
  BindPolicies(m);
  BindEnv(m);
}

}  // namespace hush::python
