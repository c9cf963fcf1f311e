// libFuzzer harness for sweep files: ParseSweep on arbitrary bytes. The only
// exception allowed out is WorldError naming fuzz/sweep.yaml; anything else
// aborts so that libFuzzer reports it. Jobs that parse must be sound: a
// world, episodes in range, and at most kMaxSweepJobs of them.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "study/sweep_file.h"

namespace {

[[noreturn]] void Report(const char* what, const char* message) {
  std::fprintf(stderr, "sweep_file_fuzz: %s: %s\n", what, message);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const hush::SweepSpec sweep = hush::ParseSweep(text, "fuzz/sweep.yaml");
    if (sweep.jobs.empty() || sweep.jobs.size() > hush::kMaxSweepJobs) {
      Report("bad job count", sweep.name.c_str());
    }
    for (const hush::SweepJob& job : sweep.jobs) {
      if (job.world.empty() || job.policy.empty() || job.episodes < 1) {
        Report("an unsound job", job.world.c_str());
      }
    }
  } catch (const hush::WorldError& e) {
    if (e.file() != "fuzz/sweep.yaml" || e.line() < hush::WorldError::kWholeFile)
      Report("error names no place", e.what());
  } catch (const std::exception& e) {
    Report("unexpected exception", e.what());
  }
  return 0;
}
