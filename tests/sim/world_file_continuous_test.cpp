// Continuous worlds in the world file: a good world parses into the expected
// PhysicsSpec; every validation rule stops with file:line:column and what is
// wrong; grid worlds expand into cell-sized boxes; every shipped world builds
// a PhysicsWorld; the continuous paper world classifies into the paper's map.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "sim/geometry.h"
#include "sim/physics_world.h"
#include "sim/world_file.h"

namespace hush {
namespace {

std::filesystem::path WorldPath(const std::string& name) {
  return std::filesystem::path(HUSH_SOURCE_DIR) / "worlds" / (name + ".yaml");
}

// A two-robot continuous world, one line per entry (line k + 1 of the file).
std::vector<std::string> BaseLines() {
  return {
      "bounds: {min: [0, 0], max: [4, 3]}",                                         // 1
      "terrain:",                                                                   // 2
      "  - {kind: mountain, box: {min: [2, 0], max: [3, 1]}}",                      // 3
      "  - {kind: water, polygon: [[0, 2], [1, 2], [1, 3], [0, 3]]}",               // 4
      "robots:",                                                                    // 5
      "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}",  // 6
      "  - {name: b, start: [3.5, 0.5], goal: {circle: {center: [1.5, 2.5], radius: 0.3}}}",
  };
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += line + "\n";
  return text;
}

// The base world with line `line` (1-based) replaced by `text`, or appended
// when line is one past the end.
std::string WithLine(int line, const std::string& text) {
  std::vector<std::string> lines = BaseLines();
  if (line == static_cast<int>(lines.size()) + 1) {
    lines.push_back(text);
  } else {
    lines.at(static_cast<size_t>(line - 1)) = text;
  }
  return Join(lines);
}

// "line:column: message" of the WorldError that parsing `text` throws, or "".
std::string ErrorOf(const std::string& text) {
  try {
    ParseWorld(text, "w.yaml");
  } catch (const WorldError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("w.yaml:", 0), 0u) << what;
    return what.substr(std::string("w.yaml:").size());
  }
  return "";
}

// "LINE:COLUMN: message" where COLUMN is that of the `occurrence`-th (1-based)
// `token` in `text` (the column computed from the text, not by the parser).
std::string At(int line, const std::string& text, const std::string& token,
               const std::string& message, int occurrence = 1) {
  size_t at = std::string::npos;
  for (int k = 0; k < occurrence; ++k) at = text.find(token, at + 1);
  EXPECT_NE(at, std::string::npos) << token << " not in " << text;
  return std::to_string(line) + ":" + std::to_string(at + 1) + ": " + message;
}

TEST(WorldFileContinuous, GoodWorldParsesIntoItsPhysicsSpec) {
  const std::string text = Join(BaseLines()) +
                           "physics:\n"
                           "  rate: 120\n"
                           "  epoch: 0.5\n"
                           "  min_separation: 0.1\n"
                           "  seed: 42\n"
                           "  disturbances: {velocity_noise: 0.01, slip_probability: 0.2,\n"
                           "                 slip_distance: 0.3, slip_directions: 4,\n"
                           "                 push_probability: 0.001, push_speed: 0.5}\n"
                           "abstraction: {rows: 3, cols: 2, coverage_threshold: 0.4,\n"
                           "              collision: centre_distance, calibrate: {samples: 50}}\n"
                           "communication: {model: line_of_sight, range: 2.5}\n";
  const WorldSpec world = ParseWorld(text, "w.yaml");
  ASSERT_TRUE(world.continuous.has_value());
  EXPECT_EQ(world.grid.rows, 0);
  const ContinuousSpec& c = *world.continuous;
  const PhysicsSpec& p = c.physics;
  EXPECT_EQ(p.bounds.min, (Vec2{0, 0}));
  EXPECT_EQ(p.bounds.max, (Vec2{4, 3}));
  ASSERT_EQ(p.terrain.size(), 2u);
  EXPECT_EQ(p.terrain[0].kind, TerrainKind::kMountain);
  ASSERT_TRUE(std::holds_alternative<Box>(p.terrain[0].shape));
  EXPECT_EQ(std::get<Box>(p.terrain[0].shape).min, (Vec2{2, 0}));
  EXPECT_EQ(p.terrain[1].kind, TerrainKind::kWater);
  ASSERT_TRUE(std::holds_alternative<Polygon>(p.terrain[1].shape));
  EXPECT_EQ(std::get<Polygon>(p.terrain[1].shape).vertices,
            (std::vector<Vec2>{{0, 2}, {1, 2}, {1, 3}, {0, 3}}));
  ASSERT_EQ(p.robots.size(), 2u);
  EXPECT_EQ(p.robots[1].name, "b");
  EXPECT_EQ(p.robots[1].start, (Vec2{3.5, 0.5}));
  EXPECT_EQ(p.robots[1].radius, 0.25);  // defaults
  EXPECT_EQ(p.robots[1].limits.max_speed, 1.0);
  EXPECT_EQ(p.robots[1].limits.max_acceleration, 2.0);
  ASSERT_EQ(c.goals.size(), 2u);
  ASSERT_TRUE(std::holds_alternative<Circle>(c.goals[1]));
  EXPECT_EQ(std::get<Circle>(c.goals[1]).radius, 0.3);
  EXPECT_EQ(c.robot_marks[1].line, 7);
  EXPECT_EQ(p.rate, 120.0);
  EXPECT_EQ(c.epoch, 0.5);
  EXPECT_EQ(p.min_separation, 0.1);
  EXPECT_EQ(c.seed, 42u);
  EXPECT_EQ(p.disturbances.velocity_noise, 0.01);
  EXPECT_EQ(p.disturbances.slip_probability, 0.2);
  EXPECT_EQ(p.disturbances.slip_distance, 0.3);
  EXPECT_EQ(p.disturbances.slip_directions, 4);
  EXPECT_EQ(p.disturbances.push_probability, 0.001);
  EXPECT_EQ(p.disturbances.push_speed, 0.5);
  EXPECT_TRUE(c.own_slip);
  EXPECT_EQ(c.abstraction.rows, 3);
  EXPECT_EQ(c.abstraction.cols, 2);
  EXPECT_EQ(c.abstraction.cell, (Vec2{2.0, 1.0}));
  EXPECT_EQ(c.abstraction.coverage_threshold, 0.4);
  EXPECT_EQ(c.abstraction.collision, AbstractionCollisionSetting::kCentreDistance);
  ASSERT_TRUE(c.abstraction.calibrate.has_value());
  EXPECT_EQ(c.abstraction.calibrate->samples, 50);
  EXPECT_EQ(c.abstraction.calibrate->seed, 1u);
  EXPECT_EQ(c.communication, LinkModel::LineOfSight(2.5));
  EXPECT_NO_THROW(PhysicsWorld{p});
}

TEST(WorldFileContinuous, TheDocumentedExampleParses) {
  std::ifstream in(std::filesystem::path(HUSH_SOURCE_DIR) / "docs" / "world-format.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const size_t from = text.find("```yaml\nname: paper_two_agent_continuous");
  ASSERT_NE(from, std::string::npos);
  const size_t begin = text.find('\n', from) + 1;
  const std::string example = text.substr(begin, text.find("```", begin) - begin);
  const WorldSpec world = ParseWorld(example, "example.yaml");
  ASSERT_TRUE(world.continuous.has_value());
  EXPECT_EQ(world.continuous->physics.robots.size(), 2u);
  EXPECT_NO_THROW(PhysicsWorld{world.continuous->physics});
}

TEST(WorldFileContinuous, DefaultsOfTheOptionalSections) {
  const ContinuousSpec c = *ParseWorld(Join(BaseLines()), "w.yaml").continuous;
  EXPECT_EQ(c.physics.rate, 60.0);
  EXPECT_EQ(c.epoch, 0.0);  // not given: the abstraction's DecisionEpoch
  EXPECT_EQ(c.physics.min_separation, kDefaultMinSeparation);
  EXPECT_EQ(c.seed, 1u);
  EXPECT_EQ(c.abstraction.rows, 3);  // 1 m cells over 4 m x 3 m
  EXPECT_EQ(c.abstraction.cols, 4);
  // Neither slip nor calibrate: the given default slip, not calibrated.
  EXPECT_EQ(c.abstraction.slip, 0.05);
  EXPECT_FALSE(c.abstraction.calibrate.has_value());
  EXPECT_FALSE(c.own_slip);
  EXPECT_EQ(c.communication, LinkModel::Perfect());
}

TEST(WorldFileContinuous, OnlyAWrittenSlipProbabilityIsASlipOfThePhysicsOwn) {
  const std::string slip = "abstraction: {slip: 0.1}";
  EXPECT_FALSE(ParseWorld(WithLine(8, slip), "w.yaml").continuous->own_slip);
  EXPECT_FALSE(ParseWorld(WithLine(8, slip), "w.yaml").continuous->abstraction.calibrate);
  const std::string noise = "physics: {disturbances: {velocity_noise: 0.1}}\n" + slip;
  EXPECT_FALSE(ParseWorld(WithLine(8, noise), "w.yaml").continuous->own_slip);
  const std::string own = "physics: {disturbances: {slip_probability: 0}}\n" + slip;
  EXPECT_TRUE(ParseWorld(WithLine(8, own), "w.yaml").continuous->own_slip);
}

TEST(WorldFileContinuous, ConcavePolygonsAreAcceptedAndBuild) {
  const std::string l =
      "  - {kind: mountain, polygon: [[2, 0], [3, 0], [3, 1], [2.5, 0.4], [2, 1]]}";
  const WorldSpec world = ParseWorld(WithLine(3, l), "w.yaml");
  const Polygon& notch = std::get<Polygon>(world.continuous->physics.terrain[0].shape);
  EXPECT_FALSE(IsConvex(CounterClockwise(notch)));
  EXPECT_GT(ConvexDecomposition(notch).size(), 1u);
  EXPECT_NO_THROW(PhysicsWorld{world.continuous->physics});
}

TEST(WorldFileContinuous, UnknownKeysAndMissingFields) {
  const std::string unknown = "  - {kind: mountain, box: {min: [2, 0], max: [3, 1]}, height: 3}";
  EXPECT_EQ(ErrorOf(WithLine(3, unknown)),
            At(3, unknown, "height",
               "unknown key `height` in terrain[0] (allowed: box, circle, kind, polygon)"));
  const std::string no_start = "  - {name: a, goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, no_start)), At(6, no_start, "{", "robots[0]: missing `start`"));
  const std::string no_shape = "  - {kind: water}";
  EXPECT_EQ(ErrorOf(WithLine(4, no_shape)),
            At(4, no_shape, "{", "terrain[1]: missing the shape (`polygon` or `box` or `circle`)"));
  EXPECT_EQ(ErrorOf(WithLine(8, "physics: {rate: 60, gravity: 9.8}")),
            "8:21: unknown key `gravity` in physics (allowed: disturbances, epoch, "
            "min_separation, rate, seed)");
  EXPECT_EQ(ErrorOf(WithLine(8, "physics:\n  rate:\n  epoch: 2")),
            "9:8: physics.rate has no value");
  EXPECT_EQ(ErrorOf("robots:\n  - {name: a, start: [0.5, 0.5]}\n"),
            "1:1: a continuous world: missing `bounds`");
  EXPECT_EQ(ErrorOf(BaseLines()[0] + "\n"), "1:1: a continuous world: missing `robots`");
}

TEST(WorldFileContinuous, GridAndContinuousFormsDoNotMix) {
  EXPECT_EQ(ErrorOf("grid:\n  layout: |\n    S1 G1\nphysics: {rate: 60}\n"),
            "4: `physics:` belongs to a continuous world, but this world has a `grid:` (line 1); "
            "keep one of the two forms");
}

TEST(WorldFileContinuous, OverlappingRobots) {
  const std::string b = "  - {name: b, start: [0.9, 0.6], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(7, b)),
            At(7, b, "[",
               "robots[1] overlaps robot `a` at the start (their discs intersect); move them "
               "apart"));
  const std::string same =
      "  - {name: a, start: [3.5, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(7, same)),
            At(7, same, "a,", "robots[1].name `a` is already the name of robots[0]"));
}

TEST(WorldFileContinuous, StartInsideTerrain) {
  const std::string in_rock =
      "  - {name: a, start: [2.5, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, in_rock)),
            At(6, in_rock, "[",
               "robots[0] starts on terrain[0] (a mountain); its disc must start clear of "
               "mountains and water"));
  // Centre outside, disc reaching into the lake.
  const std::string at_shore =
      "  - {name: a, start: [1.1, 2.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, at_shore)),
            At(6, at_shore, "[",
               "robots[0] starts on terrain[1] (water); its disc must start clear of "
               "mountains and water"));
  const std::string outside =
      "  - {name: a, start: [0.1, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, outside)),
            At(6, outside, "[",
               "robots[0] (its disc at the start) reaches outside the bounds [0, 4] x [0, 3] m "
               "(move it inside or widen `bounds`)"));
}

