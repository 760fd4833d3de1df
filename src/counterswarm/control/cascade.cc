#include "counterswarm/control/cascade.h"

#include <cmath>

#include "counterswarm/math/rotations.h"

namespace counterswarm::control {

namespace {
constexpr const char* kModeNames[] = {"motors", "attitude", "rates", "velocity", "position",
                                      "altitude", "yaw", "hover", "takeoff", "land"};
}

const char* ModeName(Mode mode) { return kModeNames[static_cast<int>(mode)]; }

Mode ParseMode(const std::string& name) {
  for (int i = 0; i < 10; ++i) {
    if (name == kModeNames[i]) return static_cast<Mode>(i);
  }
  throw Error(fmt::format(
      "unknown control mode '{}' (expected motors, attitude, rates, velocity, position, altitude, "
      "yaw, hover, takeoff or land)",
      name));
}

Command Command::Motors(double u0, double u1, double u2, double u3) {
  Command c;
  c.mode = Mode::kMotors;
  c.motors = {u0, u1, u2, u3};
  return c;
}
Command Command::Attitude(double roll, double pitch, double yaw, double throttle) {
  Command c;
  c.mode = Mode::kAttitudeThrottle;
  c.roll_rad = roll;
  c.pitch_rad = pitch;
  c.yaw_rad = yaw;
  c.throttle = throttle;
  return c;
}
Command Command::Rates(double roll_rate, double pitch_rate, double yaw_rate, double throttle) {
  Command c;
  c.mode = Mode::kRateThrottle;
  c.rates_B = Eigen::Vector3d(roll_rate, pitch_rate, yaw_rate);
  c.throttle = throttle;
  return c;
}
Command Command::VelocityHeadless(const Eigen::Vector3d& v_W, double yaw_rad) {
  Command c;
  c.mode = Mode::kVelocity;
  c.v_W = v_W;
  c.yaw_mode = YawMode::kAngle;
  c.yaw_rad = yaw_rad;
  return c;
}
Command Command::VelocityYawRate(const Eigen::Vector3d& v_W, double yaw_rate_radps) {
  Command c;
  c.mode = Mode::kVelocity;
  c.v_W = v_W;
  c.yaw_mode = YawMode::kRate;
  c.yaw_rate_radps = yaw_rate_radps;
  return c;
}
Command Command::Velocity(const Eigen::Vector3d& v_W) {
  Command c;
  c.mode = Mode::kVelocity;
  c.v_W = v_W;
  c.yaw_mode = YawMode::kHoldCurrent;
  return c;
}
Command Command::MoveTo(const Eigen::Vector3d& p_W, double speed_mps) {
  Command c;
  c.mode = Mode::kPosition;
  c.p_W = p_W;
  c.speed_mps = speed_mps;
  return c;
}
Command Command::Altitude(double z_m) {
  Command c;
  c.mode = Mode::kAltitude;
  c.z_m = z_m;
  return c;
}
Command Command::RotateToYaw(double yaw_rad) {
  Command c;
  c.mode = Mode::kYaw;
  c.yaw_rad = yaw_rad;
  return c;
}
Command Command::Hover() { return Command{}; }
Command Command::Takeoff() {
  Command c;
  c.mode = Mode::kTakeoff;
  return c;
}
Command Command::Land() {
  Command c;
  c.mode = Mode::kLand;
  return c;
}

namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// Whether the fields that `cmd.mode` reads are finite (and the yaw fields its yaw mode reads).
bool CommandFinite(const Command& c) {
  auto yaw_ok = [&] {
    switch (c.yaw_mode) {
      case YawMode::kAngle: return std::isfinite(c.yaw_rad);
      case YawMode::kRate: return std::isfinite(c.yaw_rate_radps);
      case YawMode::kHoldCurrent: return true;
    }
    return false;
  };
  switch (c.mode) {
    case Mode::kMotors:
      return std::isfinite(c.motors[0]) && std::isfinite(c.motors[1]) && std::isfinite(c.motors[2]) &&
             std::isfinite(c.motors[3]);
    case Mode::kAttitudeThrottle:
      return std::isfinite(c.roll_rad) && std::isfinite(c.pitch_rad) && std::isfinite(c.yaw_rad) &&
             std::isfinite(c.throttle);
    case Mode::kRateThrottle: return Finite(c.rates_B) && std::isfinite(c.throttle);
    case Mode::kVelocity: return Finite(c.v_W) && yaw_ok();
    case Mode::kPosition: return Finite(c.p_W) && std::isfinite(c.speed_mps) && yaw_ok();
    case Mode::kAltitude: return std::isfinite(c.z_m);
    case Mode::kYaw: return std::isfinite(c.yaw_rad);
    case Mode::kHover:
    case Mode::kTakeoff:
    case Mode::kLand: return true;
  }
  return false;
}

double Clamp01(double x) { return x < 0 ? 0 : (x > 1 ? 1 : x); }

}  // namespace

