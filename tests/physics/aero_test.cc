#include "counterswarm/physics/aero.h"

#include <cmath>

#include <gtest/gtest.h>

#include "counterswarm/physics/airframe.h"

namespace counterswarm::physics {
namespace {

TEST(Aero, LinearDragIsQuadraticAndOpposesMotion) {
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F1, F2, tau;
  DragWrench(p, Eigen::Vector3d(2, 0, 0), Eigen::Vector3d::Zero(), &F1, &tau);
  DragWrench(p, Eigen::Vector3d(4, 0, 0), Eigen::Vector3d::Zero(), &F2, &tau);
  EXPECT_LT(F1.x(), 0);
  EXPECT_NEAR(F2.x() / F1.x(), 4.0, 1e-12);
  EXPECT_NEAR(F1.x(), -0.5 * 1.225 * 0.325 * p.drag_area_B.x() * 4.0, 1e-12);
  DragWrench(p, Eigen::Vector3d(0, -3, 0), Eigen::Vector3d::Zero(), &F1, &tau);
  EXPECT_GT(F1.y(), 0);
}

TEST(Aero, AngularDragOpposesRotation) {
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F, tau;
  DragWrench(p, Eigen::Vector3d::Zero(), Eigen::Vector3d(3, -2, 1), &F, &tau);
  EXPECT_LT(tau.x(), 0);
  EXPECT_GT(tau.y(), 0);
  EXPECT_LT(tau.z(), 0);
  EXPECT_NEAR(F.norm(), 0.0, 1e-15);
}

TEST(Aero, TerminalSpeedFormula) {
  const QuadrotorParams p = GenericQuad();
  const double vt = TerminalSpeed(p);
  Eigen::Vector3d F, tau;
  DragWrench(p, Eigen::Vector3d(0, 0, -vt), Eigen::Vector3d::Zero(), &F, &tau);
  EXPECT_NEAR(F.z(), p.mass_kg * p.gravity, 1e-9);
}

}  // namespace
}  // namespace counterswarm::physics