TEST(WorldFileContinuous, GoalOutsideTheBoundsOrInAMountain) {
  const std::string outside =
      "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: [4.5, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, outside)),
            At(6, outside, "{box",
               "robots[0].goal reaches outside the bounds [0, 4] x [0, 3] m (move it inside or "
               "widen `bounds`)"));
  const std::string in_rock =
      "  - {name: a, start: [0.5, 0.5], goal: {circle: {center: [2.5, 0.5], radius: 0.4}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, in_rock)),
            At(6, in_rock, "{circle",
               "robots[0].goal has its centre inside the mountain terrain[0]; put the goal where "
               "the robot can stand"));
  const std::string both =
      "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: [4, "
      "3]}, circle: {center: [1, 1], radius: 1}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, both)),
            At(6, both, "circle", "robots[0].goal has both `box` and `circle`"));
}

TEST(WorldFileContinuous, BadPolygons) {
  const std::string crossing = "  - {kind: water, polygon: [[0, 2], [1, 3], [1, 2], [0, 3]]}";
  EXPECT_EQ(ErrorOf(WithLine(4, crossing)),
            At(4, crossing, "[[",
               "terrain[1].polygon: " + *ValidatePolygon({{{0, 2}, {1, 3}, {1, 2}, {0, 3}}}) +
                   " (list the vertices in order around a simple polygon, without holes)"));
  const std::string two = "  - {kind: water, polygon: [[0, 2], [1, 2]]}";
  EXPECT_EQ(ErrorOf(WithLine(4, two)),
            At(4, two, "[[", "terrain[1].polygon has 2 vertices; a polygon needs at least 3"));
  const std::string outside = "  - {kind: water, polygon: [[0, 2], [1, 2], [1, 3.5], [0, 3]]}";
  EXPECT_EQ(ErrorOf(WithLine(4, outside)),
            At(4, outside, "{",
               "terrain[1] reaches outside the bounds [0, 4] x [0, 3] m (move it inside or widen "
               "`bounds`)"));
  const std::string circle_out = "  - {kind: water, circle: {center: [0.5, 2.5], radius: 0.6}}";
  EXPECT_EQ(ErrorOf(WithLine(4, circle_out)),
            At(4, circle_out, "{",
               "terrain[1] reaches outside the bounds [0, 4] x [0, 3] m (move it inside or widen "
               "`bounds`)"));
}

