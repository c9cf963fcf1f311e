// Sweep files: the expansion into jobs, their keys, and a clear error with
// line and column for each kind of mistake.
#include "study/sweep_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "abstraction/physics_slip.h"
#include "study/report.h"
#include "tests/fixture.h"

namespace hush {
namespace {

// A sweep file beside copies of paper_two_agent (as world.yaml), its
// continuous form (continuous.yaml) and ridge_crossing given a physics slip
// of its own (own.yaml).
class SweepFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::copy_file(testing::WorldPath("paper_two_agent"), dir_.path() / "world.yaml");
    std::filesystem::copy_file(testing::WorldPath("paper_two_agent_continuous"),
                               dir_.path() / "continuous.yaml");
    std::stringstream ridge;
    ridge << std::ifstream(testing::WorldPath("ridge_crossing")).rdbuf();
    std::string own = ridge.str();
    const std::string noise = "disturbances: {velocity_noise: 0.01}";
    ASSERT_NE(own.find(noise), std::string::npos);
    own.replace(own.find(noise), noise.size(),
                "disturbances: {velocity_noise: 0.01, slip_probability: 0.05, "
                "slip_distance: 1.0, slip_directions: 4}");
    std::ofstream(dir_.path() / "own.yaml") << own;
  }
  SweepSpec Parse(const std::string& text) { return ParseSweep(text, dir_.path() / "study.yaml"); }
  std::string ErrorOf(const std::string& text) {
    try {
      Parse(text);
    } catch (const WorldError& e) {
      const std::string prefix = (dir_.path() / "study.yaml").string() + ":";
      std::string message = e.what();
      return message.starts_with(prefix) ? message.substr(prefix.size()) : message;
    }
    return "no error";
  }
  testing::TempDir dir_;
};

TEST_F(SweepFile, TheCrossProductVariesTheLastKeyFastest) {
  const SweepSpec s = Parse(
      "worlds: [world.yaml]\n"
      "vary:\n"
      "  comm: [none, full]\n"
      "  seed: [1, 2, 3]\n"
      "episodes: 50\n");
  ASSERT_EQ(s.jobs.size(), 6u);
  EXPECT_EQ(s.name, "study");
  EXPECT_EQ(s.jobs[0].comm, "none");
  EXPECT_EQ(*s.jobs[0].seed, 1u);
  EXPECT_EQ(*s.jobs[1].seed, 2u);
  EXPECT_EQ(s.jobs[3].comm, "full");
  EXPECT_EQ(*s.jobs[5].seed, 3u);
  for (const SweepJob& j : s.jobs) {
    EXPECT_EQ(j.episodes, 50);
    EXPECT_EQ(j.policy, "min_dependency");
    EXPECT_EQ(j.world, dir_.path() / "world.yaml");
    EXPECT_EQ(j.line, 1);
  }
}

TEST_F(SweepFile, BaselineJobsIgnoreBetaAndRunOncePerSetting) {
  const SweepSpec s = Parse(
      "worlds: [world.yaml]\n"
      "vary:\n"
      "  policy: [baseline, min_dependency]\n"
      "  correlation_weight: [0.1, 0.2, 0.4]\n");
  ASSERT_EQ(s.jobs.size(), 4u);  // one baseline, three pi_MD
  EXPECT_EQ(s.jobs[0].policy, "baseline");
  EXPECT_FALSE(s.jobs[0].correlation_weight);
  EXPECT_EQ(*s.jobs[3].correlation_weight, 0.4);
  EXPECT_EQ(s.warnings.size(), 2u);  // beta does not apply; duplicates dropped
}

TEST_F(SweepFile, ExplicitJobsTakeTheTopLevelDefaults) {
  const SweepSpec s = Parse(
      "episodes: 70\n"
      "comm: none\n"
      "jobs:\n"
      "  - {world: world.yaml, policy: baseline}\n"
      "  - world: continuous.yaml\n"
      "    comm: los:3\n"
      "    slip: 0.1\n"
      "    calibrate: 20\n");
  ASSERT_EQ(s.jobs.size(), 2u);
  EXPECT_EQ(s.jobs[0].comm, "none");
  EXPECT_EQ(s.jobs[0].episodes, 70);
  EXPECT_EQ(s.jobs[0].line, 4);
  EXPECT_EQ(s.jobs[1].comm, "los:3");
  EXPECT_EQ(*s.jobs[1].calibrate, 20);
  EXPECT_EQ(s.jobs[1].line, 5);
}

TEST_F(SweepFile, AJobWorldCarriesTheJobsSettings) {
  const SweepSpec s = Parse(
      "jobs:\n"
      "  - {world: world.yaml, slip: 0.2, correlation_weight: 0.3, believed_end: stay}\n"
      "  - {world: continuous.yaml, slip: 0.15}\n");
  const WorldSpec grid = JobWorld(s.jobs[0]);
  EXPECT_EQ(grid.grid.slip, 0.2);
  EXPECT_EQ(grid.synthesis.correlation_weight, 0.3);
  EXPECT_EQ(grid.evaluation.believed_end, BelievedEndSetting::kStay);
  const WorldSpec continuous = JobWorld(s.jobs[1]);
  EXPECT_EQ(continuous.continuous->abstraction.slip, 0.15);
  EXPECT_FALSE(continuous.continuous->abstraction.calibrate.has_value());
  // The world has no slip of its physics' own: the physics slips as the grid.
  EXPECT_EQ(PhysicsGridSlip(*continuous.continuous), 0.15);
  EXPECT_EQ(continuous.continuous->physics.disturbances.slip_probability, 0.0);
}

