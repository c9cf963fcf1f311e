// Sweep files (docs/sweep-format.md): the worlds of a study and the
// parameters to vary over them, expanded into jobs. A job is one `hush
// evaluate`: one policy of one world under one link, physics and grid.
//
//   name: beta_and_link
//   worlds: [../worlds/paper_two_agent.yaml]   # relative to the sweep file
//   vary:                                       # the cross product, per world
//     policy: [baseline, min_dependency]
//     correlation_weight: [0.1, 0.4]
//     comm: [none, bernoulli:0.5, full]          # or q: [0, 0.5, 1]
//     seed: [1, 2]
//   jobs:                                       # explicit jobs, besides
//     - {world: ../worlds/lake_bridge.yaml, comm: los}
//   episodes: 500
//   outputs: report                             # or full: heatmaps and a video
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/fnv1a.h"  // Fnv1aHex, for the job keys
#include "sim/world_file.h"

namespace hush {

// Upper bound on the jobs of one sweep file (a cross product grows fast).
inline constexpr std::size_t kMaxSweepJobs = 100'000;

enum class SweepOutputs { kReport, kFull };
inline constexpr std::array<SettingName<SweepOutputs>, 2> kSweepOutputNames{
    {{"report", SweepOutputs::kReport}, {"full", SweepOutputs::kFull}}};

// One job; unset parameters are the world's own.
struct SweepJob {
  std::filesystem::path world;  // resolved against the sweep file's directory
  std::string policy;           // baseline | min_dependency | a policy CSV (resolved)
  // The world and policy files as written (normalized), relative to the
  // sweep file: keys and the table do not depend on the working directory.
  std::string world_text;
  std::string policy_text;
  int policy_line = 0, policy_column = 0;    // where the policy is named; 0: the job's place
  std::optional<double> correlation_weight;  // beta (min_dependency only; unset for the others)
  std::string comm;                          // a --comm text (api/hush.h); empty: the world's
  std::optional<BelievedEndSetting> believed_end;
  std::optional<double> slip;         // the world's given slip (grid.slip, or abstraction.slip
                                      // and a slip of the physics' own, see SetSlip)
  std::optional<std::uint64_t> seed;  // evaluation seed
  long long episodes = 1000;          // physics episodes, and as many on the grid
  std::optional<int> max_epochs;
  std::optional<int> calibrate;  // trials per (cell, action), as --calibrate
  int line = 0;                  // where the job comes from in the sweep file
  int column = 0;
};

struct SweepSpec {
  std::filesystem::path source;
  std::string name;  // default: the file's stem
  std::string description;
  SweepOutputs outputs = SweepOutputs::kReport;
  // The cross product of `vary` for every world in order (the last key
  // varying fastest, keys in the order written), then the explicit jobs;
  // a job equal to an earlier one is dropped.
  std::vector<SweepJob> jobs;
  std::vector<std::string> warnings;  // dropped duplicates, parameters that do not apply
};

// Parses a sweep file. Throws WorldError (file, line, column, what is wrong)
// on unreadable files, YAML it does not accept (as world files), unknown or
// duplicate keys, bad values, lists that are empty, and more than
// kMaxSweepJobs jobs. The worlds themselves are not read here.
SweepSpec LoadSweep(const std::filesystem::path& path);
SweepSpec ParseSweep(std::string_view text, const std::filesystem::path& name);

// The world of `job` loaded and edited as the job says (correlation weight,
// slip, believed end). Throws WorldError for a bad world file.
WorldSpec JobWorld(const SweepJob& job);
// The same edits on a loaded world.
void ApplyJob(const SweepJob& job, WorldSpec& world);

// The job's parameters as one canonical line "key=value;..." (the world and
// a policy file by their paths as written and the FNV-1a hashes of their
// bytes, so an edited file makes another job), the outputs, and hush's
// version and source commit (VersionText: another build's jobs run again):
// what a completed job directory is matched by on resumption.
std::string JobKey(const SweepJob& job, SweepOutputs outputs);

}  // namespace hush