TEST(WorldFileContinuous, NonPositiveSizes) {
  const std::string flat = "  - {kind: mountain, box: {min: [2, 1], max: [3, 1]}}";
  EXPECT_EQ(ErrorOf(WithLine(3, flat)),
            At(3, flat, "{min",
               "terrain[0].box: " + *ValidateBox({{2, 1}, {3, 1}}) +
                   " (min is the lower-left corner, max the upper-right)"));
  const std::string zero = "  - {kind: water, circle: {center: [0.5, 2.5], radius: 0}}";
  EXPECT_EQ(ErrorOf(WithLine(4, zero)),
            At(4, zero, "0}", "terrain[1].circle.radius must be > 0, not `0`"));
  const std::string negative =
      "  - {name: a, radius: -0.2, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, negative)),
            At(6, negative, "-0.2", "robots[0].radius must be > 0, not `-0.2`"));
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {cell_size: -1}")),
            "8:26: abstraction.cell_size must be > 0, not `-1`");
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {cell_size: 0.7}")),
            "8:26: abstraction.cell_size 0.7 m does not divide the width of the bounds (4 m) "
            "into 1 to 10000 whole cells (or give rows and cols)");
  EXPECT_EQ(ErrorOf(WithLine(1, "bounds: {min: [0, 0], max: [4.5, 3]}")),
            "1:9: the default abstraction.cell_size 1 m does not divide the width of the bounds "
            "(4.5 m) into 1 to 10000 whole cells (or give rows and cols)");
  EXPECT_EQ(ErrorOf("bounds: {min: [0, 0], max: [0, 3]}\nrobots: []\n"),
            "1:9: bounds: " + *ValidateBox({{0, 0}, {0, 3}}) +
                " (min is the lower-left corner, max the upper-right)");
}

