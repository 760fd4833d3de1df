// What the sensor models read: one drone's ground truth at the end of a world tick.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace counterswarm::world::sensors {

/// A geodetic point (WGS-84 angles, altitude above mean sea level).
struct GeoPoint {
  double latitude_deg = 0.0;   // deg, + north
  double longitude_deg = 0.0;  // deg, + east
  double altitude_m = 0.0;     // m above sea level
};

/// Ground truth of one drone for the sensor models (World fills it per tick).
struct SensorTruth {
  double time_s = 0.0;                               // s, world time
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // m, position (ENU)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();     // m/s, velocity (ENU)
  // m/s², mean acceleration over the last tick, (v(t) - v(t - dt)) / dt: what an IMU that
  // integrates its samples over the output period measures (contact forces included).
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // attitude, body FLU -> world
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();     // rad/s, body rates (FLU)
  double gravity = 9.81;                             // m/s², the airframe's g (physics)
  GeoPoint origin;                                   // geodetic point of world (0, 0, 0)
};

}  // namespace counterswarm::world::sensors