void ValidateCommand(const Command& c) {
  ThrowUnless(CommandFinite(c), "control command '{}' has a NaN or infinite field", ModeName(c.mode));
  if (c.mode == Mode::kMotors) {
    for (int i = 0; i < physics::kNumRotors; ++i) {
      ThrowUnless(c.motors[i] >= 0 && c.motors[i] <= 1,
                  "motor signal {} must be in [0, 1], got {}", i, c.motors[i]);
    }
  }
  if (c.mode == Mode::kAttitudeThrottle || c.mode == Mode::kRateThrottle) {
    ThrowUnless(c.throttle >= 0 && c.throttle <= 1, "throttle must be in [0, 1], got {}", c.throttle);
  }
  if (c.mode == Mode::kPosition) {
    ThrowUnless(c.speed_mps >= 0, "move-to-position speed limit must be >= 0 m/s (0 = default), got {}",
                c.speed_mps);
  }
}

void CascadeParams::Validate() const {
  rate.Validate();
  attitude.Validate();
  velocity.Validate();
  position.Validate();
  ThrowUnless(std::isfinite(takeoff_height_m) && takeoff_height_m > 0,
              "control.takeoff_height_m must be > 0 m, got {}", takeoff_height_m);
  ThrowUnless(std::isfinite(takeoff_speed_mps) && takeoff_speed_mps > 0,
              "control.takeoff_speed_mps must be > 0 m/s, got {}", takeoff_speed_mps);
  ThrowUnless(std::isfinite(land_speed_mps) && land_speed_mps > 0,
              "control.land_speed_mps must be > 0 m/s, got {}", land_speed_mps);
  ThrowUnless(std::isfinite(arrive_tolerance_m) && arrive_tolerance_m > 0,
              "control.arrive_tolerance_m must be > 0 m, got {}", arrive_tolerance_m);
  ThrowUnless(std::isfinite(arrive_speed_mps) && arrive_speed_mps > 0,
              "control.arrive_speed_mps must be > 0 m/s, got {}", arrive_speed_mps);
  ThrowUnless(std::isfinite(yaw_tolerance_rad) && yaw_tolerance_rad > 0,
              "control.yaw_tolerance_rad must be > 0 rad, got {}", yaw_tolerance_rad);
}

void ResetCascade(CascadeState* state) { *state = CascadeState{}; }

