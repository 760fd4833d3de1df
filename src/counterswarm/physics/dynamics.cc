#include "counterswarm/physics/dynamics.h"

#include <cmath>

#include "counterswarm/math/rotations.h"
#include "counterswarm/physics/aero.h"
#include "counterswarm/physics/contact.h"
#include "counterswarm/physics/motor.h"

namespace counterswarm::physics {

const char* IntegratorName(Integrator integrator) {
  switch (integrator) {
    case Integrator::kSemiImplicitEuler: return "semi_implicit_euler";
    case Integrator::kRk4: return "rk4";
  }
  return "?";
}

Integrator ParseIntegrator(const std::string& name) {
  if (name == "semi_implicit_euler") return Integrator::kSemiImplicitEuler;
  if (name == "rk4") return Integrator::kRk4;
  throw Error(fmt::format("physics.integrator must be 'semi_implicit_euler' or 'rk4', got '{}'", name));
}

namespace {
constexpr double kMaxWindMps = 50.0;  // m/s, per component (docs/physics.md)
}  // namespace

void PhysicsParams::Validate() const {
  ThrowUnless(std::isfinite(substep_s) && substep_s > 0 && substep_s <= 0.05,
              "physics.substep_s must be in (0, 0.05] s, got {}", substep_s);
  ThrowUnless(substeps_per_tick >= 1 && substeps_per_tick <= 10000,
              "physics.substeps_per_tick must be in [1, 10000], got {}", substeps_per_tick);
  // A quadrotor cannot fly in more than a gale; 1e6 m/s would move it 100 m per tick.
  ThrowUnless(wind_W.allFinite() && (wind_W.array().abs() <= kMaxWindMps).all(),
              "physics.wind_mps entries must be within ±{} m/s, got [{}, {}, {}]", kMaxWindMps,
              wind_W.x(), wind_W.y(), wind_W.z());
  ThrowUnless(std::isfinite(origin_altitude_m) && origin_altitude_m >= -1000 && origin_altitude_m <= 10000,
              "physics.origin_altitude_m must be in [-1000, 10000] m, got {}", origin_altitude_m);
  ThrowUnless(std::isfinite(crash_speed_mps) && crash_speed_mps > 0,
              "physics.crash_speed_mps must be > 0 m/s, got {}", crash_speed_mps);
  ThrowUnless(std::isfinite(rest_speed_mps) && rest_speed_mps >= 0 && rest_speed_mps < crash_speed_mps,
              "physics.rest_speed_mps must be in [0, crash_speed_mps), got {}", rest_speed_mps);
  ThrowUnless(max_speed_mps > 0 && max_rate_radps > 0,
              "physics.max_speed_mps and max_rate_radps must be > 0, got {} and {}", max_speed_mps,
              max_rate_radps);
}

void MergeEvent(const ContactEvent& e, ContactEvent* into) {
  if (e.kind > into->kind ||
      (e.kind == into->kind && e.impact_speed_mps > into->impact_speed_mps)) {
    *into = e;
  }
}

namespace {

struct Derivative {
  Eigen::Vector3d dp, dv, dw;
  Eigen::Vector4d dq;  // coefficients (x, y, z, w) as Eigen stores them
};

// Net force (N, world) and torque (N·m, body) on the rigid body for the sea-level rotor
// wrench (F_rotor_B, tau_rotor_B) at state (v, q, w). Rotor forces and drag are both
// proportional to the air density, so the sum at sea level is scaled by density_ratio once
// (the ratio's latency then overlaps the drag).
inline void Wrench(const QuadrotorParams& params, const PhysicsParams& physics, double density_ratio,
                   const Eigen::Vector3d& F_rotor_B, const Eigen::Vector3d& tau_rotor_B,
                   const Eigen::Vector3d& v_W, const Eigen::Quaterniond& q,
                   const Eigen::Vector3d& w_B, Eigen::Vector3d* F_W, Eigen::Vector3d* tau_B) {
  Eigen::Vector3d F_B = F_rotor_B;
  *tau_B = tau_rotor_B;
  if (physics.drag) {
    const Eigen::Vector3d v_air_B = q.conjugate() * (v_W - physics.wind_W);
    Eigen::Vector3d Fd, taud;
    DragWrench(params, params.air_density, v_air_B, w_B, &Fd, &taud);
    F_B += Fd;
    *tau_B += taud;
  }
  *tau_B *= density_ratio;
  *F_W = q * (density_ratio * F_B);
  F_W->z() -= params.mass_kg * params.gravity;
}

Derivative Deriv(const QuadrotorParams& params, const PhysicsParams& physics, double density_ratio,
                 const Eigen::Matrix3d& I_inv, const Eigen::Vector3d& F_rotor_B,
                 const Eigen::Vector3d& tau_rotor_B, const Eigen::Vector3d& v,
                 const Eigen::Quaterniond& q, const Eigen::Vector3d& w) {
  Eigen::Vector3d F_W, tau_B;
  Wrench(params, physics, density_ratio, F_rotor_B, tau_rotor_B, v, q, w, &F_W, &tau_B);
  Derivative d;
  d.dp = v;
  d.dv = F_W / params.mass_kg;
  d.dw = I_inv * (tau_B - w.cross(params.I_B * w));
  const Eigen::Quaterniond qw(0.0, w.x(), w.y(), w.z());
  d.dq = 0.5 * (q * qw).coeffs();
  return d;
}

void IntegrateRk4(const QuadrotorParams& params, const PhysicsParams& physics, double density_ratio,
                  const Eigen::Matrix3d& I_inv, const Eigen::Vector3d& F_rotor_B,
                  const Eigen::Vector3d& tau_rotor_B, double h, QuadrotorState* s) {
  const Eigen::Vector3d p0 = s->p_WB, v0 = s->v_WB, w0 = s->w_WB_B;
  const Eigen::Vector4d q0 = s->q_WB.coeffs();
  auto at = [&](const Derivative& d, double c, Eigen::Vector3d* v, Eigen::Quaterniond* q,
                Eigen::Vector3d* w) {
    *v = v0 + c * d.dv;
    q->coeffs() = q0 + c * d.dq;
    q->normalize();
    *w = w0 + c * d.dw;
  };
  Eigen::Vector3d v, w;
  Eigen::Quaterniond q;
  const Derivative k1 = Deriv(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, v0, s->q_WB, w0);
  at(k1, 0.5 * h, &v, &q, &w);
  const Derivative k2 = Deriv(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, v, q, w);
  at(k2, 0.5 * h, &v, &q, &w);
  const Derivative k3 = Deriv(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, v, q, w);
  at(k3, h, &v, &q, &w);
  const Derivative k4 = Deriv(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, v, q, w);
  const double c = h / 6.0;
  s->p_WB = p0 + c * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
  s->v_WB = v0 + c * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  s->w_WB_B = w0 + c * (k1.dw + 2 * k2.dw + 2 * k3.dw + k4.dw);
  s->q_WB.coeffs() = q0 + c * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
  s->q_WB.normalize();
}

// Semi-implicit Euler: v first, p with the mean of old and new v (exact for constant
// force). Rotation is momentum-conserving: the body angular momentum after the torque
// impulse, L_B = I w + tau h, is carried over the substep as a fixed world vector. The
// attitude advances by the exponential map dq of the midpoint rate w_mid (the rate of L
// seen from the frame rotated by half a step), and the new rate is w_new = I^-1 dq^-1 L_B.
// A torque-free body so keeps its world angular momentum exactly and its energy to second
// order in h; no libm call on the common path.
void IntegrateEuler(const QuadrotorParams& params, const PhysicsParams& physics, double density_ratio,
                    const Eigen::Matrix3d& I_inv, const Eigen::Vector3d& F_rotor_B,
                    const Eigen::Vector3d& tau_rotor_B, double h, QuadrotorState* s) {
  const Eigen::Matrix3d R = s->q_WB.toRotationMatrix();
  Eigen::Vector3d F_B = F_rotor_B;
  Eigen::Vector3d tau_B = tau_rotor_B;
  if (physics.drag) {
    const Eigen::Vector3d v_air_B = R.transpose() * (s->v_WB - physics.wind_W);
    Eigen::Vector3d Fd, taud;
    DragWrench(params, params.air_density, v_air_B, s->w_WB_B, &Fd, &taud);
    F_B += Fd;
    tau_B += taud;
  }
  // Sea-level rotor + drag forces, scaled by the density ratio once (see Wrench).
  Eigen::Vector3d a_W = (R * F_B) * (density_ratio / params.mass_kg);
  a_W.z() -= params.gravity;
  const Eigen::Vector3d v_new = s->v_WB + h * a_W;
  s->p_WB += 0.5 * h * (s->v_WB + v_new);
  s->v_WB = v_new;

  const Eigen::Vector3d L_B = params.I_B * s->w_WB_B + (h * density_ratio) * tau_B;
  // L seen from the frame rotated by theta = w_start h / 2 (second-order rotation).
  const Eigen::Vector3d theta = (0.5 * h) * (I_inv * L_B);
  const Eigen::Vector3d txL = theta.cross(L_B);
  const Eigen::Vector3d L_half = L_B - txL + 0.5 * theta.cross(txL);
  const Eigen::Vector3d w_mid = I_inv * L_half;
  const Eigen::Quaterniond q_new = math::IntegrateBodyRates(s->q_WB, w_mid, h);
  // dq = q^-1 q_new; w_new = I^-1 (dq^-1 L_B) = I^-1 R_new^T R L_B.
  s->w_WB_B = I_inv * (q_new.toRotationMatrix().transpose() * (R * L_B));
  s->q_WB = q_new;
}

// Inverse inertia: three divisions for the usual diagonal tensor.
inline Eigen::Matrix3d InverseInertia(const Eigen::Matrix3d& I) {
  if (I(0, 1) == 0 && I(0, 2) == 0 && I(1, 2) == 0 && I(1, 0) == 0 && I(2, 0) == 0 && I(2, 1) == 0) {
    return I.diagonal().cwiseInverse().asDiagonal();
  }
  return I.inverse();
}

inline bool Healthy(const QuadrotorState& s, const PhysicsParams& physics) {
  const double sum = s.p_WB.sum() + s.v_WB.sum() + s.w_WB_B.sum() + s.q_WB.coeffs().sum();
  return std::isfinite(sum) && s.v_WB.squaredNorm() < physics.max_speed_mps * physics.max_speed_mps &&
         s.w_WB_B.squaredNorm() < physics.max_rate_radps * physics.max_rate_radps;
}

}  // namespace

int StepQuadrotor(const QuadrotorParams& params, const Scene& scene, const PhysicsParams& physics,
                  const MotorCommand& cmd_in, QuadrotorState* state, ContactEvent* event) {
  if (event) *event = ContactEvent{};
  if (state->invalid) return 0;
  MotorCommand cmd = cmd_in;
  const int bad = SanitizeMotorCommand(&cmd);
  const double h = physics.substep_s;
  const QuadrotorState saved = *state;

  // The lag factor depends only on (tau, h): remember the last pair per thread, so the
  // exp() runs once per airframe/substep change instead of every substep (same bits).
  thread_local double lag_tau = -1.0, lag_h = -1.0, lag_alpha = 1.0;
  if (params.motor_tau_s != lag_tau || h != lag_h) {
    lag_tau = params.motor_tau_s;
    lag_h = h;
    lag_alpha = MotorLagAlpha(lag_tau, lag_h);
  }
  UpdateMotors(cmd, lag_alpha, state);
  const double density_ratio = physics.DensityRatioAt(state->p_WB.z());
  Eigen::Vector3d F_rotor_B, tau_rotor_B;
  RotorWrench(params, state->motor, cmd.u, 1.0, &F_rotor_B, &tau_rotor_B);  // sea level; scaled below
  const Eigen::Quaterniond& q = state->q_WB;
  const double lift_W_z = density_ratio * F_rotor_B.z() * (1.0 - 2.0 * (q.x() * q.x() + q.y() * q.y()));

  // A landed vehicle stays exactly put until its rotors lift more than its weight.
  if (state->landed) {
    if (lift_W_z <= params.mass_kg * params.gravity) {
      state->v_WB.setZero();
      state->w_WB_B.setZero();
      state->time_s += h;
      return bad;
    }
    state->landed = false;
  }

  const Eigen::Matrix3d I_inv = InverseInertia(params.I_B);
  if (physics.integrator == Integrator::kRk4) {
    IntegrateRk4(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, h, state);
  } else {
    IntegrateEuler(params, physics, density_ratio, I_inv, F_rotor_B, tau_rotor_B, h, state);
  }
  const ContactEvent e = ResolveContacts(params, scene, physics, lift_W_z, state);

  if (!Healthy(*state, physics)) {
    *state = saved;  // freeze at the last good state
    state->invalid = true;
    return bad;
  }
  state->time_s += h;
  if (event) *event = e;
  return bad;
}

int StepQuadrotorTick(const QuadrotorParams& params, const Scene& scene,
                      const PhysicsParams& physics, const MotorCommand& cmd,
                      QuadrotorState* state, ContactEvent* event) {
  ContactEvent tick;
  int bad = 0;
  for (int k = 0; k < physics.substeps_per_tick; ++k) {
    ContactEvent e;
    bad += StepQuadrotor(params, scene, physics, cmd, state, &e);
    MergeEvent(e, &tick);
  }
  if (event) *event = tick;
  return bad;
}

QuadrotorState RestingState(const QuadrotorParams& params, const Scene& scene, double x,
                            double y, double yaw_rad) {
  QuadrotorState s;
  s.p_WB = Eigen::Vector3d(x, y, (scene.has_ground ? scene.ground_z : 0.0) + params.ground_clearance_m);
  s.q_WB = math::QuatFromYaw(yaw_rad);
  s.landed = true;
  return s;
}

QuadrotorState HoveringState(const QuadrotorParams& params, const Eigen::Vector3d& p_W,
                             double yaw_rad, double density_ratio) {
  QuadrotorState s;
  s.p_WB = p_W;
  s.q_WB = math::QuatFromYaw(yaw_rad);
  s.landed = false;
  const double u = HoverSignal(params, density_ratio);
  s.motor = {u, u, u, u};
  return s;
}

}  // namespace counterswarm::physics
