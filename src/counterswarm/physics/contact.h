// Contacts of one quadrotor with the static scene: ground plane, axis-aligned boxes and
// world bounds (docs/physics.md, "Contact model").
//
// Shape: for contacts the vehicle is an axis-aligned box centred at the CG with half
// extents (collision_radius_m, collision_radius_m, ground_clearance_m) — wide enough for
// the rotors, flat enough to sit on its legs. It does not rotate with the attitude (a
// deliberate, documented simplification that keeps contacts cheap and robust).
//
// Response: a penetrating vehicle is projected out along the normal of least penetration.
// If it approached the surface at speed s = -v·n:
//   s > crash_speed_mps  -> a crash: the normal velocity is removed (plastic), `crashed` set;
//   s > rest_speed_mps   -> a bounce: normal velocity becomes restitution * s;
//   otherwise            -> the normal velocity is removed (contact settles);
// tangential velocity loses at most friction * (change of normal velocity) (Coulomb impulse).
// Resting: on an upward-facing surface (ground, box top) with the normal velocity removed,
// tangential speed below rest_speed_mps and the vertical rotor force below the weight, the
// vehicle becomes `landed`: velocity and rates are zeroed, roll and pitch levelled (heading
// kept), and it stays exactly where it is until its thrust exceeds its weight. This is what
// makes resting free of jitter and sinking.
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

/// Whether the vehicle's contact box overlaps box `b` (touching faces do not count).
bool OverlapsBox(const QuadrotorParams& params, const Eigen::Vector3d& p_WB, const Box& b);

}  // namespace counterswarm::physics
