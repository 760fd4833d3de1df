#include "counterswarm/physics/contact.h"

#include <algorithm>
#include <cmath>

#include "counterswarm/math/rotations.h"

namespace counterswarm::physics {

namespace {

// AirSim's kAxisTolerance (FastPhysicsEngine.hpp): |n_B.z| within 0.25 of 1 is "straight on".
constexpr double kGroundLockAxisTolerance = 0.25;

// Projects the state out of a surface with unit normal n by `depth`, applies the impact
// response of the header and returns the approach speed (0 if separating). `n_B_z` is the
// body z component of n (for the ground lock); `locked` is set when ground lock applies.
double Respond(const Eigen::Vector3d& n, double depth, double n_B_z, const ContactMaterial& mat,
               const PhysicsParams& physics, QuadrotorState* s, bool* settled, bool* locked) {
  s->p_WB += depth * n;
  const double vn = s->v_WB.dot(n);
  *settled = false;
  *locked = false;
  if (vn >= 0) return 0.0;
  const double impact = -vn;
  double new_vn = 0.0;
  double friction = mat.friction;
  if (impact > physics.crash_speed_mps) {
    new_vn = 0.0;  // a crash is plastic
  } else if (mat.ground_lock && n.z() > 0.5 && std::abs(n_B_z) >= 1.0 - kGroundLockAxisTolerance &&
             -s->v_WB.z() > std::abs(s->v_WB.x()) && -s->v_WB.z() > std::abs(s->v_WB.y())) {
    *locked = true;  // AirSim: restitution 0, friction 1, then lock
    friction = 1.0;
  } else if (impact > physics.rest_speed_mps) {
    new_vn = mat.restitution * impact;
  } else {
    *settled = true;
  }
  const double dvn = new_vn - vn;  // > 0
  Eigen::Vector3d vt = s->v_WB - vn * n;
  const double vt_norm = vt.norm();
  const double dvt = friction * dvn;
  vt *= vt_norm > dvt ? 1.0 - dvt / vt_norm : 0.0;
  s->v_WB = vt + new_vn * n;
  return impact;
}

ContactEvent MakeEvent(double impact, int box, const PhysicsParams& physics) {
  ContactEvent e;
  if (impact <= 0) return e;
  e.impact_speed_mps = impact;
  e.box_index = box;
  if (impact > physics.crash_speed_mps) {
    e.kind = ContactEvent::Kind::kCrash;
  } else {
    e.kind = box < 0 ? ContactEvent::Kind::kGroundTouch : ContactEvent::Kind::kBoxTouch;
  }
  return e;
}

inline Eigen::Vector3d HalfExtents(const QuadrotorParams& params) {
  return Eigen::Vector3d(params.collision_radius_m, params.collision_radius_m, params.ground_clearance_m);
}

// Overlap of the oriented contact box (centre p, rotation R, world AABB half extents e) with
// box b on the world axes (returned, all > 0 if overlapping there) and false if a body axis
// separates them.
inline bool Overlap(const Eigen::Vector3d& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& half,
                    const Eigen::Vector3d& e, const Box& b, Eigen::Vector3d* overlap) {
  const Eigen::Vector3d lo = (p - e).cwiseMax(b.min_W);
  const Eigen::Vector3d hi = (p + e).cwiseMin(b.max_W);
  *overlap = hi - lo;
  if (!(overlap->array() > 0).all()) return false;
  const Eigen::Vector3d bh = 0.5 * (b.max_W - b.min_W);
  const Eigen::Vector3d d = 0.5 * (b.min_W + b.max_W) - p;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d a = R.col(j);
    if (std::abs(a.dot(d)) >= half[j] + a.cwiseAbs().dot(bh)) return false;
  }
  return true;
}

}  // namespace

bool OverlapsBox(const QuadrotorParams& params, const Eigen::Vector3d& p, const Box& b,
                 const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d half = HalfExtents(params);
  const Eigen::Vector3d e = R.cwiseAbs() * half;
  Eigen::Vector3d overlap;
  return Overlap(p, R, half, e, b, &overlap);
}

