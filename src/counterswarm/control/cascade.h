// SimpleFlight-style control cascade (AirSim's default flight controller, re-derived):
//
//   position P ──► velocity (xy P -> tilt, z PI -> throttle) ──► attitude P (angle level)
//        ──► body-rate P ──► QuadX mixer ──► four motor signals in [0, 1]
//
// A Command selects where the chain is entered (its Mode): per-rotor motor signals bypass
// everything; attitude + throttle enters at the angle stage; rates + throttle at the rate
// stage; velocity, position, altitude, yaw, hover, take-off and land enter at the top.
// Every stage is a small struct in its own file (rate_controller.h, attitude_controller.h,
// velocity_controller.h, position_controller.h, mixer.h) with its own params and state.
// The whole cascade runs at the physics substep (default 500 Hz) inside a 50 Hz command
// tick: the rate loop needs the fast rate to stay stable (see docs/control.md).
//
// Modes that hold something (hover, take-off, land, set altitude, rotate-to-yaw, and
// yaw-hold "current") capture an anchor (position, heading) when the command starts: when
// its mode or its `seq` differs from the previous call's. Bump `seq` to re-anchor with the
// same mode. Non-finite command fields are rejected: the cascade falls back to hover at the
// current anchor and counts the rejection (CascadeState::rejected_commands); use
// ValidateCommand at API boundaries to throw instead.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "counterswarm/control/attitude_controller.h"
#include "counterswarm/control/mixer.h"
#include "counterswarm/control/position_controller.h"
#include "counterswarm/control/rate_controller.h"
#include "counterswarm/control/velocity_controller.h"
#include "counterswarm/physics/dynamics.h"
#include "counterswarm/physics/quadrotor.h"

namespace counterswarm::control {

/// Where a command enters the cascade.
enum class Mode {
  kMotors,            // per-rotor motor signal ("PWM") in [0, 1], rotor order of quadrotor.h
  kAttitudeThrottle,  // roll, pitch, yaw angles (rad) + collective throttle in [0, 1]
  kRateThrottle,      // body rates roll/pitch/yaw (rad/s, FLU) + collective throttle in [0, 1]
  kVelocity,          // world velocity (m/s, ENU) + a yaw mode (angle hold "headless" or rate)
  kPosition,          // move to a world position (m) with a speed limit (m/s)
  kAltitude,          // hold the xy of the command start, go to altitude z (m)
  kYaw,               // hold the position of the command start, rotate to a heading (rad)
  kHover,             // hold position and heading of the command start
  kTakeoff,           // climb to takeoff_height_m above the start, holding xy and heading
  kLand,              // descend at land_speed_mps holding xy and heading; motors off once landed
};

/// Config/API name of a mode ("motors", "attitude", "rates", "velocity", "position",
/// "altitude", "yaw", "hover", "takeoff", "land").
const char* ModeName(Mode mode);
/// Parses a mode name; throws Error listing the accepted names.
Mode ParseMode(const std::string& name);

/// How the heading is controlled in velocity and position modes.
enum class YawMode {
  kAngle,        // hold heading yaw_rad (world, rad); "headless": independent of travel
  kRate,         // turn at yaw_rate_radps (rad/s, + = CCW seen from above)
  kHoldCurrent,  // hold the heading the drone had when the command started
};

/// A tagged command: `mode` says which fields are read. Build one with the factories.
struct Command {
  Mode mode = Mode::kHover;
  uint32_t seq = 0;  // bump to re-anchor a command of the same mode (new hover point, ...)

  std::array<double, physics::kNumRotors> motors = {0, 0, 0, 0};  // kMotors: signal per rotor, [0, 1]
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;  // kAttitudeThrottle; yaw_rad also kYaw / YawMode::kAngle
  Eigen::Vector3d rates_B = Eigen::Vector3d::Zero();  // kRateThrottle: rad/s, body FLU
  double throttle = 0;                               // kAttitudeThrottle / kRateThrottle: [0, 1]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();     // kVelocity: m/s, world ENU
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // kPosition: goal, m, world ENU
  double speed_mps = 0;       // kPosition: speed limit, m/s (<= 0: CascadeParams position max)
  double z_m = 0;             // kAltitude: goal altitude (world z), m
  YawMode yaw_mode = YawMode::kHoldCurrent;  // kVelocity / kPosition heading control
  double yaw_rate_radps = 0;  // YawMode::kRate, rad/s

