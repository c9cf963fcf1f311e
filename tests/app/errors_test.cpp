#include "app/errors.h"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>

#include "api/policies.h"
#include "sim/input_error.h"
#include "study/output_directory.h"

namespace hush {
namespace {

template <typename Error>
int ExitCodeOf(const Error& error) {
  return RunCommand([&]() -> int { throw error; });
}

TEST(ExitCodes, EachErrorKindHasItsCode) {
  EXPECT_EQ(RunCommand([] { return 0; }), kExitDone);
  EXPECT_EQ(RunCommand([] { return kExitRunFailed; }), kExitRunFailed);
  // Bad input: world files, flags and policy files, --out.
  EXPECT_EQ(ExitCodeOf(WorldError("w.yaml", 3, "bad")), kExitBadInput);
  EXPECT_EQ(ExitCodeOf(std::invalid_argument("policy.csv:2: bad row")), kExitBadInput);
  EXPECT_EQ(ExitCodeOf(OutputError("--out /: refused")), kExitBadInput);
  // The run failed: a solver, a write.
  EXPECT_EQ(ExitCodeOf(SolverError("the baseline LP failed")), kExitRunFailed);
  EXPECT_EQ(ExitCodeOf(OutputWriteError("cannot write x: No space left on device")),
            kExitRunFailed);
  // Anything else is hush's own fault.
  EXPECT_EQ(ExitCodeOf(std::logic_error("broken invariant")), kExitInternalError);
  EXPECT_EQ(ExitCodeOf(std::bad_alloc()), kExitInternalError);
}

TEST(ExitCodes, TheMessageNamesTheErrorOnOneLine) {
  ::testing::internal::CaptureStderr();
  RunCommand([]() -> int { throw WorldError("w.yaml", 3, "unknown key `x`"); });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "hush: error: w.yaml:3: unknown key `x`\n");
  ::testing::internal::CaptureStderr();
  RunCommand([]() -> int { throw std::logic_error("oops"); });
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "hush: internal error: oops\n");
}

}  // namespace
}  // namespace hush
