// libFuzzer harness for world files: ParseWorld on arbitrary bytes, then, on
// the small grid worlds that parse, the grid-abstraction checks
// (BuildGridAbstraction); on continuous worlds, the PhysicsWorld (which must
// accept whatever the parser accepted); and the report's use of the world's text. The only
// exception allowed out is WorldError, naming fuzz.yaml and a line of the input; anything else
// aborts so that libFuzzer reports it.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <string_view>

#include "abstraction/grid_abstraction.h"
#include "sim/physics_world.h"
#include "sim/world_file.h"

namespace {

// Games up to this many joint states are built: the fuzzer's time goes to
// the parser and the checks, not to large games.
constexpr double kMaxJointStates = 4096;

bool SmallEnough(const hush::WorldSpec& world) {
  double states = 1.0;
  for (size_t i = 0; i < world.grid.agents.size(); ++i) {
    states *= static_cast<double>(world.grid.rows) * world.grid.cols;
  }
  return states <= kMaxJointStates;
}

[[noreturn]] void Report(const char* what, const char* message) {
  std::fprintf(stderr, "world_file_fuzz: %s: %s\n", what, message);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hush::WorldSpec world = hush::ParseWorld(text, "fuzz.yaml");
    // What the report writes of the world must be valid JSON text.
    nlohmann::json report{{"name", world.name}, {"description", world.description}};
    report.dump();
    if (world.continuous) {
      const hush::PhysicsWorld physics(world.continuous->physics);
    } else if (SmallEnough(world)) {
      hush::BuildGridAbstraction(world);
    }
  } catch (const hush::WorldError& e) {
    const long lines = 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
    if (std::string_view(e.what()).rfind("fuzz.yaml:", 0) != 0 ||
        e.line() < hush::WorldError::kWholeFile || e.line() > lines) {
      Report("WorldError without the file or a line of it", e.what());
    }
  } catch (const std::exception& e) {
    Report("an exception other than WorldError escaped", e.what());
  } catch (...) {
    Report("a non-standard exception escaped", "");
  }
  return 0;
}
