// Static collision geometry the quadrotor physics steps against: a ground plane,
// axis-aligned boxes and world bounds. world/ builds Scenes from maps (empty, blocks);
// physics/ only reads them, so it stays below world/ in the layer order.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace counterswarm::physics {

/// An axis-aligned box obstacle, world frame (ENU), metres.
struct Box {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();  // m, lowest corner
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();  // m, highest corner
};

/// Contact material of the ground and boxes.
struct ContactMaterial {
  double restitution = 0.2;  // normal velocity kept after impact (0 = plastic, 1 = elastic)
  double friction = 0.6;     // Coulomb coefficient for sliding on a surface
  // AirSim's "ground lock" (FastPhysicsEngine::getNextKinematicsOnCollision): landing straight
  // on an upward surface (body z within 0.25 of the normal, descending faster than moving
  // sideways) does not bounce: the vehicle rests at once, levelled, heading kept.
  bool ground_lock = false;

  /// AirSim's values (MultiRotorParams::Params restitution 0.55, friction 0.5; ground lock on).
  static ContactMaterial AirSim() { return ContactMaterial{0.55, 0.5, true}; }
};

struct Scene {
  double ground_z = 0.0;   // m, height of the ground plane (z up)
  bool has_ground = true;
  std::vector<Box> boxes;  // static obstacles
  /// World bounds (m): leaving them is a crash event; min == max disables the check.
  Eigen::Vector3d bounds_min_W{-500.0, -500.0, -10.0};
  Eigen::Vector3d bounds_max_W{500.0, 500.0, 500.0};
  ContactMaterial material;
};

}  // namespace counterswarm::physics
