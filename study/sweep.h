// `hush sweep SWEEP.yaml`: the jobs of a sweep file (sweep_file.h) over the
// ranks of a Cluster, on one machine or under mpirun, resumable.
//
// DIR (--out, default runs/sweep-<name>):
//   .hush-sweep.json    hush's marker: DIR is a sweep output
//   jobs/<id>/          one complete-or-absent directory per job (sweep_job.h)
//   results/            written by rank 0 once the jobs are done, as a whole:
//     results.csv, results.dat   one row per completed job, in the sweep
//                                file's order (pgfplots reads the .dat)
//     success_vs_<x>_<world>.png/.dat  physics success against each swept
//                                number x (correlation_weight, q, slip), per
//                                world, seeds pooled, 95% bands
//     summary.md, timings.json, sweep.yaml (the sweep file as run)
// A job whose directory is complete for the same parameters and world file
// is not run again; the table is the same whichever ranks ran what, and
// whatever the thread counts (the rows carry no timings).
#pragma once

#include <filesystem>
#include <optional>

#include "cluster/cluster.h"
#include "study/settings.h"
#include "study/status.h"
#include "study/sweep_file.h"

namespace hush {

struct SweepOptions {
  std::filesystem::path sweep;
  std::optional<std::filesystem::path> out;
  bool dry_run = false;  // list the jobs, their state and estimated cost; write nothing
  bool force = false;    // write into a DIR holding foreign files (kept untouched)
  bool wait = false;     // wait for another process writing DIR instead of refusing
  // Worker threads of this process, each running one job at a time;
  // 0: the machine's cores shared by the ranks on it.
  int threads = 0;
  StageProgress progress;  // "sweep jobs", on rank 0
};

// runs/sweep-<name>
std::filesystem::path DefaultSweepOut(const SweepSpec& sweep);

// Runs on every rank of `cluster` (rank 0 coordinates, writes results/ and
// prints the dry run or the closing line on stdout).
// Returns kDone, or kFailed when a job failed (the others are kept and the
// table holds them). Throws WorldError / std::invalid_argument on bad input
// and OutputError on a bad --out, before any job runs.
Status RunSweep(const SweepOptions& options, Cluster& cluster);

}  // namespace hush