TEST_F(SweepFile, AJobSlipAlsoSetsTheSlipOfAPhysicsWithItsOwn) {
  const SweepSpec s = Parse("jobs:\n  - {world: own.yaml, slip: 0.15}\n");
  const WorldSpec world = JobWorld(s.jobs[0]);
  EXPECT_EQ(world.continuous->abstraction.slip, 0.15);
  EXPECT_EQ(PhysicsGridSlip(*world.continuous), 0.0);
  EXPECT_EQ(world.continuous->physics.disturbances.slip_probability, 0.15);
  EXPECT_GT(world.continuous->physics.disturbances.slip_distance, 0.0);
}

TEST_F(SweepFile, TheKeyChangesWithTheParametersAndTheWorldFilesBytes) {
  const SweepSpec s = Parse("worlds: [world.yaml]\nvary: {seed: [1, 2]}\n");
  const std::string a = JobKey(s.jobs[0], SweepOutputs::kReport);
  EXPECT_EQ(a, JobKey(s.jobs[0], SweepOutputs::kReport));
  EXPECT_NE(a, JobKey(s.jobs[1], SweepOutputs::kReport));
  EXPECT_NE(a, JobKey(s.jobs[0], SweepOutputs::kFull));
  std::ofstream(dir_.path() / "world.yaml", std::ios::app) << "# edited\n";
  EXPECT_NE(a, JobKey(s.jobs[0], SweepOutputs::kReport));
  // hush's version and source commit: another build's jobs run again.
  EXPECT_TRUE(a.ends_with(";hush=" + VersionText())) << a;
  EXPECT_NE(VersionText().find("(commit "), std::string::npos);
}

TEST_F(SweepFile, QIsTheBernoulliLink) {
  const SweepSpec s = Parse("worlds: [world.yaml]\nvary: {q: [0, 0.25, 1]}\n");
  ASSERT_EQ(s.jobs.size(), 3u);
  EXPECT_EQ(s.jobs[0].comm, "bernoulli:0");
  EXPECT_EQ(s.jobs[1].comm, "bernoulli:0.25");
  EXPECT_EQ(s.jobs[2].comm, "bernoulli:1");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nvary: {q: [0.5], comm: [none]}\n"),
            "2:8: vary sets both `comm` and `q` (q is the link bernoulli:Q)");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nq: 1.5\n"), "2:4: q must be a probability in [0, 1]");
}

TEST_F(SweepFile, MistakesSayWhatAndWhere) {
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nvary:\n  sead: [1]\n"),
            "3:3: unknown key `sead` in vary (allowed: believed_end, comm, correlation_weight, "
            "episodes, policy, q, seed, slip)");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nvary:\n  comm: [none, bernoulli:2]\n"),
            "3:16: vary.comm: `bernoulli:2`: the parameter must be a number between 0 and 1, "
            "not `2` (full, none, bernoulli:Q, loss:P, los or los:RANGE)");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nvary:\n  seed: []\n"),
            "3:9: vary.seed is an empty list");
  EXPECT_EQ(ErrorOf("vary:\n  seed: [1]\n"),
            "1:1: `vary` varies the jobs of `worlds`, but the sweep has no `worlds`");
  EXPECT_EQ(ErrorOf("name: nothing\n"), "1:1: the sweep has no jobs: give `worlds` or `jobs`");
  EXPECT_EQ(ErrorOf("jobs:\n  - {policy: baseline}\n"), "2:5: jobs[0] has no `world`");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nepisodes: 0\n"),
            "2:11: episodes must be an integer between 1 and 1000000000, not `0`");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\noutputs: videos\n"),
            "2:10: outputs must be one of full, report, not `videos`");
  EXPECT_EQ(ErrorOf("worlds: [world.yaml]\nvary: &a {seed: [1]}\n"),
            "2: YAML anchors (&name) are not supported in sweep files");
  EXPECT_EQ(ErrorOf(""), "1: sweep file is empty");
}

TEST_F(SweepFile, ACrossProductTooLargeIsRefusedBeforeItIsBuilt) {
  std::string seeds;
  for (int k = 0; k < 400; ++k) seeds += (k ? ", " : "") + std::to_string(k);
  const std::string error = ErrorOf("worlds: [world.yaml]\nvary:\n  seed: [" + seeds +
                                    "]\n  episodes: [" + seeds + "]\n");
  EXPECT_EQ(error, "4:3: the cross product has more than 100000 jobs");
}

}  // namespace
}  // namespace hush
