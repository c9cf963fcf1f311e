#include "sim/physics_world.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace hush {
namespace {

// What a Box2D fixture is, packed into its user data: kind in the low two
// bits, the robot or terrain index above.
enum class FixtureKind : std::uintptr_t { kWall = 0, kMountain = 1, kWater = 2, kRobot = 3 };

std::uintptr_t Tag(FixtureKind kind, int index) {
  return (static_cast<std::uintptr_t>(index) << 2) | static_cast<std::uintptr_t>(kind);
}
FixtureKind KindOf(b2Fixture* fixture) {
  return static_cast<FixtureKind>(fixture->GetUserData().pointer & 3u);
}
int IndexOf(b2Fixture* fixture) { return static_cast<int>(fixture->GetUserData().pointer >> 2); }

b2Vec2 ToB2(Vec2 v) { return {static_cast<float>(v.x), static_cast<float>(v.y)}; }
Vec2 FromB2(b2Vec2 v) { return {v.x, v.y}; }

// Box2D welds polygon vertices closer than 2.5 mm and asserts on tiny areas:
// convex pieces are welded at 1 cm first, and slivers below 1 mm^2 dropped.
constexpr float kWeldDistance = 0.01f;  // m
constexpr double kMinPieceArea = 1e-6;  // m^2

std::optional<b2PolygonShape> ToB2Polygon(const Polygon& piece) {
  b2Vec2 points[b2_maxPolygonVertices];
  int count = 0;
  Polygon kept;
  for (Vec2 vertex : piece.vertices) {
    const b2Vec2 point = ToB2(vertex);
    auto near = [point](b2Vec2 other) { return b2Distance(point, other) < kWeldDistance; };
    if (std::any_of(points, points + count, near)) continue;
    points[count++] = point;
    kept.vertices.push_back(FromB2(point));
  }
  if (count < 3 || Area(kept) < kMinPieceArea) return std::nullopt;
  b2PolygonShape shape;
  shape.Set(points, count);
  return shape;
}

// The Box2D shapes of one terrain shape (several for a concave polygon).
std::vector<std::unique_ptr<b2Shape>> ToB2Shapes(const Shape& shape) {
  std::vector<std::unique_ptr<b2Shape>> shapes;
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    auto disc = std::make_unique<b2CircleShape>();
    disc->m_p = ToB2(circle->center);
    disc->m_radius = static_cast<float>(circle->radius);
    shapes.push_back(std::move(disc));
    return shapes;
  }
  const Polygon polygon = std::holds_alternative<Box>(shape) ? ToPolygon(std::get<Box>(shape))
                                                             : std::get<Polygon>(shape);
  for (const Polygon& piece : ConvexDecomposition(polygon, b2_maxPolygonVertices)) {
    if (auto convex = ToB2Polygon(piece)) {
      shapes.push_back(std::make_unique<b2PolygonShape>(*convex));
    }
  }
  return shapes;
}

void Fail(const std::string& message) { throw std::invalid_argument("PhysicsSpec: " + message); }

// Box2D computes in float and works best near the origin: coordinates are
// limited to 100 km.
constexpr double kMaxCoordinate = 1e5;  // m

double MaxAbsCoordinate(const Shape& shape) {
  auto extent = [](Vec2 v) { return std::max(std::abs(v.x), std::abs(v.y)); };
  if (const auto* circle = std::get_if<Circle>(&shape)) {
    return extent(circle->center) + circle->radius;
  }
  const Polygon polygon = std::holds_alternative<Box>(shape) ? ToPolygon(std::get<Box>(shape))
                                                             : std::get<Polygon>(shape);
  double most = 0.0;
  for (Vec2 v : polygon.vertices) most = std::max(most, extent(v));
  return most;
}

std::string RobotName(const PhysicsSpec& spec, std::size_t i) {
  return "robot " + std::to_string(i) + " ('" + spec.robots[i].name + "')";
}

