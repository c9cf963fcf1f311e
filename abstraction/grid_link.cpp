#include "abstraction/grid_link.h"

#include <memory>

#include "sim/physics_world.h"

namespace hush {
namespace {

// The terrain alone, for the grid's line-of-sight tests.
PhysicsSpec TerrainOnly(const PhysicsSpec& physics) {
  PhysicsSpec terrain = physics;
  terrain.robots.clear();
  return terrain;
}

// Line of sight between the agents' cell centres at the current joint state.
CommunicationModel GridLineOfSight(double range, const GridAbstraction& problem) {
  const auto terrain = std::make_shared<const PhysicsWorld>(TerrainOnly(problem.physics.physics));
  CommunicationModel model;
  model.kind = CommunicationModel::Kind::kCustom;
  model.availability = [&problem, terrain, range](std::span<const int> states,
                                                  std::span<const int>) {
    const MarkovGame& game = problem.game;
    const int joint = states.back();
    for (int i = 0; i < game.num_agents(); ++i) {
      const Vec2 a = problem.cells.Centre(game.LocalState(joint, i));
      for (int j = i + 1; j < game.num_agents(); ++j) {
        const Vec2 b = problem.cells.Centre(game.LocalState(joint, j));
        const Vec2 d = b - a;
        if (d.x * d.x + d.y * d.y > range * range || terrain->MountainBetween(a, b)) return false;
      }
    }
    return true;
  };
  return model;
}

}  // namespace

CommunicationModel GridCommunication(const LinkModel& link, const GridAbstraction& problem) {
  CheckLinkModel(link);
  switch (link.kind) {
    case LinkModel::Kind::kPerfect:
      return CommunicationModel::Full();
    case LinkModel::Kind::kNever:
      return CommunicationModel::Never();
    case LinkModel::Kind::kBernoulli:
      return CommunicationModel::Bernoulli(link.probability);
    case LinkModel::Kind::kGeometricLoss:
      return CommunicationModel::GeometricLoss(link.probability);
    case LinkModel::Kind::kLineOfSight:
      break;
  }
  return GridLineOfSight(link.range, problem);
}

}  // namespace hush