ContactEvent ResolveContacts(const QuadrotorParams& params, const Scene& scene,
                             const PhysicsParams& physics, double lift_W_z_n,
                             QuadrotorState* s) {
  ContactEvent event;
  bool support = false;  // settled on an upward-facing surface this substep
  bool locked = false;   // ground lock engaged this substep
  double support_z = 0;  // height of that surface

  // The oriented box reaches at most |half|_1 from the CG along any world axis: far from
  // every surface (the common case) no rotation matrix is built.
  const Eigen::Vector3d half = HalfExtents(params);
  const double reach = half.x() + half.y() + half.z();

  // Ground plane: the lowest corner of the oriented box, e_z = sum_j |R_zj| half_j.
  if (scene.has_ground && s->p_WB.z() < scene.ground_z + reach) {
    const Eigen::Quaterniond& q = s->q_WB;
    const double r20 = 2 * (q.x() * q.z() - q.w() * q.y()), r21 = 2 * (q.y() * q.z() + q.w() * q.x());
    const double r22 = 1 - 2 * (q.x() * q.x() + q.y() * q.y());
    const double e_z = std::abs(r20) * half.x() + std::abs(r21) * half.y() + std::abs(r22) * half.z();
    const double h = scene.ground_z + e_z;
    if (s->p_WB.z() < h) {
      bool settled = false, lock = false;
      const double impact = Respond(Eigen::Vector3d::UnitZ(), h - s->p_WB.z(), r22, scene.material,
                                    physics, s, &settled, &lock);
      if (settled || lock || impact == 0.0) {
        support = true;
        support_z = scene.ground_z;
      }
      locked = locked || lock;
      MergeEvent(MakeEvent(impact, -1, physics), &event);
    }
  }

  // Axis-aligned boxes: push out along the world axis of least overlap.
  bool have_R = false;
  Eigen::Matrix3d R;
  Eigen::Vector3d e;  // world half extents of the oriented box
  for (size_t k = 0; k < scene.boxes.size(); ++k) {
    const Box& b = scene.boxes[k];
    // Cheap rejection on x and y first: most boxes are far away.
    if (s->p_WB.x() + reach <= b.min_W.x() || s->p_WB.x() - reach >= b.max_W.x() ||
        s->p_WB.y() + reach <= b.min_W.y() || s->p_WB.y() - reach >= b.max_W.y()) {
      continue;
    }
    if (!have_R) {
      R = s->q_WB.toRotationMatrix();
      e = R.cwiseAbs() * half;
      have_R = true;
    }
    Eigen::Vector3d overlap;
    if (!Overlap(s->p_WB, R, half, e, b, &overlap)) continue;
    int axis = 0;
    overlap.minCoeff(&axis);
    const Eigen::Vector3d centre = 0.5 * (b.min_W + b.max_W);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = s->p_WB[axis] >= centre[axis] ? 1.0 : -1.0;
    bool settled = false, lock = false;
    const double impact = Respond(n, overlap[axis], R.col(2).dot(n), scene.material, physics, s,
                                  &settled, &lock);
    if (axis == 2 && n.z() > 0 && (settled || lock || impact == 0.0)) {
      support = true;
      support_z = b.max_W.z();
    }
    locked = locked || lock;
    MergeEvent(MakeEvent(impact, static_cast<int>(k), physics), &event);
  }

  // World bounds (an axis with min >= max is unbounded).
  for (int i = 0; i < 3; ++i) {
    const double lo = scene.bounds_min_W[i], hi = scene.bounds_max_W[i];
    if (!(lo < hi)) continue;
    double speed = 0;
    if (s->p_WB[i] < lo) {
      s->p_WB[i] = lo;
      speed = std::max(0.0, -s->v_WB[i]);
      s->v_WB[i] = std::max(0.0, s->v_WB[i]);
    } else if (s->p_WB[i] > hi) {
      s->p_WB[i] = hi;
      speed = std::max(0.0, s->v_WB[i]);
      s->v_WB[i] = std::min(0.0, s->v_WB[i]);
    } else {
      continue;
    }
    ContactEvent ev;
    ev.kind = ContactEvent::Kind::kOutOfBounds;
    ev.impact_speed_mps = speed;
    MergeEvent(ev, &event);
  }

  if (event.kind == ContactEvent::Kind::kCrash || event.kind == ContactEvent::Kind::kOutOfBounds) {
    s->crashed = true;
  }

  // Settle into the landed state (ground lock: at once, whatever the thrust; it lifts off
  // on the next substep if the thrust exceeds the weight, as AirSim's grounded flag).
  const bool rests = support && std::abs(s->v_WB.z()) <= 1e-12 &&
                     s->v_WB.head<2>().squaredNorm() < physics.rest_speed_mps * physics.rest_speed_mps &&
                     lift_W_z_n < params.mass_kg * params.gravity;
  if (rests || (support && locked)) {
    s->landed = true;
    s->v_WB.setZero();
    s->w_WB_B.setZero();
    s->q_WB = math::QuatFromYaw(math::YawOf(s->q_WB));
    s->p_WB.z() = support_z + params.ground_clearance_m;
  }
  return event;
}

}  // namespace counterswarm::physics
