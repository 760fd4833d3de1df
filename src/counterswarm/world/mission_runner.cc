#include "counterswarm/world/mission_runner.h"

#include <cmath>
#include <numbers>

#include "counterswarm/common/check.h"
#include "counterswarm/math/rotations.h"

namespace counterswarm::world {
namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}

MissionRunner::MissionRunner(const Mission& mission, World* world, int drone)
    : mission_(mission), world_(world), drone_(drone) {
  mission_.Validate();
  CS_DEMAND(world_ != nullptr, "MissionRunner needs a world");
  start_p_W_ = world_->state(drone_).p_WB;  // also range-checks the drone id
  // A target outside the world bounds can never be reached: refuse it now rather than fly
  // the step into its timeout (or out of the bounds).
  const physics::Scene& scene = world_->scene();
  auto check = [&](size_t i, const Eigen::Vector3d& t, const char* what, int first_axis) {
    for (int a = first_axis; a < 3; ++a) {
      const bool off = scene.bounds_min_W[a] == scene.bounds_max_W[a];
      ThrowUnless(off || (t[a] >= scene.bounds_min_W[a] && t[a] <= scene.bounds_max_W[a]),
                  "mission step {} (steps[{}]): {} ({}, {}, {}) m of drone '{}' lies "
                  "outside the world bounds [{}, {}, {}]..[{}, {}, {}] m (map.bounds_min_m, "
                  "map.bounds_max_m) and could never be reached",
                  i, i, what, t.x(), t.y(), t.z(), world_->name(drone_), scene.bounds_min_W.x(),
                  scene.bounds_min_W.y(), scene.bounds_min_W.z(), scene.bounds_max_W.x(),
                  scene.bounds_max_W.y(), scene.bounds_max_W.z());
    }
  };
  for (size_t i = 0; i < mission_.steps.size(); ++i) {
    const MissionStep& s = mission_.steps[i];
    if (s.action == "goto") check(i, Target(s), "goto target", 0);
    if (s.action == "altitude") {
      check(i, Eigen::Vector3d(start_p_W_.x(), start_p_W_.y(), InFrame(0, 0, s.z_m).z()),
            "altitude target", 2);
    }
    for (size_t k = 0; k + 2 < s.waypoints_m.size() && s.action == "path"; k += 3) {
      check(i, InFrame(s.waypoints_m[k], s.waypoints_m[k + 1], s.waypoints_m[k + 2]),
            "path waypoint", 0);
    }
  }
}

Eigen::Vector3d MissionRunner::InFrame(double x, double y, double z) const {
  const Eigen::Vector3d t(x, y, z);
  return mission_.frame == "start" ? Eigen::Vector3d(start_p_W_ + t) : t;
}

Eigen::Vector3d MissionRunner::Target(const MissionStep& step) const {
  return InFrame(step.target_m[0], step.target_m[1], step.target_m[2]);
}

double MissionRunner::HeadingFor(const MissionStep& s) const {
  return s.hold_yaw ? s.yaw_deg * kDegToRad : math::YawOf(world_->state(drone_).q_WB);
}

bool MissionRunner::completed() const {
  if (!finished() || world_->state(drone_).crashed) return false;
  for (const auto& o : outcomes_) {
    if (!o.succeeded) return false;
  }
  return true;
}