physics::MotorCommand CascadeStep(const CascadeParams& params, CascadeState* st,
                                  const Command& cmd_in, const physics::QuadrotorState& x,
                                  const physics::QuadrotorParams& airframe, double dt) {
  // Reject non-finite commands: hover instead (keeping the hover anchor if already hovering).
  static const Command kHover = Command::Hover();
  const Command* cmd = &cmd_in;
  if (!CommandFinite(cmd_in)) {
    ++st->rejected_commands;
    cmd = &kHover;
    if (st->has_command && st->mode == Mode::kHover) {
      // keep anchor: pretend the seq matches
      st->seq = kHover.seq;
    }
  }
  // New command: capture the anchors.
  if (!st->has_command || cmd->mode != st->mode || cmd->seq != st->seq) {
    const double yaw_now = math::YawOf(x.q_WB);
    st->has_command = true;
    st->mode = cmd->mode;
    st->seq = cmd->seq;
    st->anchor_p_W = x.p_WB;
    st->anchor_yaw_rad = yaw_now;
    st->yaw_setpoint_rad = yaw_now;
    st->q_yaw_setpoint = math::QuatFromYaw(yaw_now);
  }

  const MixerMatrix mixer = MakeMixer(airframe);
  switch (cmd->mode) {
    case Mode::kMotors: {
      physics::MotorCommand m;
      for (int i = 0; i < physics::kNumRotors; ++i) m.u[i] = Clamp01(cmd->motors[i]);
      return m;
    }
    case Mode::kRateThrottle: {
      const Eigen::Vector3d torque = RateControllerStep(params.rate, &st->rate, cmd->rates_B, x.w_WB_B, dt);
      return Mix(mixer, Clamp01(cmd->throttle), torque);
    }
    case Mode::kAttitudeThrottle: {
      const Eigen::Vector3d rates =
          AttitudeControllerStep(params.attitude, cmd->roll_rad, cmd->pitch_rad, cmd->yaw_rad, x.q_WB);
      const Eigen::Vector3d torque = RateControllerStep(params.rate, &st->rate, rates, x.w_WB_B, dt);
      return Mix(mixer, Clamp01(cmd->throttle), torque);
    }
    default: break;
  }

  // Modes entering at the top: a velocity command and a heading target.
  Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();
  double yaw_sp = st->anchor_yaw_rad;
  bool yaw_rate_mode = false;
  auto yaw_from_mode = [&] {
    switch (cmd->yaw_mode) {
      case YawMode::kAngle: yaw_sp = cmd->yaw_rad; break;
      case YawMode::kRate: yaw_rate_mode = true; break;
      case YawMode::kHoldCurrent: yaw_sp = st->anchor_yaw_rad; break;
    }
  };
  const Eigen::Vector3d& a = st->anchor_p_W;
  switch (cmd->mode) {
    case Mode::kVelocity:
      v_cmd = cmd->v_W;
      yaw_from_mode();
      break;
    case Mode::kPosition:
      v_cmd = PositionControllerStep(params.position, cmd->p_W, x.p_WB, cmd->speed_mps);
      yaw_from_mode();
      break;
    case Mode::kAltitude:
      v_cmd = PositionControllerStep(params.position, Eigen::Vector3d(a.x(), a.y(), cmd->z_m), x.p_WB, 0);
      break;
    case Mode::kYaw:
      v_cmd = PositionControllerStep(params.position, a, x.p_WB, 0);
      yaw_sp = cmd->yaw_rad;
      break;
    case Mode::kHover:
      v_cmd = PositionControllerStep(params.position, a, x.p_WB, 0);
      break;
    case Mode::kTakeoff:
      v_cmd = PositionControllerStep(params.position,
                                     Eigen::Vector3d(a.x(), a.y(), a.z() + params.takeoff_height_m),
                                     x.p_WB, params.takeoff_speed_mps);
      break;
    case Mode::kLand:
      v_cmd = PositionControllerStep(params.position, a, x.p_WB, 0);
      v_cmd.z() = -params.land_speed_mps;
      break;
    default: break;
  }

  // On the ground with no wish to climb: motors idle, integrators cleared.
  if (x.landed && v_cmd.z() <= 0.05) {
    st->rate = RateControllerState{};
    st->velocity = VelocityControllerState{};
    return physics::MotorCommand{};
  }

  // The tilt is expressed in the heading frame the attitude target is built with: the
  // current heading in yaw-rate mode, else the yaw set-point. (Tilting in the current
  // heading while the target holds the set-point would turn the thrust by the yaw error:
  // a headless velocity would swing while the drone turns.)
  const Eigen::Vector2d heading_now = math::HeadingOf(x.q_WB);
  if (!yaw_rate_mode && yaw_sp != st->yaw_setpoint_rad) {
    st->yaw_setpoint_rad = yaw_sp;
    st->q_yaw_setpoint = math::QuatFromYaw(yaw_sp);
  }
  const Eigen::Vector2d heading =
      yaw_rate_mode ? heading_now
                    : Eigen::Vector2d(std::cos(st->yaw_setpoint_rad), std::sin(st->yaw_setpoint_rad));
  const TiltThrottle tt =
      VelocityControllerStep(params.velocity, &st->velocity, v_cmd, x.v_WB, heading,
                             physics::HoverSignal(airframe), params.attitude.max_tilt_rad, dt);
  Eigen::Vector3d rates;
  if (yaw_rate_mode) {
    // Level the attitude about the current heading; the yaw rate is commanded directly.
    rates = AttitudeControllerStepHeading(params.attitude, tt.roll_rad, tt.pitch_rad, heading_now, x.q_WB);
    rates.z() = cmd->yaw_rate_radps;
  } else {
    rates = AttitudeControllerStepYawQuat(params.attitude, tt.roll_rad, tt.pitch_rad, st->q_yaw_setpoint, x.q_WB);
  }
  const Eigen::Vector3d torque = RateControllerStep(params.rate, &st->rate, rates, x.w_WB_B, dt);
  return Mix(mixer, tt.throttle, torque);
}

bool CommandDone(const CascadeParams& params, const CascadeState& st, const Command& cmd,
                 const physics::QuadrotorState& x) {
  if (!st.has_command || st.mode != cmd.mode || st.seq != cmd.seq) return false;
  const double speed = x.v_WB.norm();
  const bool slow = speed < params.arrive_speed_mps;
  switch (cmd.mode) {
    case Mode::kPosition:
      return (x.p_WB - cmd.p_W).norm() < params.arrive_tolerance_m && slow;
    case Mode::kTakeoff: {
      const Eigen::Vector3d goal = st.anchor_p_W + Eigen::Vector3d(0, 0, params.takeoff_height_m);
      return (x.p_WB - goal).norm() < params.arrive_tolerance_m && slow;
    }
    case Mode::kAltitude:
      return std::abs(x.p_WB.z() - cmd.z_m) < params.arrive_tolerance_m && slow;
    case Mode::kLand:
      return x.landed;
    case Mode::kYaw:
      return std::abs(math::WrapAngle(math::YawOf(x.q_WB) - cmd.yaw_rad)) < params.yaw_tolerance_rad &&
             std::abs(x.w_WB_B.z()) < 0.1;
    default:
      return false;
  }
}

int StepControlledTick(const CascadeParams& params, CascadeState* state, const Command& cmd,
                       const physics::QuadrotorParams& airframe, const physics::Scene& scene,
                       const physics::PhysicsParams& physics, physics::QuadrotorState* x,
                       physics::ContactEvent* event) {
  physics::ContactEvent tick;
  int bad = 0;
  for (int k = 0; k < physics.substeps_per_tick; ++k) {
    const physics::MotorCommand m = CascadeStep(params, state, cmd, *x, airframe, physics.substep_s);
    physics::ContactEvent e;
    bad += physics::StepQuadrotor(airframe, scene, physics, m, x, &e);
    physics::MergeEvent(e, &tick);
  }
  if (event) *event = tick;
  return bad;
}

}  // namespace counterswarm::control