  /// Per-rotor motor signals in [0, 1] (rotor order of quadrotor.h).
  static Command Motors(double u0, double u1, double u2, double u3);
  /// Attitude (rad; roll/pitch capped at attitude.max_tilt_rad) + collective throttle [0, 1].
  static Command Attitude(double roll_rad, double pitch_rad, double yaw_rad, double throttle);
  /// Body rates (rad/s, FLU; capped at rate.max_rate_radps) + collective throttle [0, 1].
  static Command Rates(double roll_rate, double pitch_rate, double yaw_rate, double throttle);
  /// World velocity with the heading held at yaw_rad ("headless").
  static Command VelocityHeadless(const Eigen::Vector3d& v_W, double yaw_rad);
  /// World velocity while turning at yaw_rate_radps.
  static Command VelocityYawRate(const Eigen::Vector3d& v_W, double yaw_rate_radps);
  /// World velocity holding the heading of the command start.
  static Command Velocity(const Eigen::Vector3d& v_W);
  /// Move to p_W at most speed_mps fast, holding the heading of the command start.
  static Command MoveTo(const Eigen::Vector3d& p_W, double speed_mps);
  /// Go to world altitude z_m (m), holding the xy of the command start.
  static Command Altitude(double z_m);
  /// Turn to heading yaw_rad (rad, ENU: 0 = east, + = CCW), holding the start position.
  static Command RotateToYaw(double yaw_rad);
  /// Hold the position and heading of the command start.
  static Command Hover();
  /// Climb CascadeParams::takeoff_height_m above the start position.
  static Command Takeoff();
  /// Descend at CascadeParams::land_speed_mps until landed, then motors off.
  static Command Land();
};

/// Throws Error if a field the mode reads is NaN/Inf or out of its range (motor signals
/// and throttle outside [0, 1], negative speed limit). For API boundaries.
void ValidateCommand(const Command& cmd);

/// Gains and limits of the whole cascade (config section [control]).
struct CascadeParams {
  RateControllerParams rate;
  AttitudeControllerParams attitude;
  VelocityControllerParams velocity;
  PositionControllerParams position;
  double takeoff_height_m = 3.0;     // m above the take-off point (AirSim's takeoffAsync: 3 m)
  double takeoff_speed_mps = 2.0;    // m/s, climb speed limit during take-off
  double land_speed_mps = 0.4;       // m/s, descent speed during landing (below physics rest_speed_mps: no bounce)
  double arrive_tolerance_m = 0.1;   // m, position error below which a move/take-off is done
  double arrive_speed_mps = 0.2;     // m/s, speed below which a move/take-off is done
  double yaw_tolerance_rad = 0.035;  // rad (2°), heading error below which rotate-to-yaw is done

  template <class V>
  void Visit(V& v) {
    v.Section("rate", rate);
    v.Section("attitude", attitude);
    v.Section("velocity", velocity);
    v.Section("position", position);
    v("takeoff_height_m", takeoff_height_m);
    v("takeoff_speed_mps", takeoff_speed_mps);
    v("land_speed_mps", land_speed_mps);
    v("arrive_tolerance_m", arrive_tolerance_m);
    v("arrive_speed_mps", arrive_speed_mps);
    v("yaw_tolerance_rad", yaw_tolerance_rad);
  }
  void Validate() const;
};

/// Everything the cascade remembers between calls (one per drone). Zero-initialised is a
/// valid start; ResetCascade restores that.
struct CascadeState {
  RateControllerState rate;
  VelocityControllerState velocity;
  bool has_command = false;      // a command was seen (anchor valid)
  Mode mode = Mode::kHover;      // mode of the previous call
  uint32_t seq = 0;              // seq of the previous call
  Eigen::Vector3d anchor_p_W = Eigen::Vector3d::Zero();  // m, position captured at command start
  double anchor_yaw_rad = 0;     // rad, heading captured at command start
  double yaw_setpoint_rad = 0;   // rad, heading set-point of the last step
  Eigen::Quaterniond q_yaw_setpoint = Eigen::Quaterniond::Identity();  // QuatFromYaw(yaw_setpoint_rad), cached
  uint64_t rejected_commands = 0;  // commands with non-finite fields, replaced by hover
};

/// Clears integrators and anchors (after a reset or a teleport).
void ResetCascade(CascadeState* state);

/// One cascade step of dt seconds: the motor signals that pursue `cmd` from `x`.
/// No allocation, no exceptions.
physics::MotorCommand CascadeStep(const CascadeParams& params, CascadeState* state,
                                  const Command& cmd, const physics::QuadrotorState& x,
                                  const physics::QuadrotorParams& airframe, double dt);

/// Whether `cmd` has finished: take-off / move / altitude within tolerance and slow; land
/// once landed; rotate-to-yaw within yaw_tolerance_rad; continuous modes (motors, attitude,
/// rates, velocity, hover) are never "done" and return false.
bool CommandDone(const CascadeParams& params, const CascadeState& state, const Command& cmd,
                 const physics::QuadrotorState& x);

/// One 50 Hz control tick: physics.substeps_per_tick times { CascadeStep; StepQuadrotor }.
/// `event` (may be null) gets the most severe contact event of the tick. Returns the number
/// of sanitised motor entries (0 unless the cascade produced non-finite signals).
int StepControlledTick(const CascadeParams& params, CascadeState* state, const Command& cmd,
                       const physics::QuadrotorParams& airframe, const physics::Scene& scene,
                       const physics::PhysicsParams& physics, physics::QuadrotorState* x,
                       physics::ContactEvent* event);

}  // namespace counterswarm::control