void CheckRobot(const PhysicsSpec& spec, std::size_t i) {
  const RobotSpec& robot = spec.robots[i];
  const std::string name = RobotName(spec, i);
  if (!std::isfinite(robot.radius) || !(robot.radius > 0.0)) Fail(name + ": radius must be > 0");
  if (!std::isfinite(robot.density) || !(robot.density > 0.0)) Fail(name + ": density must be > 0");
  try {
    CheckMotionLimits(robot.limits);
  } catch (const std::invalid_argument& error) {
    Fail(name + ": " + error.what());
  }
  const double step_length = robot.limits.max_speed / spec.rate;
  if (!(step_length < robot.radius) || !(step_length < b2_maxTranslation)) {
    Fail(name +
         ": max_speed / rate must stay below the radius (and 2 m): one step may not jump a"
         " robot past a wall or into water unseen");
  }
  // Start: inside the walls, off mountains and water, apart from earlier robots.
  const Vec2 c = robot.start;
  const Box& b = spec.bounds;
  if (!(c.x - robot.radius >= b.min.x && c.x + robot.radius <= b.max.x &&
        c.y - robot.radius >= b.min.y && c.y + robot.radius <= b.max.y)) {
    Fail(name + ": the disc at its start must lie inside the bounds");
  }
  for (std::size_t t = 0; t < spec.terrain.size(); ++t) {
    const TerrainSpec& terrain = spec.terrain[t];
    const bool centre_in = Contains(terrain.shape, c);
    const bool disc_overlaps = centre_in || BoundaryDistance(terrain.shape, c) < robot.radius;
    if (terrain.kind == TerrainKind::kMountain ? disc_overlaps : centre_in) {
      Fail(name + " starts inside terrain " + std::to_string(t));
    }
  }
  for (std::size_t j = 0; j < i; ++j) {
    const RobotSpec& other = spec.robots[j];
    if (Distance(c, other.start) < robot.radius + other.radius) {
      Fail(name + " starts overlapping " + RobotName(spec, j));
    }
    if (!robot.name.empty() && robot.name == other.name) Fail(name + ": duplicate name");
  }
}

void CheckSpec(const PhysicsSpec& spec) {
  if (auto problem = ValidateBox(spec.bounds)) Fail("bounds: " + *problem);
  if (!(MaxAbsCoordinate(spec.bounds) <= kMaxCoordinate)) {
    Fail("bounds: coordinates must lie within 100 km of the origin");
  }
  if (!std::isfinite(spec.rate) || !(spec.rate > 0.0)) Fail("rate must be > 0 Hz");
  if (spec.velocity_iterations < 1 || spec.position_iterations < 1) {
    Fail("velocity_iterations and position_iterations must be >= 1");
  }
  if (!std::isfinite(spec.min_separation) || spec.min_separation < 0.0) {
    Fail("min_separation must be finite and >= 0");
  }
  try {
    CheckDisturbances(spec.disturbances);
  } catch (const std::invalid_argument& error) {
    Fail(std::string("disturbances: ") + error.what());
  }
  for (std::size_t t = 0; t < spec.terrain.size(); ++t) {
    if (auto problem = ValidateShape(spec.terrain[t].shape)) {
      Fail("terrain " + std::to_string(t) + ": " + *problem);
    }
    if (!(MaxAbsCoordinate(spec.terrain[t].shape) <= kMaxCoordinate)) {
      Fail("terrain " + std::to_string(t) + ": coordinates must lie within 100 km of the origin");
    }
  }
  for (std::size_t i = 0; i < spec.robots.size(); ++i) CheckRobot(spec, i);
}

// Reports whether a ray meets a mountain fixture, stopping at the first.
class MountainRayCast : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2&, const b2Vec2&, float) override {
    if (KindOf(fixture) != FixtureKind::kMountain) return -1.0f;  // ignore, go on
    hit_ = true;
    return 0.0f;  // terminate
  }
  bool hit() const { return hit_; }

 private:
  bool hit_ = false;
};

}  // namespace

struct PhysicsWorld::Impl : public b2ContactListener {
  explicit Impl(const PhysicsSpec& physics_spec);
  // Episode loops destroy one world and create the next: the storage of the
  // last destroyed world (100 KB, mostly Box2D's stack allocator) is kept per
  // thread for the next one, so that the allocator does not hand the heap top
  // back to the kernel every episode (bench/RESULTS.md, closed_loop_bench).
  static void* operator new(std::size_t size);
  static void operator delete(void* storage, std::size_t size);

