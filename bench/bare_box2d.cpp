#include "bench/bare_box2d.h"

namespace hush {
namespace {

b2Vec2 ToB2(Vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

void AddBox(b2Body* ground, const Box& box, bool sensor) {
  b2PolygonShape shape;
  const Vec2 centre = 0.5 * (box.min + box.max), half = 0.5 * (box.max - box.min);
  shape.SetAsBox(static_cast<float>(half.x), static_cast<float>(half.y), ToB2(centre), 0.0f);
  b2FixtureDef fixture;
  fixture.shape = &shape;
  fixture.isSensor = sensor;
  ground->CreateFixture(&fixture);
}

void AddTerrain(b2Body* ground, const TerrainSpec& terrain) {
  const bool sensor = terrain.kind == TerrainKind::kWater;
  if (const auto* circle = std::get_if<Circle>(&terrain.shape)) {
    b2CircleShape disc;
    disc.m_p = ToB2(circle->center);
    disc.m_radius = static_cast<float>(circle->radius);
    b2FixtureDef fixture;
    fixture.shape = &disc;
    fixture.isSensor = sensor;
    ground->CreateFixture(&fixture);
    return;
  }
  if (const auto* box = std::get_if<Box>(&terrain.shape)) {
    AddBox(ground, *box, sensor);
    return;
  }
  for (const Polygon& piece : ConvexDecomposition(std::get<Polygon>(terrain.shape))) {
    b2Vec2 points[b2_maxPolygonVertices];
    for (std::size_t k = 0; k < piece.vertices.size(); ++k) points[k] = ToB2(piece.vertices[k]);
    b2PolygonShape shape;
    shape.Set(points, static_cast<int>(piece.vertices.size()));
    b2FixtureDef fixture;
    fixture.shape = &shape;
    fixture.isSensor = sensor;
    ground->CreateFixture(&fixture);
  }
}

}  // namespace

BareBox2dWorld::BareBox2dWorld(const PhysicsSpec& spec)
    : dt_(static_cast<float>(1.0 / spec.rate)),
      velocity_iterations_(spec.velocity_iterations),
      position_iterations_(spec.position_iterations) {
  b2BodyDef ground_def;
  b2Body* ground = world_.CreateBody(&ground_def);
  constexpr double kThickness = 1.0;  // m
  const Box& b = spec.bounds;
  const Box walls[] = {
      {{b.min.x - kThickness, b.min.y - kThickness}, {b.max.x + kThickness, b.min.y}},
      {{b.min.x - kThickness, b.max.y}, {b.max.x + kThickness, b.max.y + kThickness}},
      {{b.min.x - kThickness, b.min.y}, {b.min.x, b.max.y}},
      {{b.max.x, b.min.y}, {b.max.x + kThickness, b.max.y}},
  };
  for (const Box& wall : walls) AddBox(ground, wall, false);
  for (const TerrainSpec& terrain : spec.terrain) AddTerrain(ground, terrain);
  for (const RobotSpec& robot : spec.robots) {
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position = ToB2(robot.start);
    body_def.fixedRotation = true;
    body_def.allowSleep = false;
    b2Body* body = world_.CreateBody(&body_def);
    b2CircleShape disc;
    disc.m_radius = static_cast<float>(robot.radius);
    body->CreateFixture(&disc, static_cast<float>(robot.density));
    robots_.push_back(body);
  }
}

}  // namespace hush
