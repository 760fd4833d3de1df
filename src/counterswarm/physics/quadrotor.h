// Quadrotor model (constant per run) and state (changes every substep), MuJoCo/Drake style:
// many QuadrotorState per QuadrotorParams is how batches and threads work.
//
// Frames (docs/frames.md): world W is ENU, z up, gravity (0, 0, -g); body B is FLU
// (x forward, y left, z up). Quaternions are w-first (Eigen stores x,y,z,w internally but
// constructs w-first). Rotor order is QuadX as in AirSim/PX4:
//   0 front-right (CCW), 1 rear-left (CCW), 2 front-left (CW), 3 rear-right (CW)
// viewed from above; spin direction decides the sign of the reaction torque about z: a
// CCW rotor pushes the body clockwise (-z), so speeding up rotors 2 and 3 yaws left (+z).
// A default-constructed QuadrotorParams has no thrust; get real ones from
// physics/airframe.h (LoadAirframeByName("generic_quad") or GenericQuad()).
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace counterswarm::physics {

inline constexpr int kNumRotors = 4;

/// How the normalised motor signal u in [0, 1] maps to thrust.
enum class ThrustModel {
  kLinear,     // thrust = u * max_thrust (AirSim's model); torque likewise linear
  kQuadratic,  // rotor speed = u * max_rpm; thrust = kf * rpm^2 (physical rotor law)
};

/// Aerodynamic drag layout (docs/physics.md, "Drag").
enum class DragModel {
  kAirSim,      // AirSim's six faces: body box + 4 pi D^2 on z + 4 pi D h on x, y; no angular drag
  kRotorDiscs,  // body box faces + per-hub faces: disc pi D^2 / 4 on z, D h on x, y (angular drag)
};

/// One rotor: position in the body frame, spin direction, thrust and torque limits.
struct Rotor {
  Eigen::Vector3d p_BR = Eigen::Vector3d::Zero();  // m, rotor hub in body frame
  int spin = 1;              // +1: counter-clockwise seen from above (reaction torque -z)
  double max_thrust_n = 0;   // N at u = 1
  double max_torque_nm = 0;  // N·m reaction torque at u = 1
  double max_rpm = 0;        // rev/min at u = 1
};

/// Constant description of one airframe (loaded from data/airframes/*.toml).
struct QuadrotorParams {
  std::string name = "generic_quad";
  double mass_kg = 1.0;
  Eigen::Matrix3d I_B = Eigen::Matrix3d::Identity();  // kg·m², inertia about CG, body frame
  std::array<Rotor, kNumRotors> rotors{};
  ThrustModel thrust_model = ThrustModel::kLinear;
  double motor_tau_s = 0.005;  // s, first-order motor lag time constant
  // Drag (physics/aero.h), AirSim's per-face model (MultiRotorPhysicsBody::createDragVertices,
  // FastPhysicsEngine::getDragWrench): a face with outward normal n at r_B sees the vertex
  // velocity u = v_air_B + w x r_B; if n.u > drag_min_speed_mps it gets the force
  // -n 1/2 rho Cd A (n.u)^2 and the torque r_B x F. drag_area_B holds the areas of the
  // central face pairs (normals +-x, +-y, +-z at the CG axes; no torque); rotor_face_area_*
  // the faces at each rotor hub (DragModel::kRotorDiscs only; they carry the angular drag).
  DragModel drag_model = DragModel::kAirSim;
  double air_density = 1.225;                                 // kg/m³ at sea level (altitude 0)
  Eigen::Vector3d drag_area_B{0.033127, 0.035927, 0.676493};  // m², central faces seen along x, y, z
  double rotor_face_area_xy = 0.0;                            // m², per rotor hub, faces +-x and +-y
  double rotor_face_area_z = 0.0;                             // m², per rotor hub, faces +-z
  double linear_drag_coefficient = 0.325;                     // Cd of every face (AirSim: 1.3 / 4)
  double drag_min_speed_mps = 0.1;                            // m/s, AirSim's kDragMinVelocity
  bool torque_from_command = true;  // reaction torque from the unfiltered command (AirSim), else the lagged motor
  Eigen::Vector3d body_box_B{0.18, 0.11, 0.04};               // m, body box size (x, y, z)
  double collision_radius_m = 0.25;                           // m, bounding sphere for box contacts
  double ground_clearance_m = 0.02;                           // m, CG height above a surface when resting
  double gravity = 9.81;                                      // m/s²
};

/// Everything that changes during a flight. Plain data: copy it to save/restore.
struct QuadrotorState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();   // m, CG position in W
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();   // m/s, CG velocity in W
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // attitude (body -> world)
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero(); // rad/s, body rates in B
  std::array<double, kNumRotors> motor = {0, 0, 0, 0};  // actual normalised motor output
  bool landed = true;     // resting on ground or a box top (no jitter, no sinking)
  bool crashed = false;   // a crash happened (sticky until reset)
  bool invalid = false;   // NaN/Inf was detected; the state was frozen, not propagated
  double time_s = 0.0;    // s, simulated time
};

/// Per-rotor motor command ("PWM"), normalised to [0, 1]; out-of-range values are
/// clamped to [0, 1], NaN/Inf entries are replaced by 0 (motor off) and counted (the
/// return value of StepQuadrotor); neither ever reaches the state.
struct MotorCommand {
  std::array<double, kNumRotors> u = {0, 0, 0, 0};
};

/// A contact or crash event of one substep.
struct ContactEvent {
  /// Ordered by severity: a tick reports the most severe event of its substeps.
  enum class Kind { kNone, kGroundTouch, kBoxTouch, kCrash, kOutOfBounds };
  Kind kind = Kind::kNone;
  double impact_speed_mps = 0.0;  // m/s, speed along the contact normal at impact
  int box_index = -1;             // which box, for kBoxTouch / kCrash on a box (-1: ground)
};

/// Normalised signal -> thrust fraction of max_thrust_n: u (linear) or u^2 (quadratic).
inline double ThrustFraction(ThrustModel model, double u) {
  return model == ThrustModel::kLinear ? u : u * u;
}

/// Motor signal at which the four rotors together carry the weight (level hover), in [0, 1]
/// only when the airframe can hover; 0.587 for the generic quad's linear model at sea
/// level. Thrust scales with the air density ratio rho(h) / rho(0) (physics/aero.h,
/// AirDensityRatio; PhysicsParams::DensityRatioAt gives it for a world height).
double HoverSignal(const QuadrotorParams& params, double density_ratio = 1.0);

/// Sum of max_thrust_n over the rotors divided by the weight (thrust-to-weight ratio).
double ThrustToWeight(const QuadrotorParams& params);

/// Deterministic 64-bit hash of every field of a state (bit patterns of the doubles), for
/// determinism tests and replay divergence checks.
uint64_t StateHash(const QuadrotorState& state);

}  // namespace counterswarm::physics