  void AddWalls(b2Body* ground);
  void AddTerrain(b2Body* ground);
  void AddRobots();
  void CheckSeparations();
  void CheckWater();
  int PairIndex(int i, int j) const { return i * robot_count + j; }

  void BeginContact(b2Contact* contact) override;
  void EndContact(b2Contact* contact) override;

  PhysicsSpec spec;
  int robot_count;
  double dt;  // s
  b2World world{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> robots;
  std::vector<int> water;  // terrain indices of the water shapes
  std::int64_t steps = 0;
  std::vector<PhysicsEvent> events;
  // Per (robot, terrain): sensor pieces overlapping the disc, and whether the
  // centre was inside at the last check.
  std::vector<int> water_overlaps;
  std::vector<std::uint8_t> in_water;
  int water_contacts = 0;               // sum of water_overlaps
  int robots_in_water = 0;              // entries of in_water that are set
  std::vector<std::uint8_t> too_close;  // per robot pair (i * n + j, i < j)
  std::vector<double> close_distance2;  // per pair: (r_i + r_j + min_separation)^2, m^2
  std::vector<double> least_distance2;  // per pair: smallest squared centre distance, m^2
};

namespace {

// One spare block of Impl storage per thread, freed with the thread.
struct SpareStorage {
  void* block = nullptr;
  ~SpareStorage() { ::operator delete(block); }
};
thread_local SpareStorage spare_storage;

}  // namespace

void* PhysicsWorld::Impl::operator new(std::size_t size) {
  if (void* block = std::exchange(spare_storage.block, nullptr)) return block;
  return ::operator new(size);
}

void PhysicsWorld::Impl::operator delete(void* storage, std::size_t) {
  if (spare_storage.block == nullptr) {
    spare_storage.block = storage;
  } else {
    ::operator delete(storage);
  }
}

PhysicsWorld::Impl::Impl(const PhysicsSpec& physics_spec)
    : spec(physics_spec),
      robot_count(static_cast<int>(physics_spec.robots.size())),
      dt(1.0 / physics_spec.rate) {
  const std::size_t pairs = spec.robots.size() * spec.terrain.size();
  water_overlaps.assign(pairs, 0);
  in_water.assign(pairs, 0);
  too_close.assign(spec.robots.size() * spec.robots.size(), 0);
  close_distance2.assign(too_close.size(), 0.0);
  least_distance2.assign(too_close.size(), 0.0);
  for (int i = 0; i < robot_count; ++i) {
    for (int j = i + 1; j < robot_count; ++j) {
      const double reach = spec.robots[i].radius + spec.robots[j].radius + spec.min_separation;
      close_distance2[PairIndex(i, j)] = reach * reach;
      const Vec2 apart = spec.robots[i].start - spec.robots[j].start;
      least_distance2[PairIndex(i, j)] = Dot(apart, apart);
    }
  }
  world.SetContactListener(this);
  b2BodyDef ground_def;
  b2Body* ground = world.CreateBody(&ground_def);
  AddWalls(ground);
  AddTerrain(ground);
  AddRobots();
}

void PhysicsWorld::Impl::AddWalls(b2Body* ground) {
  // Four boxes 1 m thick just outside the bounds, overlapping at the corners.
  constexpr double kThickness = 1.0;  // m
  const Box& b = spec.bounds;
  const Box walls[] = {
      {{b.min.x - kThickness, b.min.y - kThickness}, {b.max.x + kThickness, b.min.y}},
      {{b.min.x - kThickness, b.max.y}, {b.max.x + kThickness, b.max.y + kThickness}},
      {{b.min.x - kThickness, b.min.y}, {b.min.x, b.max.y}},
      {{b.max.x, b.min.y}, {b.max.x + kThickness, b.max.y}},
  };
  for (const Box& wall : walls) {
    b2PolygonShape shape;
    const Vec2 centre = 0.5 * (wall.min + wall.max), half = 0.5 * (wall.max - wall.min);
    shape.SetAsBox(static_cast<float>(half.x), static_cast<float>(half.y), ToB2(centre), 0.0f);
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.friction = 0.0f;
    fixture.userData.pointer = Tag(FixtureKind::kWall, 0);
    ground->CreateFixture(&fixture);
  }
}

void PhysicsWorld::Impl::AddTerrain(b2Body* ground) {
  for (std::size_t t = 0; t < spec.terrain.size(); ++t) {
    const bool is_water = spec.terrain[t].kind == TerrainKind::kWater;
    if (is_water) water.push_back(static_cast<int>(t));
    const std::vector<std::unique_ptr<b2Shape>> shapes = ToB2Shapes(spec.terrain[t].shape);
    if (shapes.empty()) {
      Fail("terrain " + std::to_string(t) + ": too small for Box2D (pieces under 1 cm or 1 mm^2)");
    }
    for (const std::unique_ptr<b2Shape>& shape : shapes) {
      b2FixtureDef fixture;
      fixture.shape = shape.get();
      fixture.friction = 0.0f;
      fixture.isSensor = is_water;
      fixture.userData.pointer =
          Tag(is_water ? FixtureKind::kWater : FixtureKind::kMountain, static_cast<int>(t));
      ground->CreateFixture(&fixture);
    }
  }
}

void PhysicsWorld::Impl::AddRobots() {
  for (int i = 0; i < robot_count; ++i) {
    const RobotSpec& robot = spec.robots[i];
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position = ToB2(robot.start);
    body_def.fixedRotation = true;
    body_def.allowSleep = false;
    body_def.linearDamping = 0.0f;
    b2Body* body = world.CreateBody(&body_def);
    b2CircleShape disc;
    disc.m_radius = static_cast<float>(robot.radius);
    b2FixtureDef fixture;
    fixture.shape = &disc;
    fixture.density = static_cast<float>(robot.density);
    fixture.friction = 0.0f;
    fixture.restitution = 0.0f;
    fixture.userData.pointer = Tag(FixtureKind::kRobot, i);
    body->CreateFixture(&fixture);
    robots.push_back(body);
  }
}

void PhysicsWorld::Impl::BeginContact(b2Contact* contact) {
  b2Fixture* a = contact->GetFixtureA();
  b2Fixture* b = contact->GetFixtureB();
  if (KindOf(b) == FixtureKind::kRobot) std::swap(a, b);
  if (KindOf(a) != FixtureKind::kRobot) return;
  if (KindOf(b) == FixtureKind::kWater) {
    ++water_overlaps[IndexOf(a) * spec.terrain.size() + IndexOf(b)];
    ++water_contacts;
    return;
  }
  if (KindOf(b) != FixtureKind::kRobot) return;
  // Robots touch in the state before this step (Box2D collides before it solves).
  int i = IndexOf(a), j = IndexOf(b);
  if (j < i) std::swap(i, j);
  events.push_back({EventKind::kRobotContact, static_cast<double>(steps) * dt, steps, RobotId{i},
                    RobotId{j}, -1, FromB2(robots[i]->GetPosition()),
                    FromB2(robots[j]->GetPosition())});
}

void PhysicsWorld::Impl::EndContact(b2Contact* contact) {
  b2Fixture* a = contact->GetFixtureA();
  b2Fixture* b = contact->GetFixtureB();
  if (KindOf(b) == FixtureKind::kRobot) std::swap(a, b);
  if (KindOf(a) == FixtureKind::kRobot && KindOf(b) == FixtureKind::kWater) {
    --water_overlaps[IndexOf(a) * spec.terrain.size() + IndexOf(b)];
    --water_contacts;
  }
}

void PhysicsWorld::Impl::CheckSeparations() {
  const bool check = spec.min_separation > 0.0;
  for (int i = 0; i < robot_count; ++i) {
    const b2Vec2 ci = robots[i]->GetPosition();
    for (int j = i + 1; j < robot_count; ++j) {
      // Squared centre distances against the precomputed threshold: no root.
      const b2Vec2 cj = robots[j]->GetPosition();
      const double dx = ci.x - cj.x, dy = ci.y - cj.y, distance2 = dx * dx + dy * dy;
      double& least = least_distance2[PairIndex(i, j)];
      least = std::min(least, distance2);
      if (!check) continue;
      const bool close = distance2 < close_distance2[PairIndex(i, j)];
      std::uint8_t& was_close = too_close[PairIndex(i, j)];
      if (close && !was_close) {
        events.push_back({EventKind::kSeparation, static_cast<double>(steps) * dt, steps,
                          RobotId{i}, RobotId{j}, -1, FromB2(ci), FromB2(cj)});
      }
      was_close = close;
    }
  }
}

void PhysicsWorld::Impl::CheckWater() {
  // Centres are tested only while some disc overlaps some water sensor.
  if (water_contacts == 0 && robots_in_water == 0) return;
  const std::size_t shapes = spec.terrain.size();
  for (int t : water) {
    for (int i = 0; i < robot_count; ++i) {
      const std::size_t k = i * shapes + t;
      if (water_overlaps[k] == 0 && !in_water[k]) continue;
      const Vec2 centre = FromB2(robots[i]->GetPosition());
      const bool inside = water_overlaps[k] > 0 && Contains(spec.terrain[t].shape, centre);
      if (inside && !in_water[k]) {
        events.push_back({EventKind::kWaterEntry, static_cast<double>(steps) * dt, steps,
                          RobotId{i}, RobotId{}, t, centre, Vec2{}});
      }
      robots_in_water += static_cast<int>(inside) - static_cast<int>(in_water[k]);
      in_water[k] = inside;
    }
  }
}

PhysicsWorld::PhysicsWorld(const PhysicsSpec& spec) {
  CheckSpec(spec);
  impl_ = std::make_unique<Impl>(spec);
}

PhysicsWorld::~PhysicsWorld() = default;
PhysicsWorld::PhysicsWorld(PhysicsWorld&&) noexcept = default;
PhysicsWorld& PhysicsWorld::operator=(PhysicsWorld&&) noexcept = default;

const PhysicsSpec& PhysicsWorld::spec() const { return impl_->spec; }
int PhysicsWorld::robot_count() const { return impl_->robot_count; }

std::optional<RobotId> PhysicsWorld::FindRobot(std::string_view name) const {
  for (int i = 0; i < impl_->robot_count; ++i) {
    if (impl_->spec.robots[i].name == name) return RobotId{i};
  }
  return std::nullopt;
}

Vec2 PhysicsWorld::Position(RobotId robot) const {
  return FromB2(impl_->robots.at(robot.index)->GetPosition());
}

Vec2 PhysicsWorld::Velocity(RobotId robot) const {
  return FromB2(impl_->robots.at(robot.index)->GetLinearVelocity());
}

void PhysicsWorld::SetVelocity(RobotId robot, Vec2 velocity) {
  impl_->robots.at(robot.index)->SetLinearVelocity(ToB2(velocity));
}

void PhysicsWorld::Step() {
  impl_->world.Step(static_cast<float>(impl_->dt), impl_->spec.velocity_iterations,
                    impl_->spec.position_iterations);
  ++impl_->steps;
  impl_->CheckSeparations();
  impl_->CheckWater();
}

std::int64_t PhysicsWorld::step_count() const { return impl_->steps; }
double PhysicsWorld::step_duration() const { return impl_->dt; }
double PhysicsWorld::time() const { return static_cast<double>(impl_->steps) * impl_->dt; }
const std::vector<PhysicsEvent>& PhysicsWorld::events() const { return impl_->events; }

double PhysicsWorld::ClosestGap() const {
  double gap = std::numeric_limits<double>::infinity();
  const int n = impl_->robot_count;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double reach = impl_->spec.robots[i].radius + impl_->spec.robots[j].radius;
      gap = std::min(gap, std::sqrt(impl_->least_distance2[impl_->PairIndex(i, j)]) - reach);
    }
  }
  return gap;
}

bool PhysicsWorld::MountainBetween(Vec2 a, Vec2 b) const {
  const b2Vec2 from = ToB2(a), to = ToB2(b);
  if (from == to) return false;  // Box2D asserts on an empty ray
  MountainRayCast callback;
  impl_->world.RayCast(&callback, from, to);
  return callback.hit();
}

}  // namespace hush
