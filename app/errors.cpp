#include "app/errors.h"

#include <cstdio>
#include <exception>

#include "api/policies.h"
#include "sim/input_error.h"
#include "study/output_directory.h"

namespace hush {
namespace {

bool reporting = true;

int Report(const char* kind, const std::exception& error, int code) {
  if (reporting) std::fprintf(stderr, "hush: %s: %s\n", kind, error.what());
  return code;
}

}  // namespace

int ExitCode(Status status) {
  switch (status) {
    case Status::kDone:
      return kExitDone;
    case Status::kFailed:
      return kExitRunFailed;
    case Status::kBadInput:
      return kExitBadInput;
    case Status::kExpectationFailed:
      return kExitExpectationFailed;
  }
  return kExitInternalError;
}

int RunCommand(bool report, const std::function<int()>& command) {
  reporting = report;
  const int code = RunCommand(command);
  reporting = true;
  return code;
}

int RunCommand(const std::function<int()>& command) {
  try {
    return command();
  } catch (const WorldError& e) {
    return Report("error", e, kExitBadInput);
  } catch (const OutputWriteError& e) {
    return Report("error", e, kExitRunFailed);
  } catch (const OutputError& e) {
    return Report("error", e, kExitBadInput);
  } catch (const std::invalid_argument& e) {
    return Report("error", e, kExitBadInput);
  } catch (const SolverError& e) {
    return Report("error", e, kExitRunFailed);
  } catch (const std::runtime_error& e) {
    return Report("error", e, kExitRunFailed);
  } catch (const std::exception& e) {
    return Report("internal error", e, kExitInternalError);
  }
}

}  // namespace hush
