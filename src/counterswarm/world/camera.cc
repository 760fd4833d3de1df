#include "counterswarm/world/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "counterswarm/common/check.h"
#include "counterswarm/common/rng.h"
#include "counterswarm/world/png.h"

namespace counterswarm::world {

void CameraConfig::Validate() const {
  ThrowUnless(width >= 1 && width <= 4096, "camera.width must be in [1, 4096] px, got {}", width);
  ThrowUnless(height >= 1 && height <= 4096, "camera.height must be in [1, 4096] px, got {}",
              height);
  ThrowUnless(fov_deg > 0 && fov_deg < 179, "camera.fov_deg must be in (0, 179), got {}",
              fov_deg);
  ThrowUnless(pitch_deg >= -90 && pitch_deg <= 90, "camera.pitch_deg must be in [-90, 90], got {}",
              pitch_deg);
  ThrowUnless(max_range_m > 0, "camera.max_range_m must be > 0, got {}", max_range_m);
}

RayHit CastRay(const physics::Scene& scene, std::span<const RaySphere> spheres,
               const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_t) {
  RayHit best;
  best.t = max_t;
  constexpr double kEps = 1e-9;
  // Ground plane z = ground_z, seen from above only.
  if (scene.has_ground && d.z() < 0 && o.z() > scene.ground_z) {
    const double t = (scene.ground_z - o.z()) / d.z();
    if (t > kEps && t <= best.t) {
      best.t = t;
      best.id = kSegGround;
    }
  }
  // Boxes: slab test; rays starting inside a box hit it at t = 0+ (the camera is buried).
  for (size_t i = 0; i < scene.boxes.size(); ++i) {
    const auto& b = scene.boxes[i];
    double t0 = 0.0, t1 = best.t;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      if (std::abs(d[a]) < 1e-15) {
        if (o[a] < b.min_W[a] || o[a] > b.max_W[a]) miss = true;
        continue;
      }
      const double inv = 1.0 / d[a];
      double ta = (b.min_W[a] - o[a]) * inv;
      double tb = (b.max_W[a] - o[a]) * inv;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) miss = true;
    }
    if (!miss && t0 <= best.t) {
      best.t = std::max(t0, kEps);
      best.id = SegBoxId(static_cast<int>(i));
    }
  }
  // Spheres: smallest positive root of |o + t d - c|^2 = r^2.
  const double dd = d.squaredNorm();
  for (const auto& s : spheres) {
    const Eigen::Vector3d oc = o - s.center_W;
    const double b = oc.dot(d);
    const double c = oc.squaredNorm() - s.radius_m * s.radius_m;
    const double disc = b * b - dd * c;
    if (disc < 0) continue;
    const double sq = std::sqrt(disc);
    double t = (-b - sq) / dd;
    if (t <= kEps) t = (-b + sq) / dd;
    if (t > kEps && t <= best.t) {
      best.t = t;
      best.id = s.id;
    }
  }
  if (!best.hit()) best.t = max_t;
  return best;
}

Eigen::Vector3d PixelRay_C(const CameraConfig& config, int col, int row) {
  const double tan_h = std::tan(0.5 * config.fov_deg * std::numbers::pi / 180.0);
  const double u = 2.0 * (col + 0.5) / config.width - 1.0;
  const double v = 2.0 * (row + 0.5) / config.height - 1.0;
  return {1.0, -u * tan_h, -v * tan_h * config.height / config.width};
}

Eigen::Matrix3d CameraRotation_BC(const CameraConfig& config) {
  const double pitch = config.pitch_deg * std::numbers::pi / 180.0;
  return Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

void RenderCamera(const CameraConfig& config, const physics::Scene& scene,
                  std::span<const RaySphere> spheres, const Eigen::Vector3d& p_WB,
                  const Eigen::Quaterniond& q_WB, CameraImage* out) {
  const size_t n = static_cast<size_t>(config.width) * config.height;
  out->width = config.width;
  out->height = config.height;
  out->depth_m.resize(n);
  out->segmentation.resize(n);
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  const Eigen::Matrix3d R_WC = R_WB * CameraRotation_BC(config);
  const Eigen::Vector3d offset_B(config.offset_m[0], config.offset_m[1], config.offset_m[2]);
  const Eigen::Vector3d origin_W = p_WB + R_WB * offset_B;
  constexpr float kInf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < config.height; ++r) {
    for (int c = 0; c < config.width; ++c) {
      const Eigen::Vector3d d_C = PixelRay_C(config, c, r);
      const Eigen::Vector3d d_W = R_WC * d_C;
      const double norm = d_C.norm();
      // t in units of |d|; the x component of d_C is 1, so t is the planar depth.
      const RayHit hit = CastRay(scene, spheres, origin_W, d_W, config.max_range_m / norm);
      const size_t k = static_cast<size_t>(r) * config.width + c;
      out->depth_m[k] = hit.hit() ? static_cast<float>(hit.t) : kInf;
      out->segmentation[k] = hit.id;
    }
  }
}

void WriteDepthPng(const std::filesystem::path& path, const CameraImage& image) {
  std::vector<uint16_t> mm(image.depth_m.size());
  for (size_t i = 0; i < mm.size(); ++i) {
    const double d = image.depth_m[i];
    mm[i] = std::isfinite(d) ? static_cast<uint16_t>(std::clamp(std::lround(d * 1000.0), 1L, 65535L))
                             : 0;
  }
  WritePng16(path, image.width, image.height, mm);
}

void WriteSegmentationPng(const std::filesystem::path& path, const CameraImage& image) {
  WritePng16(path, image.width, image.height, image.segmentation);
}

void WriteDepthPreviewPng(const std::filesystem::path& path, const CameraImage& image,
                          double max_depth_m) {
  std::vector<uint8_t> px(image.depth_m.size());
  for (size_t i = 0; i < px.size(); ++i) {
    const double d = image.depth_m[i];
    px[i] = std::isfinite(d) && d < max_depth_m
                ? static_cast<uint8_t>(std::lround(255.0 * (1.0 - d / max_depth_m)))
                : 0;
  }
  WritePng8(path, image.width, image.height, 1, px);
}

void WriteSegmentationPreviewPng(const std::filesystem::path& path, const CameraImage& image) {
  std::vector<uint8_t> px(image.segmentation.size() * 3);
  for (size_t i = 0; i < image.segmentation.size(); ++i) {
    const uint16_t id = image.segmentation[i];
    uint8_t rgb[3];
    if (id == kSegSky) {
      rgb[0] = 135, rgb[1] = 206, rgb[2] = 235;  // sky blue
    } else if (id == kSegGround) {
      rgb[0] = 110, rgb[1] = 90, rgb[2] = 60;  // earth
    } else if (id >= kSegDroneBase) {
      rgb[0] = 230, rgb[1] = 30, rgb[2] = 30;  // drones red
    } else {
      uint64_t s = id;  // a stable pseudo-random gray-green per box
      const uint64_t h = SplitMix64(&s);
      rgb[0] = static_cast<uint8_t>(60 + (h & 0x7F));
      rgb[1] = static_cast<uint8_t>(90 + ((h >> 8) & 0x7F));
      rgb[2] = static_cast<uint8_t>(60 + ((h >> 16) & 0x7F));
    }
    px[3 * i] = rgb[0], px[3 * i + 1] = rgb[1], px[3 * i + 2] = rgb[2];
  }
  WritePng8(path, image.width, image.height, 3, px);
}

}  // namespace counterswarm::world
