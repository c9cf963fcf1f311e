// BareBox2dWorld: the world of a PhysicsSpec built with Box2D's API directly
// (walls 1 m thick outside the bounds, terrain fixtures with water as sensors,
// robot discs without rotation or sleep) and nothing of hush around it: no
// controllers, events or records. The physics benches compare against it.
#pragma once

#include <box2d/box2d.h>

#include <vector>

#include "sim/physics_world.h"

namespace hush {

class BareBox2dWorld {
 public:
  explicit BareBox2dWorld(const PhysicsSpec& spec);
  BareBox2dWorld(const BareBox2dWorld&) = delete;
  BareBox2dWorld& operator=(const BareBox2dWorld&) = delete;

  void SetVelocity(int robot, Vec2 velocity) {
    robots_[robot]->SetLinearVelocity(
        b2Vec2(static_cast<float>(velocity.x), static_cast<float>(velocity.y)));
  }
  // One step of 1 / rate seconds with the spec's iteration counts.
  void Step() { world_.Step(dt_, velocity_iterations_, position_iterations_); }

 private:
  b2World world_{b2Vec2(0.0f, 0.0f)};
  std::vector<b2Body*> robots_;
  float dt_;
  int velocity_iterations_;
  int position_iterations_;
};

}  // namespace hush
