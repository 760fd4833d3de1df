// Contacts of one quadrotor with the static scene: ground plane, axis-aligned boxes and
// world bounds (docs/physics.md, "Contact model").
//
// Shape: for contacts the vehicle is a box centred at the CG with body-frame half extents
// (collision_radius_m, collision_radius_m, ground_clearance_m) — wide enough for the rotors,
// flat enough to sit on its legs — that rotates with the attitude (an oriented box). Ground:
// the box's lowest corner, exact. Obstacles (axis-aligned boxes): overlap is tested on the
// three world axes and the three body axes (separating-axis test without the nine edge-edge
// axes, so a near miss across two edges can count as a touch); the push-out is along the
// world axis (box face normal) of least penetration.
//
// Response: a penetrating vehicle is projected out along the contact normal. If it approached
// the surface at speed s = -v·n:
//   s > crash_speed_mps  -> a crash: the normal velocity is removed (plastic), `crashed` set;
//   ground lock          -> (material.ground_lock, upward surface, body z within 0.25 of the
//                           normal, descending faster than sliding; AirSim) rests at once;
//   s > rest_speed_mps   -> a bounce: normal velocity becomes restitution * s;
//   otherwise            -> the normal velocity is removed (contact settles);
// tangential velocity loses at most friction * (change of normal velocity) (Coulomb impulse).
// The crash threshold is ours: AirSim responds to every collision alike and only reports it.
// Resting: on an upward-facing surface (ground, box top) with the normal velocity removed,
// tangential speed below rest_speed_mps and the vertical rotor force below the weight (or
// ground lock), the vehicle becomes `landed`: velocity and rates are zeroed, roll and pitch
// levelled (heading kept), the CG put at surface + ground_clearance_m, and it stays exactly
// there until its thrust exceeds its weight. This is what makes resting free of jitter and
// sinking.
// World bounds: leaving them clamps the position, zeroes the outward velocity, sets
// `crashed` and reports kOutOfBounds.
#pragma once

#include "counterswarm/physics/dynamics.h"
#include "counterswarm/physics/quadrotor.h"
#include "counterswarm/physics/scene.h"

namespace counterswarm::physics {

/// Resolves all contacts of `state` after an integration substep. `lift_W_z_n` is the
/// vertical (world z) component of the rotor force, N, used to decide whether the vehicle
/// settles. Returns the most severe event (kNone if nothing touched).
ContactEvent ResolveContacts(const QuadrotorParams& params, const Scene& scene,
                             const PhysicsParams& physics, double lift_W_z_n,
                             QuadrotorState* state);

/// Whether the vehicle's contact box at p_WB with attitude q_WB overlaps box `b` (touching
/// faces do not count; the test of ResolveContacts).
bool OverlapsBox(const QuadrotorParams& params, const Eigen::Vector3d& p_WB, const Box& b,
                 const Eigen::Quaterniond& q_WB = Eigen::Quaterniond::Identity());

}  // namespace counterswarm::physics
