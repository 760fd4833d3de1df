#include "counterswarm/world/camera.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#define STB_IMAGE_IMPLEMENTATION
#include <stb/stb_image.h>

#include "counterswarm/common/check.h"
#include "support/temp_dir.h"

namespace counterswarm::world {
namespace {

physics::Scene FlatScene() {
  physics::Scene s;
  s.ground_z = 0.0;
  return s;
}

CameraConfig OddCamera() {
  CameraConfig c;
  c.width = 65;  // odd sizes: the centre pixel looks exactly along the optical axis
  c.height = 49;
  c.offset_m = {0, 0, 0};
  return c;
}

TEST(Camera, PixelRaysFollowTheDocumentedConvention) {
  CameraConfig c = OddCamera();
  const Eigen::Vector3d centre = PixelRay_C(c, 32, 24);
  EXPECT_NEAR(centre.y(), 0.0, 1e-12);
  EXPECT_NEAR(centre.z(), 0.0, 1e-12);
  EXPECT_GT(PixelRay_C(c, 0, 24).y(), 0.0) << "left column looks left (+y)";
  EXPECT_LT(PixelRay_C(c, 32, 48).z(), 0.0) << "bottom row looks down";
  // Horizontal FOV: edge of the image at tan(45 deg) = 1 for fov 90.
  EXPECT_NEAR(PixelRay_C(c, 0, 24).y(), 1.0 - 1.0 / 65, 1e-12);
}

TEST(Camera, DownwardCameraSeesGroundAtPlanarDepthEqualToHeight) {
  CameraConfig c = OddCamera();
  c.pitch_deg = 90;  // straight down
  CameraImage img;
  const double h = 7.25;
  RenderCamera(c, FlatScene(), {}, {1, 2, h}, Eigen::Quaterniond::Identity(), &img);
  ASSERT_EQ(img.width, 65);
  ASSERT_EQ(img.height, 49);
  for (int r = 0; r < img.height; r += 8) {
    for (int col = 0; col < img.width; col += 8) {
      EXPECT_NEAR(img.depth(col, r), h, 1e-5);  // planar depth is the same for every pixel
      EXPECT_EQ(img.seg(col, r), kSegGround);
    }
  }
}

TEST(Camera, LevelCameraSeesBoxGroundAndSky) {
  physics::Scene s = FlatScene();
  physics::Box box;
  box.min_W = {5, -1, 0};
  box.max_W = {6, 1, 4};
  s.boxes.push_back(box);
  physics::Box behind;  // box index 1 behind the camera: must not be seen
  behind.min_W = {-6, -1, 0};
  behind.max_W = {-5, 1, 4};
  s.boxes.push_back(behind);
  CameraConfig c = OddCamera();
  c.max_range_m = 50;
  CameraImage img;
  const double h = 2.0;
  RenderCamera(c, s, {}, {0, 0, h}, Eigen::Quaterniond::Identity(), &img);
  // Centre pixel: the near face of the box at x = 5.
  EXPECT_NEAR(img.depth(32, 24), 5.0, 1e-5);
  EXPECT_EQ(img.seg(32, 24), SegBoxId(0));
  // Top-left corner looks up and left past the box: sky, infinite depth.
  EXPECT_EQ(img.seg(0, 0), kSegSky);
  EXPECT_TRUE(std::isinf(img.depth(0, 0)));
  // Bottom row, left column: ground at planar depth h / (-z of the pixel ray), if not the box.
  const Eigen::Vector3d d = PixelRay_C(c, 0, 48);
  const double expected = h / -d.z();
  ASSERT_LT(expected, 5.0);  // ground hit is in front of the box
  EXPECT_EQ(img.seg(0, 48), kSegGround);
  EXPECT_NEAR(img.depth(0, 48), expected, 1e-4);
  // Nothing of box 1 (behind) appears.
  for (uint16_t id : img.segmentation) EXPECT_NE(id, SegBoxId(1));
}

TEST(Camera, YawedBodyAndMountOffsetAndPitch) {
  physics::Scene s = FlatScene();
  physics::Box box;  // wall at y = 8 facing -y
  box.min_W = {-20, 8, 0};
  box.max_W = {20, 9, 20};
  s.boxes.push_back(box);
  CameraConfig c = OddCamera();
  c.offset_m = {0.5, 0, 0};  // camera 0.5 m ahead of the CG along body x
  const Eigen::Quaterniond yaw90(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  CameraImage img;
  RenderCamera(c, s, {}, {0, 0, 3}, yaw90, &img);
  EXPECT_NEAR(img.depth(32, 24), 8.0 - 0.5, 1e-5);
  EXPECT_EQ(img.seg(32, 24), SegBoxId(0));
  // Pitched down 30 deg, no box: centre ray hits the ground at range h / sin(30) = 2h,
  // planar depth along the optical axis is the same range for the centre pixel.
  c.pitch_deg = 30;
  c.offset_m = {0, 0, 0};
  RenderCamera(c, FlatScene(), {}, {0, 0, 3}, Eigen::Quaterniond::Identity(), &img);
  EXPECT_NEAR(img.depth(32, 24), 6.0, 1e-5);
  EXPECT_EQ(img.seg(32, 24), kSegGround);
}

TEST(Camera, SeesOtherDronesAsSpheres) {
  CameraConfig c = OddCamera();
  std::vector<RaySphere> drones = {{{3, 0, 2}, 0.25, SegDroneId(1)}, {{6, 0, 2}, 0.25, SegDroneId(2)}};
  CameraImage img;
  RenderCamera(c, FlatScene(), drones, {0, 0, 2}, Eigen::Quaterniond::Identity(), &img);
  EXPECT_NEAR(img.depth(32, 24), 2.75, 1e-5);  // the nearer drone occludes the farther one
  EXPECT_EQ(img.seg(32, 24), SegDroneId(1));
  EXPECT_EQ(SegDroneId(1), kSegDroneBase + 1);
  EXPECT_NE(SegDroneId(0), SegBoxId(30000));
}

TEST(Camera, MaxRangeTurnsFarHitsIntoSky) {
  CameraConfig c = OddCamera();
  c.pitch_deg = 90;
  c.max_range_m = 5;
  CameraImage img;
  RenderCamera(c, FlatScene(), {}, {0, 0, 6}, Eigen::Quaterniond::Identity(), &img);
  EXPECT_EQ(img.seg(32, 24), kSegSky);
}

TEST(Camera, PngsAreWrittenAndReadable) {
  counterswarm::testing::TempDir dir;
  CameraConfig c = OddCamera();
  c.pitch_deg = 90;
  CameraImage img;
  RenderCamera(c, FlatScene(), {}, {0, 0, 2.5}, Eigen::Quaterniond::Identity(), &img);
  const auto depth_path = dir.path() / "depth.png";
  const auto seg_path = dir.path() / "seg.png";
  WriteDepthPng(depth_path, img);
  WriteSegmentationPng(seg_path, img);
  WriteDepthPreviewPng(dir.path() / "depth_preview.png", img, 20.0);
  WriteSegmentationPreviewPng(dir.path() / "seg_preview.png", img);
  int w = 0, h = 0, ch = 0;
  stbi_us* depth = stbi_load_16(depth_path.c_str(), &w, &h, &ch, 1);
  ASSERT_NE(depth, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, 65);
  EXPECT_EQ(h, 49);
  EXPECT_EQ(depth[24 * 65 + 32], 2500);  // millimetres
  stbi_image_free(depth);
  stbi_us* seg = stbi_load_16(seg_path.c_str(), &w, &h, &ch, 1);
  ASSERT_NE(seg, nullptr);
  EXPECT_EQ(seg[0], kSegGround);
  stbi_image_free(seg);
  stbi_uc* prev = stbi_load((dir.path() / "seg_preview.png").c_str(), &w, &h, &ch, 0);
  ASSERT_NE(prev, nullptr);
  EXPECT_EQ(ch, 3);
  stbi_image_free(prev);
}

TEST(Camera, ConfigValidation) {
  CameraConfig c;
  c.width = 0;
  EXPECT_THROW(c.Validate(), Error);
  c = CameraConfig{};
  c.fov_deg = 200;
  EXPECT_THROW(c.Validate(), Error);
  EXPECT_NO_THROW(CameraConfig{}.Validate());
}

}  // namespace
}  // namespace counterswarm::world
