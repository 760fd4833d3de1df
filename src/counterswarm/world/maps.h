// Maps: named recipes that turn a few config numbers into a physics::Scene.
//
//   empty   flat ground at ground_z_m, world bounds, no obstacles.
//   blocks  the empty map plus a seeded field of axis-aligned boxes standing on the ground
//           inside the square |x|, |y| <= field_half_extent_m. No box comes closer than
//           clear_radius_m (horizontal distance from the origin to the box) so the spawn
//           area around the origin stays free, and boxes keep min_gap_m between each other
//           so there are corridors to fly through. Same seed -> the same boxes, bit for bit
//           (counterswarm::Rng, rejection sampling in a fixed order).
//
// Either map also takes a list of custom boxes ([[map.boxes]], each min_m/max_m corners):
// the scene lists them first (box indices 0..k-1, so their indices and segmentation ids do
// not depend on the generator), and generated blocks keep min_gap_m from them too. The
// camera, contacts and replays see them like any other box.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "counterswarm/physics/scene.h"

namespace counterswarm::world {

/// One custom box of a scene ([[map.boxes]]): axis-aligned, by its corners.
struct BoxSettings {
  std::array<double, 3> min_m = {0.0, 0.0, 0.0};  // m, min corner (ENU)
  std::array<double, 3> max_m = {1.0, 1.0, 1.0};  // m, max corner; > min_m on every axis

  template <class V>
  void Visit(V& v) {
    v("min_m", min_m);
    v("max_m", max_m);
  }
  void Validate() const;
};

/// Which map to build and its knobs ([map] in the settings file).
struct MapConfig {
  std::string name = "blocks";  // "empty" or "blocks"
  uint64_t seed = 1;            // seed of the block field (blocks map only)
  int num_blocks = 24;          // boxes to place; 24 gives a field that is busy but passable
  double field_half_extent_m = 45.0;  // m, boxes lie inside |x|,|y| <= this
  double clear_radius_m = 20.0;       // m, no box closer to the origin (spawn area; holds
                                      // the default square mission of up to 4 drones)
  std::array<double, 2> block_size_m = {2.0, 6.0};     // m, [min, max] side length (x and y)
  std::array<double, 2> block_height_m = {4.0, 14.0};  // m, [min, max] height above ground
  double min_gap_m = 2.0;       // m, free space between any two boxes
  double ground_z_m = 0.0;      // m, ground plane height
  std::array<double, 3> bounds_min_m = {-100.0, -100.0, -5.0};  // m, world bounds (crash
  std::array<double, 3> bounds_max_m = {100.0, 100.0, 80.0};    // when left); min==max: off
  double restitution = 0.2;     // ground/box normal restitution (0 plastic .. 1 elastic)
  double friction = 0.6;        // Coulomb friction coefficient of ground and boxes
  bool ground_lock = false;     // AirSim's ground lock: landing straight on rests at once
  std::string contact_preset = "custom";  // "custom" (the three keys above) or "airsim":
                                          // restitution 0.55, friction 0.5, ground lock on
  std::vector<BoxSettings> boxes;         // custom boxes, added to either map

  template <class V>
  void Visit(V& v) {
    v("name", name);
    v("seed", seed);
    v("num_blocks", num_blocks);
    v("field_half_extent_m", field_half_extent_m);
    v("clear_radius_m", clear_radius_m);
    v("block_size_m", block_size_m);
    v("block_height_m", block_height_m);
    v("min_gap_m", min_gap_m);
    v("ground_z_m", ground_z_m);
    v("bounds_min_m", bounds_min_m);
    v("bounds_max_m", bounds_max_m);
    v("restitution", restitution);
    v("friction", friction);
    v("ground_lock", ground_lock);
    v("contact_preset", contact_preset);
    v.List("boxes", boxes);
  }
  /// Throws Error naming the key for unknown map names or inconsistent ranges.
  void Validate() const;
};

/// Builds the scene of `config` (validated first). Throws Error when the blocks cannot be
/// placed (field too small for num_blocks with the requested gaps).
physics::Scene BuildMap(const MapConfig& config);

/// Horizontal (xy) distance from point (x, y) to the footprint of `box` (0 inside).
double HorizontalDistanceToBox(const physics::Box& box, double x, double y);

}  // namespace counterswarm::world
