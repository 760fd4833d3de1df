// Rotation helpers shared by physics and control (docs/frames.md).
//
// Conventions: world frame W is ENU (x east, y north, z up), body frame B is FLU (x forward,
// y left, z up). Quaternions are w-first (Eigen::Quaterniond(w, x, y, z)) and q_WB maps
// body vectors into the world: v_W = q_WB * v_B. Euler angles are intrinsic Z-Y-X
// (yaw about z, then pitch about the new y, then roll about the new x), all right-handed:
// positive roll lowers the right side, positive pitch lowers the nose (y points left, so a
// right-handed turn about y tips x down), positive yaw turns the nose to the left (CCW
// seen from above). These are the ROS REP-103 conventions.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace counterswarm::math {

inline constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi], rad.
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// sin and cos of x, rad. For |x| <= 0.8 a Taylor polynomial (error < 1e-11, no libm call:
/// the controllers' half-angles live there); std::sin/cos otherwise.
inline void SinCos(double x, double* s, double* c) {
  if (x > -0.8 && x < 0.8) {
    // Taylor series in Estrin form (short dependency chains, multiplications only).
    const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    *s = x * ((1.0 - x2 * (1.0 / 6)) + x4 * ((1.0 / 120) - x2 * (1.0 / 5040)) +
              x8 * (((1.0 / 362880) - x2 * (1.0 / 39916800)) + x4 * (1.0 / 6227020800.0)));
    *c = (1.0 - x2 * 0.5) + x4 * ((1.0 / 24) - x2 * (1.0 / 720)) +
         x8 * (((1.0 / 40320) - x2 * (1.0 / 3628800)) + x4 * ((1.0 / 479001600.0) - x2 * (1.0 / 87178291200.0)));
  } else {
    *s = std::sin(x);
    *c = std::cos(x);
  }
}

/// Unit vector (cos yaw, sin yaw) of the heading of q, computed without trigonometry.
inline Eigen::Vector2d HeadingOf(const Eigen::Quaterniond& q) {
  Eigen::Vector2d h(1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()), 2.0 * (q.w() * q.z() + q.x() * q.y()));
  const double n = h.norm();
  return n > 1e-12 ? Eigen::Vector2d(h / n) : Eigen::Vector2d(1.0, 0.0);
}

/// World ENU vector v in the heading frame of `yaw` (x forward, y left, z up): the
/// horizontal part turned by −yaw, z unchanged.
inline Eigen::Vector3d WorldToHeading(double yaw, const Eigen::Vector3d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()};
}

/// The inverse of WorldToHeading: a heading-frame vector in world ENU.
inline Eigen::Vector3d HeadingToWorld(double yaw, const Eigen::Vector3d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

/// Quaternion from intrinsic Z-Y-X Euler angles (roll, pitch, yaw), rad.
inline Eigen::Quaterniond QuatFromEuler(double roll, double pitch, double yaw) {
  double cr, sr, cp, sp, cy, sy;
  SinCos(0.5 * roll, &sr, &cr);
  SinCos(0.5 * pitch, &sp, &cp);
  SinCos(0.5 * yaw, &sy, &cy);
  return Eigen::Quaterniond(cr * cp * cy + sr * sp * sy,   // w
                            sr * cp * cy - cr * sp * sy,   // x
                            cr * sp * cy + sr * cp * sy,   // y
                            cr * cp * sy - sr * sp * cy);  // z
}

/// Intrinsic Z-Y-X Euler angles (roll, pitch, yaw) of a unit quaternion, rad; pitch in
/// [-pi/2, pi/2], roll and yaw in (-pi, pi].
inline Eigen::Vector3d EulerFromQuat(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  double s = 2.0 * (w * y - z * x);
  s = s > 1.0 ? 1.0 : (s < -1.0 ? -1.0 : s);
  const double pitch = std::asin(s);
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

/// Heading (yaw) of a unit quaternion, rad in (-pi, pi]: the angle of the body x axis
/// projected onto the world xy plane.
inline double YawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

/// Quaternion of a pure yaw rotation about world z, rad.
inline Eigen::Quaterniond QuatFromYaw(double yaw) {
  double s, c;
  SinCos(0.5 * yaw, &s, &c);
  return Eigen::Quaterniond(c, 0.0, 0.0, s);
}

/// Integrates q by body rates w_B over dt with the exact exponential map of a constant
/// rate (q <- q * exp(w_B dt / 2)) and renormalises; stable for any |w| dt.
inline Eigen::Quaterniond IntegrateBodyRates(const Eigen::Quaterniond& q,
                                             const Eigen::Vector3d& w_B, double dt) {
  const double a2 = w_B.squaredNorm() * dt * dt;  // angle²
  double c, s;                                      // cos(angle/2), sin(angle/2) / |w|
  if (a2 < 0.01) {
    // Taylor series to angle^6 (error < 1e-13 for angle < 0.1): no sin/cos in the hot loop.
    const double x = 0.25 * a2;  // (angle/2)²
    c = 1.0 - x * (0.5 - x * ((1.0 / 24) - x * (1.0 / 720)));
    s = 0.5 * dt * (1.0 - x * ((1.0 / 6) - x * ((1.0 / 120) - x * (1.0 / 5040))));
  } else {
    const double angle = std::sqrt(a2);
    c = std::cos(0.5 * angle);
    s = std::sin(0.5 * angle) * dt / angle;
  }
  const Eigen::Quaterniond dq(c, s * w_B.x(), s * w_B.y(), s * w_B.z());
  Eigen::Quaterniond out = q * dq;
  // Renormalise. |out| is 1 to ~1e-13 (q and dq are unit), so one Newton step of
  // 1/sqrt, (3 - n²) / 2, is exact to rounding; larger drift gets the full division.
  const double n2 = out.squaredNorm();
  if (n2 > 0.999 && n2 < 1.001) {
    out.coeffs() *= 0.5 * (3.0 - n2);
  } else {
    out.normalize();
  }
  return out;
}

/// Rotation vector (axis * angle, rad) of the shortest rotation that takes q_from to
/// q_to, expressed in the frame of q_from: q_to = q_from * exp(result / 2).
inline Eigen::Vector3d RotationError(const Eigen::Quaterniond& q_from,
                                     const Eigen::Quaterniond& q_to) {
  Eigen::Quaterniond e = q_from.conjugate() * q_to;
  if (e.w() < 0) e.coeffs() = -e.coeffs();  // shortest way round
  // result = vec * angle / |vec| with angle = 2 atan2(|vec|, w). For the small errors of a
  // tracking controller (|vec| < w / 4) use atan(t) / t as an Estrin-form series in
  // t² = |vec|² / w² (error < 1e-10): no sqrt, no libm call.
  const double w = e.w(), v2 = e.vec().squaredNorm();
  if (w > 0 && v2 < 0.0625 * w * w) {
    const double inv_w = 1.0 / w;
    const double t2 = v2 * inv_w * inv_w, t4 = t2 * t2, t8 = t4 * t4;
    const double p = (1.0 - t2 * (1.0 / 3)) + t4 * ((1.0 / 5) - t2 * (1.0 / 7)) +
                     t8 * (((1.0 / 9) - t2 * (1.0 / 11)) + t4 * (1.0 / 13));
    return e.vec() * (2.0 * p * inv_w);
  }
  const double vn = std::sqrt(v2);
  return e.vec() * (2.0 * std::atan2(vn, w) / vn);
}

}  // namespace counterswarm::math
