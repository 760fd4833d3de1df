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
  // A goto target outside the world bounds can never be reached: refuse it now rather than
  // fly the step into its timeout (or out of the bounds).
  const physics::Scene& scene = world_->scene();
  for (size_t i = 0; i < mission_.steps.size(); ++i) {
    const MissionStep& s = mission_.steps[i];
    if (s.action != "goto") continue;
    const Eigen::Vector3d t = Target(s);
    for (int a = 0; a < 3; ++a) {
      const bool off = scene.bounds_min_W[a] == scene.bounds_max_W[a];
      ThrowUnless(off || (t[a] >= scene.bounds_min_W[a] && t[a] <= scene.bounds_max_W[a]),
                  "mission step {} (steps[{}]): goto target ({}, {}, {}) m of drone '{}' lies "
                  "outside the world bounds [{}, {}, {}]..[{}, {}, {}] m (map.bounds_min_m, "
                  "map.bounds_max_m) and could never be reached",
                  i, i, t.x(), t.y(), t.z(), world_->name(drone_), scene.bounds_min_W.x(),
                  scene.bounds_min_W.y(), scene.bounds_min_W.z(), scene.bounds_max_W.x(),
                  scene.bounds_max_W.y(), scene.bounds_max_W.z());
    }
  }
}

Eigen::Vector3d MissionRunner::Target(const MissionStep& step) const {
  Eigen::Vector3d t(step.target_m[0], step.target_m[1], step.target_m[2]);
  return mission_.frame == "start" ? Eigen::Vector3d(start_p_W_ + t) : t;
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
  step_yaw_rad_ = s.hold_yaw ? s.yaw_deg * kDegToRad : math::YawOf(x.q_WB);
  if (s.action == "takeoff") {
    world_->set_takeoff_height(drone_, s.altitude_m);
    world_->Takeoff(drone_);
  } else if (s.action == "goto") {
    if (s.hold_yaw) {
      world_->MoveToWithYaw(drone_, Target(s), s.speed_mps, step_yaw_rad_);
    } else {
      world_->MoveTo(drone_, Target(s), s.speed_mps);
    }
  } else if (s.action == "velocity") {
    world_->SetVelocityHeadless(
        drone_, Eigen::Vector3d(s.velocity_mps[0], s.velocity_mps[1], s.velocity_mps[2]),
        step_yaw_rad_);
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

bool MissionRunner::StepDone(const MissionStep& s) const {
  const physics::QuadrotorState& x = world_->state(drone_);
  const double elapsed = world_->time_s() - step_start_s_;
  if (s.action == "takeoff") {
    const double goal_z = start_p_W_.z() + s.altitude_m;
    return !x.landed && std::abs(x.p_WB.z() - goal_z) < s.tolerance_m;
  }
  if (s.action == "goto") return (x.p_WB - Target(s)).norm() < s.tolerance_m;
  if (s.action == "velocity" || s.action == "hover") return elapsed >= s.duration_s - 1e-9;
  if (s.action == "yaw") {
    return std::abs(math::WrapAngle(math::YawOf(x.q_WB) - step_yaw_rad_)) <
           s.tolerance_deg * kDegToRad;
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
    const bool done = StepDone(s);
    const bool timeout = !done && elapsed >= s.timeout_s - 1e-9;
    if (!done && !timeout && !crashed) return;
    StepOutcome o;
    o.action = s.action;
    o.succeeded = done && !crashed;
    o.timed_out = timeout;
    o.start_s = step_start_s_;
    o.end_s = world_->time_s();
    outcomes_.push_back(o);
    ++current_;
    started_ = false;
    if (crashed) {  // a crashed drone stops its mission; remaining steps count as failed
      while (current_ < mission_.steps.size()) {
        StepOutcome f;
        f.action = mission_.steps[current_++].action;
        f.start_s = f.end_s = world_->time_s();
        outcomes_.push_back(f);
      }
      world_->SetMotors(drone_, 0, 0, 0, 0);
    }
  }
}

}  // namespace counterswarm::world