void MissionRunner::StartStep() {
  const MissionStep& s = mission_.steps[current_];
  const physics::QuadrotorState& x = world_->state(drone_);
  step_start_s_ = world_->time_s();
  step_start_z_ = x.p_WB.z();
  step_yaw_rad_ = HeadingFor(s);
  const Eigen::Vector3d v(s.velocity_mps[0], s.velocity_mps[1], s.velocity_mps[2]);
  const double throttle =
      s.throttle >= 0 ? s.throttle
                      : physics::HoverSignal(world_->airframe(drone_),
                                             world_->physics().DensityRatioAt(x.p_WB.z()));
  if (s.action == "takeoff") {
    world_->set_takeoff_height(drone_, s.altitude_m);
    world_->Takeoff(drone_);
  } else if (s.action == "goto") {
    if (s.hold_yaw) {
      world_->MoveToWithYaw(drone_, Target(s), s.speed_mps, step_yaw_rad_);
    } else {
      world_->MoveTo(drone_, Target(s), s.speed_mps);
    }
  } else if (s.action == "path") {
    path_.assign(1, x.p_WB);
    for (size_t k = 0; k + 2 < s.waypoints_m.size(); k += 3) {
      path_.push_back(InFrame(s.waypoints_m[k], s.waypoints_m[k + 1], s.waypoints_m[k + 2]));
    }
    path_segment_ = 0;
    path_final_ = false;
    FollowPath(s);
  } else if (s.action == "altitude") {
    world_->SetAltitude(drone_, InFrame(0, 0, s.z_m).z());
  } else if (s.action == "velocity") {
    world_->SetVelocityHeadless(drone_, v, step_yaw_rad_);
  } else if (s.action == "velocity_body") {
    // Body frame of the step start, yaw only (AirSim's moveByVelocityBodyFrame): x forward,
    // y left, z up; converted once, so the world velocity stays fixed during the step.
    const double yaw0 = math::YawOf(x.q_WB);
    const Eigen::Vector3d v_W(std::cos(yaw0) * v.x() - std::sin(yaw0) * v.y(),
                              std::sin(yaw0) * v.x() + std::cos(yaw0) * v.y(), v.z());
    world_->SetVelocityHeadless(drone_, v_W, step_yaw_rad_);
  } else if (s.action == "velocity_yaw_rate") {
    world_->SetVelocityYawRate(drone_, v, s.yaw_rate_dps * kDegToRad);
  } else if (s.action == "yaw_rate") {
    world_->SetVelocityYawRate(drone_, Eigen::Vector3d::Zero(), s.yaw_rate_dps * kDegToRad);
  } else if (s.action == "attitude") {
    world_->SetAttitudeThrottle(drone_, s.roll_deg * kDegToRad, s.pitch_deg * kDegToRad,
                                step_yaw_rad_, throttle);
  } else if (s.action == "rates") {
    world_->SetRatesThrottle(drone_, s.roll_rate_dps * kDegToRad, s.pitch_rate_dps * kDegToRad,
                             s.yaw_rate_dps * kDegToRad, throttle);
  } else if (s.action == "motors") {
    world_->SetMotors(drone_, s.motors[0], s.motors[1], s.motors[2], s.motors[3]);
  } else if (s.action == "free") {
    world_->SetMotors(drone_, 0, 0, 0, 0);
  } else if (s.action == "hover") {
    world_->Hover(drone_);
  } else if (s.action == "yaw") {
    step_yaw_rad_ = s.yaw_deg * kDegToRad;
    world_->RotateToYaw(drone_, step_yaw_rad_);
  } else if (s.action == "land") {
    world_->Land(drone_);
  }
  started_ = true;
}

void MissionRunner::FollowPath(const MissionStep& s) {
  if (path_final_) return;
  const Eigen::Vector3d p = world_->state(drone_).p_WB;
  // Move on to the next segment once the drone's projection passes the end of this one.
  double t = 0.0;
  while (path_segment_ + 1 < path_.size()) {
    const Eigen::Vector3d ab = path_[path_segment_ + 1] - path_[path_segment_];
    const double len2 = ab.squaredNorm();
    t = len2 > 0 ? (p - path_[path_segment_]).dot(ab) / len2 : 1.0;
    if (t < 1.0 || path_segment_ + 2 == path_.size()) break;
    ++path_segment_;
  }
  t = std::clamp(t, 0.0, 1.0);
  // The carrot: lookahead_m along the path from the projection.
  size_t k = path_segment_;
  Eigen::Vector3d carrot = path_[k] + t * (path_[k + 1] - path_[k]);
  double ahead = s.lookahead_m;
  while (k + 1 < path_.size()) {
    const double rest = (path_[k + 1] - carrot).norm();
    if (rest >= ahead) {
      carrot += ahead * (path_[k + 1] - carrot) / rest;
      ahead = 0;
      break;
    }
    ahead -= rest;
    carrot = path_[++k];
  }
  if (ahead > 0 || (p - path_.back()).norm() <= s.lookahead_m) {
    // Within lookahead of the end: approach the last waypoint as a goto (decelerating).
    if (s.hold_yaw) {
      world_->MoveToWithYaw(drone_, path_.back(), s.speed_mps, step_yaw_rad_);
    } else {
      world_->MoveTo(drone_, path_.back(), s.speed_mps);
    }
    path_final_ = true;
    return;
  }
  const Eigen::Vector3d to = carrot - p;
  const double d = to.norm();
  const Eigen::Vector3d v = d > 1e-9 ? Eigen::Vector3d(s.speed_mps * to / d) : Eigen::Vector3d::Zero();
  world_->SetVelocityHeadless(drone_, v, step_yaw_rad_);
}