// A grid too large to classify is refused at its setting, before any grid is
// built: cell_size, or rows and cols.
TEST(WorldFileContinuous, HugeGridsAreRefusedWhereTheFileSetsTheirSize) {
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {cell_size: 0.001}")),
            "8:26: abstraction.cell_size 0.001 m makes a grid of 3000 x 4000 = 12000000 cells; "
            "at most 1000000 are supported (use larger cells)");
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {rows: 1001, cols: 1000}")),
            "8:15: abstraction.rows and cols makes a grid of 1001 x 1000 = 1001000 cells; at "
            "most 1000000 are supported (use larger cells)");
  // At the limit the grid passes (and the robots are then larger than a cell).
  EXPECT_NE(
      ErrorOf(WithLine(8, "abstraction: {rows: 1000, cols: 1000}")).find("larger than a cell"),
      std::string::npos);
}

TEST(WorldFileContinuous, NaNAndInfinity) {
  for (const std::string bad : {".nan", ".inf", "-.inf", "nan", "1e400"}) {
    const std::string line =
        "  - {name: a, start: [" + bad + ", 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
    EXPECT_EQ(
        ErrorOf(WithLine(6, line)),
        At(6, line, bad,
           "robots[0].start x must be a number between -100000 and 100000, not `" + bad + "`"))
        << bad;
    // A value that must be positive says so, not a symmetric range.
    const std::string speed =
        "  - {name: a, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: "
        "[4, 3]}}, max_speed: " +
        bad + "}";
    EXPECT_EQ(ErrorOf(WithLine(6, speed)),
              At(6, speed, bad,
                 "robots[0].max_speed must be a number > 0 and at most 1000, not `" + bad + "`"))
        << bad;
  }
}

