// On-board camera: depth and segmentation images ray-cast against the scene (ground plane,
// boxes) and other drones (spheres of their collision radius).
//
// Geometry. The camera frame C is FLU like the body: x is the optical axis, y left, z up.
// It sits at offset_m in the body frame and is pitched by pitch_deg about body y; positive
// pitch looks DOWN (a rotation about +y turns +x towards -z). fov_deg is the horizontal
// field of view; pixels are square, so tan(vfov/2) = tan(hfov/2) * height / width. Pixel
// (col, row) = (0, 0) is the top-left; its ray goes through the pixel centre:
//   d_C = (1, -u * tan(hfov/2), -v * tan(hfov/2) * height / width),
//   u = 2 (col + 0.5) / width - 1 (right positive), v = 2 (row + 0.5) / height - 1 (down).
//
// Depth is PLANAR depth (AirSim's DepthPlanar): the distance of the hit point along the
// optical axis, in metres; +inf where nothing is hit within max_range_m (range along the
// ray, not planar). Segmentation ids (uint16): kSegSky 0, kSegGround 1, box i -> 2 + i,
// drone j -> kSegDroneBase + j (32768 + j), so boxes and drones never share an id.
//
// PNG files (WriteDepthPng / WriteSegmentationPng): depth as 16-bit grayscale in millimetres
// (0 = no hit, saturates at 65535 mm = 65.535 m); segmentation as 16-bit grayscale holding
// the exact id; plus 8-bit previews for the eye (depth: near bright, far/sky black;
// segmentation: a fixed colour per id).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "counterswarm/physics/scene.h"

namespace counterswarm::world {

inline constexpr uint16_t kSegSky = 0;
inline constexpr uint16_t kSegGround = 1;
inline constexpr uint16_t kSegBoxBase = 2;
inline constexpr uint16_t kSegDroneBase = 32768;

/// Segmentation id of box `i` (clamped below kSegDroneBase).
inline uint16_t SegBoxId(int i) {
  return static_cast<uint16_t>(i + kSegBoxBase < kSegDroneBase ? i + kSegBoxBase
                                                               : kSegDroneBase - 1);
}
/// Segmentation id of drone `j`.
inline uint16_t SegDroneId(int j) {
  return static_cast<uint16_t>(kSegDroneBase + (j < 32767 ? j : 32767));
}

/// Camera intrinsics and mounting ([vehicles.camera] in the settings file).
struct CameraConfig {
  bool enabled = false;     // render snapshots for this vehicle (fly --camera turns it on)
  int width = 128;          // px
  int height = 96;          // px
  double fov_deg = 90.0;    // deg, horizontal field of view (AirSim's default)
  std::array<double, 3> offset_m = {0.10, 0.0, 0.0};  // m, camera position in body frame
  double pitch_deg = 0.0;   // deg, positive tilts the camera down
  double max_range_m = 100.0;  // m, rays longer than this see "sky"

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled);
    v("width", width);
    v("height", height);
    v("fov_deg", fov_deg);
    v("offset_m", offset_m);
    v("pitch_deg", pitch_deg);
    v("max_range_m", max_range_m);
  }
  void Validate() const;
};

/// A sphere the camera can see (another drone).
struct RaySphere {
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  // m
  double radius_m = 0.0;                               // m
  uint16_t id = kSegDroneBase;                         // segmentation id
};

/// The nearest hit along a ray.
struct RayHit {
  double t = 0.0;        // ray parameter: hit = origin + t * dir (t in metres if |dir| = 1)
  uint16_t id = kSegSky; // segmentation id; kSegSky when nothing was hit
  bool hit() const { return id != kSegSky; }
};

/// Casts origin + t dir, t in (0, max_t], against ground, boxes and spheres; nearest wins.
/// `dir` need not be normalised (t is then in units of |dir|).
RayHit CastRay(const physics::Scene& scene, std::span<const RaySphere> spheres,
               const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double max_t);

/// Depth (planar, m; +inf = no hit) and segmentation of one snapshot, row-major.
struct CameraImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;          // (height x width)
  std::vector<uint16_t> segmentation;  // (height x width)
  float depth(int col, int row) const { return depth_m[static_cast<size_t>(row) * width + col]; }
  uint16_t seg(int col, int row) const {
    return segmentation[static_cast<size_t>(row) * width + col];
  }
};

/// Unnormalised ray of pixel (col, row) in the camera frame (x component 1).
Eigen::Vector3d PixelRay_C(const CameraConfig& config, int col, int row);

/// Rotation camera -> body for the mounting of `config`.
Eigen::Matrix3d CameraRotation_BC(const CameraConfig& config);

/// Renders a snapshot from a body at (p_WB, q_WB). `out` is resized when needed (allocates
/// only on the first call for a given resolution).
void RenderCamera(const CameraConfig& config, const physics::Scene& scene,
                  std::span<const RaySphere> spheres, const Eigen::Vector3d& p_WB,
                  const Eigen::Quaterniond& q_WB, CameraImage* out);

/// 16-bit depth PNG in millimetres (0 = no hit, saturating at 65535).
void WriteDepthPng(const std::filesystem::path& path, const CameraImage& image);
/// 16-bit segmentation PNG with the exact ids.
void WriteSegmentationPng(const std::filesystem::path& path, const CameraImage& image);
/// 8-bit previews: depth gray (near bright, 0 at >= max_depth_m or no hit) and RGB ids.
void WriteDepthPreviewPng(const std::filesystem::path& path, const CameraImage& image,
                          double max_depth_m);
void WriteSegmentationPreviewPng(const std::filesystem::path& path, const CameraImage& image);

}  // namespace counterswarm::world
