// What a study came to, beside what it throws (input errors, solver and
// write failures: see each function). The command line maps each to an exit
// code (app/errors.h); a library caller reads it as it is.
#pragma once

namespace hush {

enum class Status {
  kDone,
  // Finished, with a part that failed and is reported in the output: no
  // pi_MD was found, or a sweep job failed.
  kFailed,
  // Under MPI, on a rank other than 0: rank 0 found the input bad and
  // threw (it alone reports it).
  kBadInput,
  kExpectationFailed,  // an expectation on the figures did not hold
};

}  // namespace hush