TEST(WorldFileContinuous, RobotLargerThanACell) {
  const std::string big =
      "  - {name: a, radius: 0.6, start: [0.7, 0.7], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, big)),
            At(6, big, "0.6",
               "robots[0] is 1.2 m across, larger than a cell of the abstraction (1 x 1 m); use "
               "a smaller radius or larger cells"));
}

TEST(WorldFileContinuous, OneStepMustStayBelowTheRadius) {
  const std::string fast =
      "  - {name: a, max_speed: 15, start: [0.5, 0.5], goal: {box: {min: [3, 2], max: [4, 3]}}}";
  EXPECT_EQ(ErrorOf(WithLine(6, fast)),
            At(6, fast, "15",
               "robots[0]: max_speed / physics.rate = 0.25 m per step is not below the radius "
               "0.25 m (a step may not jump a robot's size); lower max_speed or raise the rate"));
  // A step below a large radius but beyond Box2D's 2 m.
  const std::string huge =
      "  - {name: a, radius: 3, max_speed: 150, start: [4, 4], goal: {box: {min: [0, 0], max: [1, "
      "1]}}}";
  EXPECT_EQ(ErrorOf("bounds: {min: [0, 0], max: [8, 8]}\nabstraction: {cell_size: 8}\nrobots:\n" +
                    huge + "\n"),
            At(4, huge, "150",
               "robots[0]: max_speed / physics.rate = 2.5 m per step; Box2D moves a body less than "
               "2 m per step; lower max_speed or raise the rate"));
  // The same speed passes at a higher rate.
  EXPECT_EQ(ErrorOf(WithLine(6, fast) + "physics: {rate: 61}\n"), "");
}

TEST(WorldFileContinuous, SettingsOfTheWrongModelOrOutOfRange) {
  EXPECT_EQ(ErrorOf(WithLine(8, "communication: {model: full, q: 0.5}")),
            "8:30: communication.q applies to model bernoulli only");
  EXPECT_EQ(ErrorOf(WithLine(8, "communication: {model: radio}")),
            "8:24: communication.model must be one of bernoulli, full, line_of_sight, los, loss, "
            "none, not `radio`");
  EXPECT_EQ(ErrorOf(WithLine(8, "communication: {model: bernoulli:0.3, q: 0.2}")),
            "8:39: communication.q is given by the model already");
  EXPECT_EQ(ErrorOf(WithLine(8, "communication: los:0")),
            "8:16: communication: `los:0`: the range must be above 0 m, not `0` (full, none, "
            "bernoulli:Q, loss:P, los or los:RANGE)");
  EXPECT_EQ(ErrorOf(WithLine(8, "communication: {model: line_of_sight, range: 0}")),
            "8:46: communication.range must be > 0, not `0`");
  EXPECT_EQ(ErrorOf(WithLine(8, "physics: {rate: 10, epoch: 0.05}")),
            "8:28: physics.epoch 0.05 s is shorter than one physics step (1 / rate = 0.1 s)");
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {slip: 0.1, calibrate: {samples: 5}}")),
            "8:26: abstraction: give slip or calibrate, not both");
  EXPECT_EQ(ErrorOf(WithLine(8, "abstraction: {cell_size: 1, rows: 3}")),
            "8:29: abstraction: give cell_size or rows and cols, not both");
}

