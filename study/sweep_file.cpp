#include "study/sweep_file.h"

#include <cstdio>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "api/hush.h"
#include "sim/limits.h"
#include "sim/yaml_document.h"
#include "study/version.h"

namespace hush {
namespace {

constexpr char kKind[] = "sweep file";

// The keys a job may set, in `vary`, in `jobs` items and at the top level
// (there as every job's default).
const std::set<std::string> kVaryKeys = {
    "policy", "correlation_weight", "comm", "q", "believed_end", "slip", "seed", "episodes"};
const std::set<std::string> kJobOnlyKeys = {"world", "max_epochs", "calibrate"};

std::string Number(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

class SweepParser : public YamlReader {
 public:
  explicit SweepParser(std::filesystem::path file) : YamlReader(std::move(file)) {
    columns_ = true;
  }

  SweepSpec Parse(std::string_view text) {
    const YamlNode root = ReadYamlDocument(text, file_, kKind);
    std::set<std::string> top = {"name", "description", "worlds",     "vary",
                                 "jobs", "outputs",     "max_epochs", "calibrate"};
    top.insert(kVaryKeys.begin(), kVaryKeys.end());
    ExpectMap(root, "the sweep", top);
    SweepSpec sweep;
    sweep.source = file_;
    if (auto* v = root.Find("name")) sweep.name = Text(*v, "name", false);
    if (sweep.name.empty()) sweep.name = file_.stem().string();
    if (auto* v = root.Find("description")) sweep.description = Text(*v, "description", true);
    if (auto* v = root.Find("outputs")) sweep.outputs = OneOf(*v, "outputs", kSweepOutputNames);
    CommOrQ(root, "the sweep");
    SweepJob defaults;
    defaults.policy = defaults.policy_text = "min_dependency";
    for (size_t k = 0; k < root.items.size(); k += 2) {
      const std::string& key = root.items[k].scalar;
      if (kVaryKeys.count(key) || key == "max_epochs" || key == "calibrate") {
        Set(defaults, key, root.items[k + 1], key);
      }
    }
    defaults.line = 1;
    if (auto* v = root.Find("worlds"))
      ExpandWorlds(*v, root.Find("vary"), defaults, sweep);
    else if (auto* key = root.FindKey("vary")) {
      Fail(*key, "`vary` varies the jobs of `worlds`, but the sweep has no `worlds`");
    }
    if (auto* v = root.Find("jobs")) AddExplicitJobs(*v, defaults, sweep);
    if (sweep.jobs.empty()) Fail(root, "the sweep has no jobs: give `worlds` or `jobs`");
    if (beta_dropped_) {
      sweep.warnings.push_back(
          "correlation_weight applies to min_dependency only: the other policies run once per "
          "remaining setting");
    }
    if (duplicates_ > 0) {
      sweep.warnings.push_back(std::to_string(duplicates_) +
                               " jobs equal to earlier ones are run once");
    }
    return sweep;
  }

 private:
  // One mapping may give the link as `comm` or as `q`, not both.
  void CommOrQ(const YamlNode& map, const std::string& what) const {
    if (map.Find("comm") && map.Find("q")) {
      Fail(*map.FindKey("q"), what + " sets both `comm` and `q` (q is the link bernoulli:Q)");
    }
  }

  // Sets parameter `key` of `job` from `node`.
  void Set(SweepJob& job, const std::string& key, const YamlNode& node,
           const std::string& what) const {
    if (key == "world") {
      const std::string text = Text(node, what, false);
      job.world = Resolve(text, node, what);
      job.world_text = std::filesystem::path(text).lexically_normal().string();
    } else if (key == "policy") {
      const std::string policy = Text(node, what, false);
      const bool named = policy == "baseline" || policy == "min_dependency";
      job.policy = named ? policy : Resolve(policy, node, what).string();
      job.policy_text = named ? policy : std::filesystem::path(policy).lexically_normal().string();
      job.policy_line = node.line;
      job.policy_column = node.column;
    } else if (key == "correlation_weight") {
      job.correlation_weight = Weight(node, what);
    } else if (key == "comm") {
      job.comm = Text(node, what, false);  // run as written: the job's key has it
      Link(node, what);                    // refused here, with its line
    } else if (key == "q") {
      job.comm = "bernoulli:" + Number(Probability(node, what));
    } else if (key == "believed_end") {
      job.believed_end = OneOf(node, what, kBelievedEndNames);
    } else if (key == "slip") {
      job.slip = Real(node, what, 0.0, 0.99);
    } else if (key == "seed") {
      job.seed = Integer<std::uint64_t>(node, what, 0, UINT64_MAX);
    } else if (key == "episodes") {
      job.episodes = Integer<long long>(node, what, 1, limits::kEpisodes);
    } else if (key == "max_epochs") {
      job.max_epochs = Integer<int>(node, what, 1, limits::kMaxSteps);
    } else if (key == "calibrate") {
      job.calibrate = Integer<int>(node, what, 1, limits::kCalibrationSamples);
    }
  }

  // A path of the sweep file, relative to its directory.
  std::filesystem::path Resolve(const std::string& text, const YamlNode& node,
                                const std::string& what) const {
    if (text.empty()) Fail(node, what + " is empty");
    const std::filesystem::path path(text);
    if (path.is_absolute()) return path.lexically_normal();
    return (file_.parent_path() / path).lexically_normal();
  }

  // The items of a list, or the one value given alone.
  std::vector<const YamlNode*> Items(const YamlNode& node, const std::string& what) const {
    std::vector<const YamlNode*> items;
    if (node.kind == YamlNode::Kind::kSequence) {
      for (const YamlNode& item : node.items) items.push_back(&item);
      if (items.empty()) Fail(node, what + " is an empty list");
    } else {
      items.push_back(&node);
    }
    return items;
  }

  void ExpandWorlds(const YamlNode& worlds, const YamlNode* vary, const SweepJob& defaults,
                    SweepSpec& sweep) {
    std::vector<std::pair<std::string, std::vector<const YamlNode*>>> axes;
    if (vary) {
      ExpectMap(*vary, "vary", kVaryKeys);
      CommOrQ(*vary, "vary");
      std::size_t product = 1;
      for (size_t k = 0; k < vary->items.size(); k += 2) {
        const std::string& key = vary->items[k].scalar;
        axes.emplace_back(key, Items(vary->items[k + 1], "vary." + key));
        product *= axes.back().second.size();
        if (product > kMaxSweepJobs) TooMany(vary->items[k]);
      }
    }
    for (const YamlNode* world : Items(worlds, "worlds")) {
      SweepJob job = defaults;
      Set(job, "world", *world, "worlds");
      job.line = world->line;
      job.column = world->column;
      Cross(axes, 0, job, sweep);
    }
  }

  // Every combination of axes[a..] on top of `job`.
  void Cross(const std::vector<std::pair<std::string, std::vector<const YamlNode*>>>& axes,
             std::size_t a, const SweepJob& job, SweepSpec& sweep) {
    if (a == axes.size()) {
      Add(job, sweep);
      return;
    }
    for (const YamlNode* value : axes[a].second) {
      SweepJob next = job;
      Set(next, axes[a].first, *value, "vary." + axes[a].first);
      Cross(axes, a + 1, next, sweep);
    }
  }

  void AddExplicitJobs(const YamlNode& jobs, const SweepJob& defaults, SweepSpec& sweep) {
    if (jobs.kind != YamlNode::Kind::kSequence) Fail(jobs, "jobs must be a list of mappings");
    std::set<std::string> allowed = kVaryKeys;
    allowed.insert(kJobOnlyKeys.begin(), kJobOnlyKeys.end());
    for (size_t k = 0; k < jobs.items.size(); ++k) {
      const YamlNode& item = jobs.items[k];
      const std::string what = "jobs[" + std::to_string(k) + "]";
      ExpectMap(item, what, allowed);
      CommOrQ(item, what);
      if (!item.Find("world")) Fail(item, what + " has no `world`");
      SweepJob job = defaults;
      for (size_t i = 0; i < item.items.size(); i += 2) {
        Set(job, item.items[i].scalar, item.items[i + 1], what + "." + item.items[i].scalar);
      }
      job.line = item.line;
      job.column = item.column;
      Add(job, sweep);
    }
  }

  void Add(SweepJob job, SweepSpec& sweep) {
    if (job.policy != "min_dependency" && job.correlation_weight) {
      job.correlation_weight.reset();
      beta_dropped_ = true;
    }
    const std::string key = JobKeyWithoutWorldBytes(job);
    if (!keys_.insert(key).second) {
      ++duplicates_;
      return;
    }
    if (sweep.jobs.size() >= kMaxSweepJobs) {
      FailAt(job.line, "more than " + std::to_string(kMaxSweepJobs) + " jobs");
    }
    sweep.jobs.push_back(std::move(job));
  }

  [[noreturn]] void TooMany(const YamlNode& node) const {
    Fail(node, "the cross product has more than " + std::to_string(kMaxSweepJobs) + " jobs");
  }

 public:
  static std::string JobKeyWithoutWorldBytes(const SweepJob& job) {
    std::string key = "world=" + job.world_text + ";policy=" + job.policy_text;
    if (job.correlation_weight) key += ";correlation_weight=" + Number(*job.correlation_weight);
    if (!job.comm.empty()) key += ";comm=" + job.comm;
    if (job.believed_end) {
      key += ";believed_end=" + std::string(SettingNameOf(kBelievedEndNames, *job.believed_end));
    }
    if (job.slip) key += ";slip=" + Number(*job.slip);
    if (job.seed) key += ";seed=" + std::to_string(*job.seed);
    key += ";episodes=" + std::to_string(job.episodes);
    if (job.max_epochs) key += ";max_epochs=" + std::to_string(*job.max_epochs);
    if (job.calibrate) key += ";calibrate=" + std::to_string(*job.calibrate);
    return key;
  }

 private:
  std::set<std::string> keys_;
  std::size_t duplicates_ = 0;  // jobs dropped as equal to an earlier one
  bool beta_dropped_ = false;   // a job of another policy than pi_MD named a beta
};

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldError(path, WorldError::kWholeFile, "cannot open the file");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// A continuous world's slip: given (no calibration) and, when the world
// gives its physics a slip of its own, that slip too (the epoch's target
// displaced with probability `slip`, by the world's distance, one cell along
// an axis when the world gives none); otherwise the physics slips as the
// grid does (abstraction's PhysicsGridSlip).
void SetSlip(ContinuousSpec& world, double slip) {
  world.abstraction.slip = slip;
  world.abstraction.calibrate.reset();
  if (!world.own_slip) return;
  DisturbanceOptions& d = world.physics.disturbances;
  d.slip_probability = slip;
  if (d.slip_distance <= 0.0) {
    d.slip_distance = std::min(world.abstraction.cell.x, world.abstraction.cell.y);
    d.slip_directions = 4;
  }
}

}  // namespace

SweepSpec ParseSweep(std::string_view text, const std::filesystem::path& name) {
  return SweepParser(name).Parse(text);
}

SweepSpec LoadSweep(const std::filesystem::path& path) {
  return ParseSweep(ReadInputFile(path, kKind), path);
}

WorldSpec JobWorld(const SweepJob& job) {
  WorldSpec world = LoadWorld(job.world);
  ApplyJob(job, world);
  return world;
}

void ApplyJob(const SweepJob& job, WorldSpec& world) {
  if (job.correlation_weight) world.synthesis.correlation_weight = *job.correlation_weight;
  if (job.believed_end) world.evaluation.believed_end = *job.believed_end;
  if (job.slip) {
    if (world.continuous) {
      SetSlip(*world.continuous, *job.slip);
    } else {
      world.grid.slip = *job.slip;
    }
  }
}

std::string JobKey(const SweepJob& job, SweepOutputs outputs) {
  std::string files = ";world_fnv1a=" + Fnv1aHex(ReadBytes(job.world));
  if (job.policy != "baseline" && job.policy != "min_dependency") {
    files += ";policy_fnv1a=" + Fnv1aHex(ReadBytes(job.policy));
  }
  return SweepParser::JobKeyWithoutWorldBytes(job) + files +
         ";outputs=" + std::string(SettingNameOf(kSweepOutputNames, outputs)) +
         ";hush=" + VersionText();
}

}  // namespace hush
