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
