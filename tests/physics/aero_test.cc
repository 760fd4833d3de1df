#include "counterswarm/physics/aero.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "counterswarm/common/rng.h"
#include "counterswarm/physics/airframe.h"

namespace counterswarm::physics {
namespace {

// A literal transcription of AirSim's drag: MultiRotorPhysicsBody::createDragVertices (six
// faces at +-body_box with drag factor = area * Cd / 2, the rotors adding pi D^2 to z and
// pi D h to x and y each) and FastPhysicsEngine::getDragWrench (vertex velocity
// v_B + w x r, faces with n.u > kDragMinVelocity = 0.1 get -n factor rho (n.u)^2, torque
// r x F). Independent of aero.h.
struct Face {
  Eigen::Vector3d r, n;
  double factor;
};

std::vector<Face> AirSimFaces(double bx, double by, double bz, double D, double h, double cd, int rotors) {
  const double propeller_area = M_PI * D * D, propeller_xsection = M_PI * D * h;
  const Eigen::Vector3d unit = Eigen::Vector3d(by * bz + rotors * propeller_xsection,
                                               bx * bz + rotors * propeller_xsection,
                                               bx * by + rotors * propeller_area) * cd / 2;
  return {{{0, 0, -bz}, {0, 0, -1}, unit.z()}, {{0, 0, bz}, {0, 0, 1}, unit.z()},
          {{0, -by, 0}, {0, -1, 0}, unit.y()}, {{0, by, 0}, {0, 1, 0}, unit.y()},
          {{-bx, 0, 0}, {-1, 0, 0}, unit.x()}, {{bx, 0, 0}, {1, 0, 0}, unit.x()}};
}

void ReferenceDrag(const std::vector<Face>& faces, double rho, const Eigen::Vector3d& v_B,
                   const Eigen::Vector3d& w_B, Eigen::Vector3d* F, Eigen::Vector3d* tau) {
  F->setZero();
  tau->setZero();
  for (const Face& f : faces) {
    const Eigen::Vector3d u = v_B + w_B.cross(f.r);
    const double vc = f.n.dot(u);
    if (vc > 0.1) {
      const Eigen::Vector3d force = f.n * (-f.factor * rho * vc * vc);
      *F += force;
      *tau += f.r.cross(force);
    }
  }
}

TEST(Aero, GenericQuadDragAreasAreAirSims) {
  const QuadrotorParams p = GenericQuad();
  EXPECT_EQ(p.drag_model, DragModel::kAirSim);
  const double D = 0.2286, h = 0.01;
  EXPECT_NEAR(p.drag_area_B.x(), 0.11 * 0.04 + 4 * M_PI * D * h, 1e-12);  // 0.0331
  EXPECT_NEAR(p.drag_area_B.y(), 0.18 * 0.04 + 4 * M_PI * D * h, 1e-12);  // 0.0359
  EXPECT_NEAR(p.drag_area_B.z(), 0.18 * 0.11 + 4 * M_PI * D * D, 1e-12);  // 0.6765
  EXPECT_NEAR(p.drag_area_B.z(), 0.6765, 1e-4);
  EXPECT_DOUBLE_EQ(p.drag_min_speed_mps, 0.1);
  // The file and the built-in copy agree.
  const QuadrotorParams f = LoadAirframeByName("generic_quad");
  EXPECT_EQ(f.drag_area_B, p.drag_area_B);
  EXPECT_EQ(f.drag_model, p.drag_model);
  EXPECT_EQ(f.torque_from_command, p.torque_from_command);
}

// The closed form equals AirSim's six-vertex loop for any velocity and rate, torque
// included (exactly zero: each face sits on its own normal, so n.(w x r) = 0 and r x F = 0).
TEST(Aero, MatchesAirSimsVertexLoop) {
  const QuadrotorParams p = GenericQuad();
  const std::vector<Face> faces = AirSimFaces(0.18, 0.11, 0.04, 0.2286, 0.01, 0.325, 4);
  Rng rng(7, 1);
  for (int i = 0; i < 500; ++i) {
    const double scale = i < 100 ? 0.2 : 20.0;  // include the 0.1 m/s cutoff region
    const Eigen::Vector3d v(scale * rng.Normal(), scale * rng.Normal(), scale * rng.Normal());
    const Eigen::Vector3d w(5 * rng.Normal(), 5 * rng.Normal(), 5 * rng.Normal());
    const double rho = 1.225 * (0.7 + 0.3 * rng.Uniform());
    Eigen::Vector3d F, tau, F_ref, tau_ref;
    DragWrench(p, rho, v, w, &F, &tau);
    ReferenceDrag(faces, rho, v, w, &F_ref, &tau_ref);
    ASSERT_LT((F - F_ref).norm(), 1e-12 * (1 + F_ref.norm())) << v.transpose();
    ASSERT_LT(tau_ref.norm(), 1e-15);
    ASSERT_EQ(tau, Eigen::Vector3d::Zero());
  }
}

TEST(Aero, FacesBelowTheMinimumSpeedGetNoDrag) {
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F, tau;
  DragWrench(p, 1.225, Eigen::Vector3d(0.09, -0.09, 0.099), Eigen::Vector3d::Zero(), &F, &tau);
  EXPECT_EQ(F, Eigen::Vector3d::Zero());
  DragWrench(p, 1.225, Eigen::Vector3d(0, 0, -0.11), Eigen::Vector3d::Zero(), &F, &tau);
  EXPECT_NEAR(F.z(), 0.5 * 1.225 * 0.325 * p.drag_area_B.z() * 0.11 * 0.11, 1e-15);
}

TEST(Aero, LinearDragIsQuadraticAndOpposesMotion) {
  const QuadrotorParams p = GenericQuad();
  Eigen::Vector3d F1, F2, tau;
  DragWrench(p, 1.225, Eigen::Vector3d(2, 0, 0), Eigen::Vector3d::Zero(), &F1, &tau);
  DragWrench(p, 1.225, Eigen::Vector3d(4, 0, 0), Eigen::Vector3d::Zero(), &F2, &tau);
  EXPECT_LT(F1.x(), 0);
  EXPECT_NEAR(F2.x() / F1.x(), 4.0, 1e-12);
  EXPECT_NEAR(F1.x(), -0.5 * 1.225 * 0.325 * p.drag_area_B.x() * 4.0, 1e-12);
  DragWrench(p, 1.225, Eigen::Vector3d(0, -3, 0), Eigen::Vector3d::Zero(), &F1, &tau);
  EXPECT_GT(F1.y(), 0);
}

// The alternative: body faces plus a face per axis at each rotor hub (disc pi D^2 / 4 on z,
// D h on x and y); the same vertex formula, so hub velocities w x r damp every rate.
QuadrotorParams RotorDiscQuad() {
  return ParseAirframe(R"(
name = "discs"
[body]
mass_kg = 1.0
box_m = [0.18, 0.11, 0.04]
motor_mass_kg = 0.055
[rotors]
arm_length_m = 0.2275
z_offset_m = 0.025
thrust_coefficient = 0.109919
power_coefficient = 0.040164
propeller_diameter_m = 0.2286
max_rpm = 6396.667
[aero]
drag_model = "rotor_discs"
)", "<test>");
}

TEST(Aero, RotorDiscModelMatchesHubFacesAndDampsEveryRate) {
  const QuadrotorParams p = RotorDiscQuad();
  ASSERT_EQ(p.drag_model, DragModel::kRotorDiscs);
  const double D = 0.2286, h = 0.01;
  EXPECT_NEAR(p.rotor_face_area_z, M_PI * D * D / 4, 1e-12);
  EXPECT_NEAR(p.rotor_face_area_xy, D * h, 1e-12);
  EXPECT_NEAR(p.drag_area_B.z(), 0.18 * 0.11, 1e-12);
  // Reference: AirSim's body faces without rotor areas, plus six faces at every hub.
  std::vector<Face> faces = AirSimFaces(0.18, 0.11, 0.04, D, h, 0.325, 0);
  for (const Rotor& r : p.rotors) {
    for (int i = 0; i < 3; ++i) {
      const double area = i == 2 ? M_PI * D * D / 4 : D * h;
      for (double sgn : {-1.0, 1.0}) faces.push_back({r.p_BR, sgn * Eigen::Vector3d::Unit(i), area * 0.325 / 2});
    }
  }
  Rng rng(11, 2);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d v(3 * rng.Normal(), 3 * rng.Normal(), 3 * rng.Normal());
    const Eigen::Vector3d w(5 * rng.Normal(), 5 * rng.Normal(), 5 * rng.Normal());
    Eigen::Vector3d F, tau, F_ref, tau_ref;
    DragWrench(p, 1.225, v, w, &F, &tau);
    ReferenceDrag(faces, 1.225, v, w, &F_ref, &tau_ref);
    ASSERT_LT((F - F_ref).norm(), 1e-12 * (1 + F_ref.norm()));
    ASSERT_LT((tau - tau_ref).norm(), 1e-12 * (1 + tau_ref.norm()));
  }
  // Pure rotation: every rate component is damped, no net force.
  for (int axis = 0; axis < 3; ++axis) {
    const Eigen::Vector3d w = 4.0 * Eigen::Vector3d::Unit(axis);
    Eigen::Vector3d F, tau;
    DragWrench(p, 1.225, Eigen::Vector3d::Zero(), w, &F, &tau);
    EXPECT_LT(tau[axis], 0) << axis;
    EXPECT_LT(F.norm(), 1e-12);
  }
  // Old projected z area, so the old terminal fall speed: 16.37 m/s.
  EXPECT_NEAR(TerminalSpeed(p), 16.367, 0.001);
}

TEST(Aero, TerminalSpeedFormula) {
  const QuadrotorParams p = GenericQuad();
  const double vt = TerminalSpeed(p);
  EXPECT_NEAR(vt, 8.535, 0.001);
  Eigen::Vector3d F, tau;
  DragWrench(p, p.air_density, Eigen::Vector3d(0, 0, -vt), Eigen::Vector3d::Zero(), &F, &tau);
  EXPECT_NEAR(F.z(), p.mass_kg * p.gravity, 1e-9);
  EXPECT_NEAR(TerminalSpeed(p, 0.5 * p.air_density), vt * std::sqrt(2.0), 1e-9);
}

// AirSim's EarthUtils chain (getGeopotential, getStandardTemperature, getStandardPressure,
// getAirDensity), with libm, against the series.
double AirSimDensity(double altitude_m) {
  const double radius_km = 6378137.0 / 1000.0, alt_km = altitude_m / 1000.0;
  const double geo_pot = radius_km * alt_km / (radius_km + alt_km);
  const double t = 288.15 - 6.5 * geo_pot;
  const double p = 101325.0 * std::pow(288.15 / t, -5.255877);
  return p / 287.053 / t;
}

TEST(Aero, AirDensityRatioIsAirSimsStandardAtmosphere) {
  const double rho0 = AirSimDensity(0);
  EXPECT_NEAR(rho0, 1.225, 1e-4);
  for (double h = -2000; h <= 11000; h += 125) {
    ASSERT_NEAR(AirDensityRatio(h), AirSimDensity(h) / rho0, 1e-7) << h;
  }
  EXPECT_DOUBLE_EQ(AirDensityRatio(0), 1.0);
  EXPECT_NEAR(AirDensityRatio(122), 0.98834, 1e-5);  // AirSim's default OriginGeopoint altitude
  EXPECT_EQ(AirDensityRatio(20000), AirDensityRatio(11000));  // troposphere only: clamped
}

}  // namespace
}  // namespace counterswarm::physics
