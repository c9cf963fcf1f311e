// hush's exit codes and the one mapping from what a command throws to them:
//   0  done
//   1  the run failed: a solver did not converge, or writing failed (the
//      message says which; an output directory is then left as it was)
//   2  bad input: world file (file:line), policy file, flags, --out
//   3  an expectation (--expect) did not hold
//   70 an internal error (a bug: please report it)
// 128 + N is an interruption by signal N (app/output_directory.h).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

#include "study/status.h"

namespace hush {

inline constexpr int kExitDone = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitExpectationFailed = 3;
inline constexpr int kExitInternalError = 70;

// The exit code of what a study came to: kDone 0, kFailed 1, kBadInput 2,
// kExpectationFailed 3.
int ExitCode(Status status);

// Runs `command` and returns its exit code; an exception it throws is printed
// as one `hush: error: ...` line on stderr and mapped to its exit code.
// With `report` false the line is not printed (the code is the same).
int RunCommand(const std::function<int()>& command);
int RunCommand(bool report, const std::function<int()>& command);

}  // namespace hush
