// One job of a sweep: its directory, its run, and its row of the results
// table. A job directory (DIR/jobs/<id>) is an OutputDirectory, so it is
// either absent or complete: report.json, summary.md and policy.csv as
// `hush evaluate --out` writes them, result.json (the row and the job's key),
// and with `outputs: full` the grid occupancy heatmap of every robot and a
// video of episode 0 in the physics (video.mp4, its last frame video.png).
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "planning/memory_estimate.h"
#include "study/report.h"
#include "study/sweep_file.h"

namespace hush {

// The job's directory name: the world file's stem and 12 hex digits of its key.
std::string JobId(const SweepJob& job, const std::string& key);

// Runs `job` with `threads` threads and writes its directory `dir`
// (replacing an earlier, incomplete or outdated, one of hush's). Returns the
// row (RowJson), with the key under "key", the job's warnings
// (EvaluationWarnings, not logged) under "warnings" and its time in seconds
// under "seconds".
Json RunJob(const SweepJob& job, SweepOutputs outputs, const std::string& key,
            const std::filesystem::path& dir, int threads);

// The row of a completed job directory when its key is `key`; nullopt when
// the directory is absent, incomplete, or of other parameters.
std::optional<Json> CompletedRow(const std::filesystem::path& dir, const std::string& key);

// The paper's names of the two policies (pi_base, pi_MD); a policy file by
// its file name.
std::string PolicyName(const std::string& policy);

// A rough cost of the job in seconds on one core, for the order in which
// jobs are handed out (the costliest first) and for --dry-run, from its
// game's dimensions (CheckGridWorld). With `outputs: full`, the heatmaps and
// the video of episode 0 too.
double EstimatedSeconds(const SweepJob& job, const WorldSpec& world, const GameDimensions& game,
                        SweepOutputs outputs);

}  // namespace hush
