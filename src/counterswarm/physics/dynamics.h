// Quadrotor rigid-body dynamics: one fixed substep of the 6-DoF model, and a helper that
// runs the substeps of one control tick (docs/physics.md has the equations).
//
// Per substep of length h (default 2 ms; 10 substeps = one 50 Hz control tick):
//   1. sanitise the motor command (NaN/Inf -> 0, clamp to [0, 1]);
//   2. first-order motor lag, integrated exactly: m += (1 - exp(-h / tau)) (u - m);
//   3. forces and torques in B: rotor thrusts along +z_B, rotor moments p_BR x T, reaction
//      torques -spin * Q about z_B (from the unfiltered command, as AirSim), both scaled by
//      the air density ratio at the current altitude; per-face drag on the air-relative
//      velocity (wind) as AirSim computes it (physics/aero.h);
//   4. integrate: semi-implicit Euler (default; velocity first, position with the mean of
//      old and new velocity, which is exact under constant force) or classical RK4;
//      attitude by the exact exponential map of the body rates, renormalised;
//   5. contacts (physics/contact.h): oriented body box vs ground plane, boxes, world bounds;
//   6. NaN/Inf guard: a non-finite result restores the state of step start and sets
//      `invalid`; an invalid state is never stepped again (it stays frozen until reset).
// No allocation, no exceptions: safe for batched hot loops.
#pragma once

#include <cmath>
#include <string>

#include "counterswarm/common/check.h"
#include "counterswarm/math/eigen_config.h"
#include "counterswarm/physics/aero.h"
#include "counterswarm/physics/quadrotor.h"
#include "counterswarm/physics/scene.h"

namespace counterswarm::physics {

/// Time integrator of the rigid-body state.
enum class Integrator {
  kSemiImplicitEuler,  // fast default; exact for constant forces, 1st order otherwise
  kRk4,                // classical 4th-order Runge-Kutta on (p, v, q, w); ~4x the cost
};

/// Config name of an integrator ("semi_implicit_euler", "rk4").
const char* IntegratorName(Integrator integrator);
/// Parses a config name; throws Error naming the accepted values.
Integrator ParseIntegrator(const std::string& name);

/// Physics settings of a run (config section [physics] of the world settings).
struct PhysicsParams {
  double substep_s = 0.002;     // s, fixed physics substep (2 ms = 500 Hz, near AirSim's 3 ms)
  int substeps_per_tick = 10;   // substeps per control tick: 10 x 2 ms = 50 Hz control
  Integrator integrator = Integrator::kSemiImplicitEuler;
  bool drag = true;             // per-face drag (force and torque) on/off
  bool air_density_altitude = true;  // scale thrust, torque and drag density with altitude (AirSim)
  double origin_altitude_m = 0.0;    // m, altitude above sea level of world z = 0 (AirSim's default OriginGeopoint: 122)
  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();  // m/s, constant wind in W (ENU)
  double crash_speed_mps = 3.0; // m/s, impact speed along the normal above which a contact is a crash
  double rest_speed_mps = 0.5;  // m/s, normal speed below which a contact does not bounce but settles
  double max_speed_mps = 200.0; // m/s, |v| beyond this is treated as a numerical blow-up (invalid)
  double max_rate_radps = 200.0; // rad/s, |w| beyond this is treated as invalid

  /// One control tick, s (substep_s * substeps_per_tick).
  double tick_s() const { return substep_s * substeps_per_tick; }
  /// rho(h) / rho(0) at world height z_W (1 with air_density_altitude off).
  double DensityRatioAt(double z_W) const {
    return air_density_altitude ? AirDensityRatio(origin_altitude_m + z_W) : 1.0;
  }

  template <class V>
  void Visit(V& v) {
    v("substep_s", substep_s);
    v("substeps_per_tick", substeps_per_tick);
    std::string integrator_name = IntegratorName(integrator);
    v("integrator", integrator_name);
    integrator = ParseIntegrator(integrator_name);
    v("drag", drag);
    v("air_density_altitude", air_density_altitude);
    v("origin_altitude_m", origin_altitude_m);
    math::VisitVector3(v, "wind_mps", wind_W);
    v("crash_speed_mps", crash_speed_mps);
    v("rest_speed_mps", rest_speed_mps);
    v("max_speed_mps", max_speed_mps);
    v("max_rate_radps", max_rate_radps);
  }
  /// Throws Error naming the key when a value is out of range.
  void Validate() const;
};

/// Advances `state` by one substep (params.substep_s) under motor command `cmd`.
/// `event` (may be null) receives the contact/crash event of this substep (kNone if none).
/// Returns how many motor entries were non-finite and replaced by 0 (0 normally).
/// A state already `invalid` is left untouched (returns 0, event kNone).
int StepQuadrotor(const QuadrotorParams& params, const Scene& scene, const PhysicsParams& physics,
                  const MotorCommand& cmd, QuadrotorState* state, ContactEvent* event);

/// Runs physics.substeps_per_tick substeps with the same motor command (open-loop tick).
/// `event` receives the most severe event of the tick (largest impact speed on ties).
/// Returns the total number of sanitised motor entries.
int StepQuadrotorTick(const QuadrotorParams& params, const Scene& scene,
                      const PhysicsParams& physics, const MotorCommand& cmd,
                      QuadrotorState* state, ContactEvent* event);

/// Merges event `e` into the tick summary `into` (most severe kind wins; larger impact on ties).
void MergeEvent(const ContactEvent& e, ContactEvent* into);

/// A state at rest on the ground of `scene` at (x, y), heading `yaw_rad`, motors off.
QuadrotorState RestingState(const QuadrotorParams& params, const Scene& scene, double x,
                            double y, double yaw_rad);

/// A hovering state (airborne, motors at the hover signal) at p_W with heading `yaw_rad`;
/// pass physics.DensityRatioAt(p_W.z()) as `density_ratio` for the exact hover signal there.
QuadrotorState HoveringState(const QuadrotorParams& params, const Eigen::Vector3d& p_W,
                             double yaw_rad, double density_ratio = 1.0);

}  // namespace counterswarm::physics
