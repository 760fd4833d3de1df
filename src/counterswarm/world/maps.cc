#include "counterswarm/world/maps.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "counterswarm/common/check.h"
#include "counterswarm/common/rng.h"

namespace counterswarm::world {

void BoxSettings::Validate() const {
  for (int a = 0; a < 3; ++a) {
    ThrowUnless(std::isfinite(min_m[a]) && std::isfinite(max_m[a]) && std::abs(min_m[a]) <= 1e5 &&
                    std::abs(max_m[a]) <= 1e5,
                "min_m and max_m entries must be finite and within ±100000 m, got [{}, {}, {}] "
                "and [{}, {}, {}]",
                min_m[0], min_m[1], min_m[2], max_m[0], max_m[1], max_m[2]);
    ThrowUnless(min_m[a] < max_m[a],
                "min_m must be below max_m on every axis (a box with volume), axis {}: {} >= {}",
                a, min_m[a], max_m[a]);
  }
}

void MapConfig::Validate() const {
  ThrowUnless(name == "empty" || name == "blocks",
              "map.name must be \"empty\" or \"blocks\", got \"{}\"", name);
  ThrowUnless(num_blocks >= 0 && num_blocks <= 10000,
              "map.num_blocks must be in [0, 10000], got {}", num_blocks);
  ThrowUnless(field_half_extent_m > 0, "map.field_half_extent_m must be > 0, got {}",
              field_half_extent_m);
  ThrowUnless(clear_radius_m >= 0, "map.clear_radius_m must be >= 0, got {}", clear_radius_m);
  ThrowUnless(block_size_m[0] > 0 && block_size_m[1] >= block_size_m[0],
              "map.block_size_m must be [min, max] with 0 < min <= max, got [{}, {}]",
              block_size_m[0], block_size_m[1]);
  ThrowUnless(block_height_m[0] > 0 && block_height_m[1] >= block_height_m[0],
              "map.block_height_m must be [min, max] with 0 < min <= max, got [{}, {}]",
              block_height_m[0], block_height_m[1]);
  ThrowUnless(min_gap_m >= 0, "map.min_gap_m must be >= 0, got {}", min_gap_m);
  for (int i = 0; i < 3; ++i) {
    ThrowUnless(bounds_min_m[i] <= bounds_max_m[i],
                "map.bounds_min_m must be <= map.bounds_max_m per axis, axis {}: {} > {}", i,
                bounds_min_m[i], bounds_max_m[i]);
  }
  ThrowUnless(restitution >= 0 && restitution <= 1, "map.restitution must be in [0, 1], got {}",
              restitution);
  ThrowUnless(friction >= 0, "map.friction must be >= 0, got {}", friction);
  ThrowUnless(contact_preset == "custom" || contact_preset == "airsim",
              "map.contact_preset must be 'custom' or 'airsim', got '{}'", contact_preset);
  ThrowUnless(boxes.size() <= 100000, "map.boxes holds at most 100000 boxes, got {}",
              boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    try {
      boxes[i].Validate();
    } catch (const Error& e) {
      throw Error(fmt::format("map.boxes[{}]: {}", i, e.what()));
    }
  }
}

double HorizontalDistanceToBox(const physics::Box& box, double x, double y) {
  const double dx = std::max({box.min_W.x() - x, 0.0, x - box.max_W.x()});
  const double dy = std::max({box.min_W.y() - y, 0.0, y - box.max_W.y()});
  return std::hypot(dx, dy);
}

namespace {

// True if the footprints of a and b, each grown by gap/2, overlap.
bool FootprintsTooClose(const physics::Box& a, const physics::Box& b, double gap) {
  return a.min_W.x() < b.max_W.x() + gap && b.min_W.x() < a.max_W.x() + gap &&
         a.min_W.y() < b.max_W.y() + gap && b.min_W.y() < a.max_W.y() + gap;
}

}  // namespace

physics::Scene BuildMap(const MapConfig& config) {
  config.Validate();
  physics::Scene scene;
  scene.ground_z = config.ground_z_m;
  scene.has_ground = true;
  scene.bounds_min_W = {config.bounds_min_m[0], config.bounds_min_m[1], config.bounds_min_m[2]};
  scene.bounds_max_W = {config.bounds_max_m[0], config.bounds_max_m[1], config.bounds_max_m[2]};
  scene.material.restitution = config.restitution;
  scene.material.friction = config.friction;
  scene.material.ground_lock = config.ground_lock;
  if (config.contact_preset == "airsim") scene.material = physics::ContactMaterial::AirSim();
  for (const BoxSettings& b : config.boxes) {
    physics::Box box;
    box.min_W = {b.min_m[0], b.min_m[1], b.min_m[2]};
    box.max_W = {b.max_m[0], b.max_m[1], b.max_m[2]};
    scene.boxes.push_back(box);
  }
  if (config.name == "empty") return scene;
  const size_t num_custom = scene.boxes.size();

  // blocks: rejection sampling in a fixed order; each draw uses a fixed number of numbers so
  // the field depends only on the seed and the config.
  Rng rng(config.seed, /*stream=*/0xB10C);
  const double half = config.field_half_extent_m;
  const int max_tries = 200 * std::max(1, config.num_blocks);
  int tries = 0;
  scene.boxes.reserve(num_custom + config.num_blocks);
  while (static_cast<int>(scene.boxes.size() - num_custom) < config.num_blocks) {
    ThrowUnless(tries++ < max_tries,
                "map: could only place {} of {} blocks in the field (field_half_extent_m {}, "
                "clear_radius_m {}, min_gap_m {}); lower num_blocks or enlarge the field",
                scene.boxes.size() - num_custom, config.num_blocks, half, config.clear_radius_m,
                config.min_gap_m);
    const double sx = rng.Uniform(config.block_size_m[0], config.block_size_m[1]);
    const double sy = rng.Uniform(config.block_size_m[0], config.block_size_m[1]);
    const double h = rng.Uniform(config.block_height_m[0], config.block_height_m[1]);
    const double cx = rng.Uniform(-half + 0.5 * sx, half - 0.5 * sx);
    const double cy = rng.Uniform(-half + 0.5 * sy, half - 0.5 * sy);
    if (half < 0.5 * sx || half < 0.5 * sy) continue;  // block larger than the field
    physics::Box box;
    box.min_W = {cx - 0.5 * sx, cy - 0.5 * sy, config.ground_z_m};
    box.max_W = {cx + 0.5 * sx, cy + 0.5 * sy, config.ground_z_m + h};
    if (HorizontalDistanceToBox(box, 0.0, 0.0) < config.clear_radius_m) continue;
    bool clash = false;
    for (const auto& other : scene.boxes) {
      if (FootprintsTooClose(box, other, config.min_gap_m)) {
        clash = true;
        break;
      }
    }
    if (!clash) scene.boxes.push_back(box);
  }
  return scene;
}

}  // namespace counterswarm::world
