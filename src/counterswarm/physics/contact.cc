#include "counterswarm/physics/contact.h"

#include <algorithm>
#include <cmath>

#include "counterswarm/math/rotations.h"

namespace counterswarm::physics {

namespace {

// Projects the state out of a surface with unit normal n by `depth`, applies the impact
// response of the header and returns the approach speed (0 if separating).
double Respond(const Eigen::Vector3d& n, double depth, const ContactMaterial& mat,
               const PhysicsParams& physics, QuadrotorState* s, bool* settled) {
  s->p_WB += depth * n;
  const double vn = s->v_WB.dot(n);
  *settled = false;
  if (vn >= 0) return 0.0;
  const double impact = -vn;
  double new_vn = 0.0;
  if (impact > physics.crash_speed_mps) {
    new_vn = 0.0;  // a crash is plastic
  } else if (impact > physics.rest_speed_mps) {
    new_vn = mat.restitution * impact;
  } else {
    *settled = true;
  }
  const double dvn = new_vn - vn;  // > 0
  Eigen::Vector3d vt = s->v_WB - vn * n;
  const double vt_norm = vt.norm();
  const double dvt = mat.friction * dvn;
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

}  // namespace

bool OverlapsBox(const QuadrotorParams& params, const Eigen::Vector3d& p, const Box& b) {
  const Eigen::Vector3d half(params.collision_radius_m, params.collision_radius_m,
                             params.ground_clearance_m);
  return ((p + half).array() > b.min_W.array()).all() &&
         ((p - half).array() < b.max_W.array()).all();
}

ContactEvent ResolveContacts(const QuadrotorParams& params, const Scene& scene,
                             const PhysicsParams& physics, double lift_W_z_n,
                             QuadrotorState* s) {
  ContactEvent event;
  bool support = false;  // settled on an upward-facing surface this substep

  // Ground plane.
  if (scene.has_ground) {
    const double h = scene.ground_z + params.ground_clearance_m;
    if (s->p_WB.z() < h) {
      bool settled = false;
      const double impact =
          Respond(Eigen::Vector3d::UnitZ(), h - s->p_WB.z(), scene.material, physics, s, &settled);
      support = support || settled || impact == 0.0;
      MergeEvent(MakeEvent(impact, -1, physics), &event);
    }
  }

  // Axis-aligned boxes: push out along the axis of least overlap.
  const Eigen::Vector3d half(params.collision_radius_m, params.collision_radius_m,
                             params.ground_clearance_m);
  for (size_t k = 0; k < scene.boxes.size(); ++k) {
    const Box& b = scene.boxes[k];
    // Cheap rejection on x and y first: most boxes are far away.
    if (s->p_WB.x() + half.x() <= b.min_W.x() || s->p_WB.x() - half.x() >= b.max_W.x() ||
        s->p_WB.y() + half.y() <= b.min_W.y() || s->p_WB.y() - half.y() >= b.max_W.y()) {
      continue;
    }
    const Eigen::Vector3d lo = (s->p_WB - half).cwiseMax(b.min_W);
    const Eigen::Vector3d hi = (s->p_WB + half).cwiseMin(b.max_W);
    const Eigen::Vector3d overlap = hi - lo;
    if (!(overlap.array() > 0).all()) continue;
    int axis = 0;
    overlap.minCoeff(&axis);
    const Eigen::Vector3d centre = 0.5 * (b.min_W + b.max_W);
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = s->p_WB[axis] >= centre[axis] ? 1.0 : -1.0;
    bool settled = false;
    const double impact = Respond(n, overlap[axis], scene.material, physics, s, &settled);
    if (axis == 2 && n.z() > 0) support = support || settled || impact == 0.0;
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
    ContactEvent e;
    e.kind = ContactEvent::Kind::kOutOfBounds;
    e.impact_speed_mps = speed;
    MergeEvent(e, &event);
  }

  if (event.kind == ContactEvent::Kind::kCrash || event.kind == ContactEvent::Kind::kOutOfBounds) {
    s->crashed = true;
  }

  // Settle into the landed state.
  if (support && std::abs(s->v_WB.z()) <= 1e-12 &&
      s->v_WB.head<2>().squaredNorm() < physics.rest_speed_mps * physics.rest_speed_mps &&
      lift_W_z_n < params.mass_kg * params.gravity) {
    s->landed = true;
    s->v_WB.setZero();
    s->w_WB_B.setZero();
    s->q_WB = math::QuatFromYaw(math::YawOf(s->q_WB));
  }
  return event;
}

}  // namespace counterswarm::physics