// The section takes the command line's spellings, as one value or as the
// model, and the names with their own keys or defaults.
TEST(WorldFileContinuous, CommunicationTakesTheCommandLineSpellings) {
  const auto link = [](const std::string& line) {
    return ParseWorld(WithLine(8, line), "w.yaml").continuous->communication;
  };
  EXPECT_EQ(link("communication: none"), LinkModel::Never());
  EXPECT_EQ(link("communication: bernoulli:0.3"), LinkModel::Bernoulli(0.3));
  EXPECT_EQ(link("communication: loss:0.2"), LinkModel::GeometricLoss(0.2));
  EXPECT_EQ(link("communication: los"), LinkModel::LineOfSight(kDefaultLineOfSightRange));
  EXPECT_EQ(link("communication: line_of_sight:3"), LinkModel::LineOfSight(3.0));
  EXPECT_EQ(link("communication: {model: los:6}"), LinkModel::LineOfSight(6.0));
  EXPECT_EQ(link("communication: {model: los, range: 7}"), LinkModel::LineOfSight(7.0));
  EXPECT_EQ(link("communication: {model: bernoulli}"),
            LinkModel::Bernoulli(kDefaultWorldBernoulliQ));
  EXPECT_EQ(link("communication: {model: loss, p: 0.3}"), LinkModel::GeometricLoss(0.3));
}

// The grid of `world`'s terrain classified by area coverage: a cell is `M`
// when mountains cover more than `threshold` of it, else `W` when water does,
// else `.`; 1 m cells, row 0 at the top.
std::vector<char> ClassifiedTerrain(const ContinuousSpec& world, int rows, int cols,
                                    double threshold) {
  std::vector<char> cells;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      const double top = world.physics.bounds.max.y - row;
      const Box cell{{world.physics.bounds.min.x + col, top - 1.0},
                     {world.physics.bounds.min.x + col + 1.0, top}};
      double mountain = 0.0, water = 0.0;
      for (const TerrainSpec& terrain : world.physics.terrain) {
        const double area = IntersectionArea(terrain.shape, cell);
        (terrain.kind == TerrainKind::kMountain ? mountain : water) += area;
      }
      cells.push_back(mountain > threshold ? 'M' : water > threshold ? 'W' : '.');
    }
  }
  return cells;
}

// (row, col) of the 1 m cell holding `point`, row 0 at the top.
std::pair<int, int> CellOf(const ContinuousSpec& world, Vec2 point) {
  const Box& b = world.physics.bounds;
  return {static_cast<int>(b.max.y - point.y), static_cast<int>(point.x - b.min.x)};
}

Vec2 CentreOf(const Shape& region) {
  if (const auto* box = std::get_if<Box>(&region)) return 0.5 * (box->min + box->max);
  return std::get<Circle>(region).center;
}

TEST(WorldFileContinuous, PaperContinuousWorldClassifiesAsThePaperMap) {
  const WorldSpec paper = LoadWorld(WorldPath("paper_two_agent"));
  const WorldSpec drawn = LoadWorld(WorldPath("paper_two_agent_continuous"));
  ASSERT_TRUE(drawn.continuous.has_value());
  const ContinuousSpec& world = *drawn.continuous;
  ASSERT_EQ(world.abstraction.rows, paper.grid.rows);
  ASSERT_EQ(world.abstraction.cols, paper.grid.cols);
  EXPECT_EQ(world.abstraction.cell, (Vec2{1.0, 1.0}));
  EXPECT_EQ(ClassifiedTerrain(world, 5, 5, world.abstraction.coverage_threshold),
            paper.grid.terrain);
  // Some terrain is not a cell-aligned box: the map is drawn, not expanded.
  EXPECT_TRUE(std::holds_alternative<Polygon>(world.physics.terrain[0].shape));
  ASSERT_EQ(world.physics.robots.size(), paper.grid.agents.size());
  for (size_t a = 0; a < paper.grid.agents.size(); ++a) {
    const GridAgentSpec& agent = paper.grid.agents[a];
    EXPECT_EQ(CellOf(world, world.physics.robots[a].start),
              std::make_pair(agent.start_row, agent.start_col))
        << a;
    EXPECT_EQ(CellOf(world, CentreOf(world.goals[a])),
              std::make_pair(agent.goal_row, agent.goal_col))
        << a;
  }
}