bool MissionRunner::StepDone(const MissionStep& s) const {
  const physics::QuadrotorState& x = world_->state(drone_);
  const double elapsed = world_->time_s() - step_start_s_;
  if (s.timed()) return elapsed >= s.duration_s - 1e-9;
  const bool slow = x.v_WB.norm() < s.speed_tolerance_mps;
  if (s.action == "takeoff") {
    const double goal_z = start_p_W_.z() + s.altitude_m;
    return !x.landed && std::abs(x.p_WB.z() - goal_z) < s.tolerance_m && slow;
  }
  if (s.action == "goto") return (x.p_WB - Target(s)).norm() < s.tolerance_m && slow;
  if (s.action == "path") {
    return path_final_ && (x.p_WB - path_.back()).norm() < s.tolerance_m && slow;
  }
  if (s.action == "altitude") {
    return std::abs(x.p_WB.z() - InFrame(0, 0, s.z_m).z()) < s.tolerance_m && slow;
  }
  if (s.action == "yaw") {
    return std::abs(math::WrapAngle(math::YawOf(x.q_WB) - step_yaw_rad_)) <
               s.tolerance_deg * kDegToRad &&
           std::abs(x.w_WB_B.z()) < s.yaw_rate_tolerance_dps * kDegToRad;
  }
  if (s.action == "land") return x.landed && x.v_WB.norm() < 0.1;
  return true;
}

void MissionRunner::Update() {
  // Several instantaneous steps may finish in one tick; each issues its command once.
  for (int guard = 0; guard < 64 && !finished(); ++guard) {
    const MissionStep& s = mission_.steps[current_];
    if (!started_) {
      StartStep();
      return;  // the command runs for at least one tick
    }
    const double elapsed = world_->time_s() - step_start_s_;
    const bool crashed = world_->state(drone_).crashed;
    const bool lost_altitude =
        s.action == "hover" && step_start_z_ - world_->state(drone_).p_WB.z() > s.tolerance_m;
    const bool done = StepDone(s);
    const bool timeout = !s.timed() && !done && elapsed >= s.timeout_s - 1e-9;
    if (!done && !timeout && !crashed && !lost_altitude) {
      if (s.action == "path") FollowPath(s);
      return;
    }
    StepOutcome o;
    o.action = s.action;
    o.succeeded = done && !crashed && !lost_altitude;
    o.timed_out = timeout;
    o.result = crashed         ? "crashed"
               : lost_altitude ? "altitude_lost"
               : timeout       ? "timed_out"
                               : "succeeded";
    o.start_s = step_start_s_;
    o.end_s = world_->time_s();
    outcomes_.push_back(o);
    ++current_;
    started_ = false;
    if (crashed) {  // a crashed drone stops its mission; remaining steps count as failed
      while (current_ < mission_.steps.size()) {
        StepOutcome f;
        f.action = mission_.steps[current_++].action;
        f.result = "not_run";
        f.start_s = f.end_s = world_->time_s();
        outcomes_.push_back(f);
      }
      world_->SetMotors(drone_, 0, 0, 0, 0);
    }
  }
}

}  // namespace counterswarm::world