TEST(WorldFileContinuous, LakeBridgeClassifiesAsItsComment) {
  const ContinuousSpec world = *LoadWorld(WorldPath("lake_bridge")).continuous;
  const std::string map =
      "M....."
      "......"
      "WW.WWW"
      "......"
      "......";
  EXPECT_EQ(ClassifiedTerrain(world, 5, 6, 0.5), std::vector<char>(map.begin(), map.end()));
  EXPECT_EQ(world.communication, LinkModel::LineOfSight(4.0));
  EXPECT_FALSE(world.abstraction.calibrate.has_value());  // a given slip
  EXPECT_EQ(world.abstraction.slip, 0.05);
}

TEST(WorldFileContinuous, GridShorthandExpandsIntoCellBoxes) {
  const WorldSpec world = ParseWorld(
      "grid:\n  layout: |\n    S1 M  .\n    W  .  G1\n  collision: adjacent\n  slip: 0.1\n",
      "w.yaml");
  EXPECT_FALSE(world.continuous.has_value());
  const ContinuousSpec c = ContinuousForm(world);
  EXPECT_EQ(c.physics.bounds.min, (Vec2{0, 0}));
  EXPECT_EQ(c.physics.bounds.max, (Vec2{3, 2}));
  ASSERT_EQ(c.physics.terrain.size(), 2u);
  EXPECT_EQ(c.physics.terrain[0].kind, TerrainKind::kMountain);  // row 0 (top), col 1
  EXPECT_EQ(std::get<Box>(c.physics.terrain[0].shape).min, (Vec2{1, 1}));
  EXPECT_EQ(std::get<Box>(c.physics.terrain[0].shape).max, (Vec2{2, 2}));
  EXPECT_EQ(c.physics.terrain[1].kind, TerrainKind::kWater);  // row 1, col 0
  EXPECT_EQ(std::get<Box>(c.physics.terrain[1].shape).min, (Vec2{0, 0}));
  EXPECT_EQ(std::get<Box>(c.physics.terrain[1].shape).max, (Vec2{1, 1}));
  ASSERT_EQ(c.physics.robots.size(), 1u);
  EXPECT_EQ(c.physics.robots[0].start, (Vec2{0.5, 1.5}));
  EXPECT_EQ(c.physics.robots[0].radius, kGridRobotRadius);
  EXPECT_EQ(std::get<Box>(c.goals[0]).min, (Vec2{2, 0}));
  EXPECT_EQ(std::get<Box>(c.goals[0]).max, (Vec2{3, 1}));
  EXPECT_EQ(c.abstraction.rows, 2);
  EXPECT_EQ(c.abstraction.cols, 3);
  EXPECT_EQ(c.abstraction.slip, 0.1);
  EXPECT_FALSE(c.abstraction.calibrate.has_value());
  // The physics slips as the grid says (no displacement of its own).
  EXPECT_FALSE(c.own_slip);
  EXPECT_EQ(c.physics.disturbances.slip_probability, 0.0);
  EXPECT_EQ(c.abstraction.collision, AbstractionCollisionSetting::kAdjacent);
  // And classifies back into the layout.
  EXPECT_EQ(ClassifiedTerrain(c, 2, 3, 0.5), world.grid.terrain);
}

TEST(WorldFileContinuous, EveryShippedWorldBuildsAPhysicsWorld) {
  int worlds = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(HUSH_SOURCE_DIR) / "worlds")) {
    const WorldSpec world = LoadWorld(entry.path());
    const ContinuousSpec c = ContinuousForm(world);
    PhysicsWorld physics(c.physics);
    EXPECT_EQ(physics.robot_count(), static_cast<int>(c.goals.size())) << entry.path();
    for (int k = 0; k < 10; ++k) physics.Step();
    EXPECT_TRUE(physics.events().empty()) << entry.path();  // resting robots meet nothing
    ++worlds;
  }
  EXPECT_GE(worlds, 7);
}

}  // namespace
}  // namespace hush
