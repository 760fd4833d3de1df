#include "counterswarm/physics/airframe.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "counterswarm/common/check.h"
#include "support/error_of.h"
#include "support/temp_dir.h"

namespace counterswarm::physics {
namespace {

using testing::ErrorOf;

TEST(Airframe, GenericQuadFileMatchesTheIssue) {
  const QuadrotorParams p = LoadAirframeByName("generic_quad");
  EXPECT_EQ(p.name, "generic_quad");
  EXPECT_DOUBLE_EQ(p.mass_kg, 1.0);
  EXPECT_NEAR(p.I_B(0, 0), 0.00672, 2e-5);
  EXPECT_NEAR(p.I_B(1, 1), 0.00804, 2e-5);
  EXPECT_NEAR(p.I_B(2, 2), 0.01428, 2e-5);
  EXPECT_NEAR(p.I_B(0, 1), 0.0, 1e-15);
  for (const Rotor& r : p.rotors) {
    EXPECT_NEAR(r.max_thrust_n, 4.179, 0.001);
    EXPECT_NEAR(r.max_torque_nm, 0.0556, 0.0001);
    EXPECT_NEAR(r.p_BR.head<2>().norm(), 0.2275, 1e-12);
    EXPECT_NEAR(r.p_BR.z(), 0.025, 1e-12);
  }
  EXPECT_NEAR(ThrustToWeight(p), 1.70, 0.01);
  EXPECT_NEAR(HoverSignal(p), 0.587, 0.001);
  EXPECT_EQ(p.thrust_model, ThrustModel::kLinear);
  EXPECT_DOUBLE_EQ(p.motor_tau_s, 0.005);
  // The built-in copy is the same airframe.
  const QuadrotorParams g = GenericQuad();
  EXPECT_EQ(g.I_B, p.I_B);
  EXPECT_EQ(g.rotors[2].max_thrust_n, p.rotors[2].max_thrust_n);
}

TEST(Airframe, RotorOrderAndSpin) {
  const QuadrotorParams p = GenericQuad();
  // 0 front-right CCW, 1 rear-left CCW, 2 front-left CW, 3 rear-right CW.
  EXPECT_GT(p.rotors[0].p_BR.x(), 0);
  EXPECT_LT(p.rotors[0].p_BR.y(), 0);
  EXPECT_LT(p.rotors[1].p_BR.x(), 0);
  EXPECT_GT(p.rotors[1].p_BR.y(), 0);
  EXPECT_GT(p.rotors[2].p_BR.x(), 0);
  EXPECT_GT(p.rotors[2].p_BR.y(), 0);
  EXPECT_LT(p.rotors[3].p_BR.x(), 0);
  EXPECT_LT(p.rotors[3].p_BR.y(), 0);
  EXPECT_EQ(p.rotors[0].spin, 1);
  EXPECT_EQ(p.rotors[1].spin, 1);
  EXPECT_EQ(p.rotors[2].spin, -1);
  EXPECT_EQ(p.rotors[3].spin, -1);
}

TEST(Airframe, Crazyflie2) {
  const QuadrotorParams p = LoadAirframeByName("crazyflie2");
  EXPECT_DOUBLE_EQ(p.mass_kg, 0.027);
  EXPECT_NEAR(ThrustToWeight(p), 2.25, 1e-9);
  EXPECT_EQ(p.thrust_model, ThrustModel::kQuadratic);
  const double rpm = p.rotors[0].max_rpm;
  EXPECT_NEAR(p.rotors[0].max_thrust_n, 3.16e-10 * rpm * rpm, 1e-12);
  EXPECT_NEAR(p.rotors[0].max_torque_nm, 7.94e-12 * rpm * rpm, 1e-14);
  EXPECT_NEAR(p.rotors[0].p_BR.head<2>().norm(), 0.0397, 1e-12);
}

TEST(Airframe, RacerHasThrustToWeightAboutFour) {
  const QuadrotorParams p = LoadAirframeByName("racer");
  EXPECT_NEAR(ThrustToWeight(p), 4.0, 0.15);
}

class AirframeFileTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& text) { return dir_.Write("bad.toml", text).string(); }
  std::string Generic() {
    std::ifstream in(AirframeDir() / "generic_quad.toml");
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  testing::TempDir dir_;
};

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}

int LineOf(const std::string& text, const std::string& needle) {
  const auto i = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + i, '\n'));
}

TEST_F(AirframeFileTest, NegativeMassNamesFileKeyAndLine) {
  const std::string text = Replace(Generic(), "mass_kg = 1.0", "mass_kg = -1.0");
  const std::string path = Write(text);
  const std::string msg = ErrorOf([&] { LoadAirframe(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(LineOf(text, "mass_kg = -1.0"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("body.mass_kg"), std::string::npos) << msg;
}

TEST_F(AirframeFileTest, UnknownKeyNamesFileKeyAndLine) {
  const std::string text = Replace(Generic(), "tau_s = 0.005", "tau_s = 0.005\ntau_ms = 5");
  const std::string path = Write(text);
  const std::string msg = ErrorOf([&] { LoadAirframe(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(LineOf(text, "tau_ms"))), std::string::npos) << msg;
  EXPECT_NE(msg.find("motor.tau_ms"), std::string::npos) << msg;
}

TEST_F(AirframeFileTest, WrongTypeNamesFileKeyAndLine) {
  const std::string text = Replace(Generic(), "max_rpm = 6396.667", "max_rpm = \"fast\"");
  const std::string path = Write(text);
  const std::string msg = ErrorOf([&] { LoadAirframe(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(LineOf(text, "max_rpm = "))), std::string::npos) << msg;
  EXPECT_NE(msg.find("rotors.max_rpm"), std::string::npos) << msg;
}

TEST_F(AirframeFileTest, SyntaxErrorNamesFileAndLine) {
  const std::string text = Replace(Generic(), "[motor]", "[motor");
  const std::string path = Write(text);
  const std::string msg = ErrorOf([&] { LoadAirframe(path); });
  EXPECT_NE(msg.find(path + ":" + std::to_string(LineOf(text, "[motor"))), std::string::npos) << msg;
}

TEST_F(AirframeFileTest, ConflictingAndMissingRotorLaws) {
  std::string text = Replace(Generic(), "max_rpm = 6396.667", "max_rpm = 6396.667\nkf_n_per_rpm2 = 1e-7");
  std::string msg = ErrorOf([&] { LoadAirframe(Write(text)); });
  EXPECT_NE(msg.find("either"), std::string::npos) << msg;
  text = Replace(Generic(), "max_rpm = 6396.667", "thrust_to_weight = 2\nmax_rpm = 6396.667");
  msg = ErrorOf([&] { LoadAirframe(Write(text)); });
  EXPECT_NE(msg.find("exactly one"), std::string::npos) << msg;
  text = Replace(Generic(), "max_rpm = 6396.667", "max_rpm = 3000");  // cannot lift itself
  msg = ErrorOf([&] { LoadAirframe(Write(text)); });
  EXPECT_NE(msg.find("cannot lift"), std::string::npos) << msg;
  text = Replace(Generic(), "thrust_model = \"linear\"", "thrust_model = \"cubic\"");
  msg = ErrorOf([&] { LoadAirframe(Write(text)); });
  EXPECT_NE(msg.find("rotors.thrust_model"), std::string::npos) << msg;
}

// The drag and motor keys of issue 10: bad values are errors naming the key and its line.
TEST_F(AirframeFileTest, BadDragAndMotorKeysNameTheKey) {
  const struct {
    const char* from;
    const char* to;
    const char* key;
  } cases[] = {
      {"drag_model = \"airsim\"", "drag_model = \"flat_plate\"", "aero.drag_model"},
      {"propeller_height_m = 0.01", "propeller_height_m = -0.01", "aero.propeller_height_m"},
      {"drag_min_speed_mps = 0.1", "drag_min_speed_mps = -1", "aero.drag_min_speed_mps"},
      {"reaction_torque = \"command\"", "reaction_torque = \"filtered\"", "motor.reaction_torque"},
      {"linear_drag_coefficient = 0.325", "linear_drag_coefficient = 0.325\nangular_drag_coefficient = 0.325",
       "aero.angular_drag_coefficient"},
  };
  for (const auto& c : cases) {
    const std::string text = Replace(Generic(), c.from, c.to);
    const std::string path = Write(text);
    const std::string msg = ErrorOf([&] { LoadAirframe(path); });
    EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
    EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  }
  // rotor_disk_drag = true without a propeller diameter (kf/km rotor law) is an error.
  std::string text = Replace(Generic(), "thrust_coefficient = 0.109919  # C_T", "kf_n_per_rpm2 = 1e-7");
  text = Replace(text, "power_coefficient = 0.040164   # C_P", "km_nm_per_rpm2 = 1e-9");
  text = Replace(text, "propeller_diameter_m = 0.2286  # m (9 in)", "");
  const std::string msg = ErrorOf([&] { LoadAirframe(Write(text)); });
  EXPECT_NE(msg.find("aero.rotor_disk_drag"), std::string::npos) << msg;
}

TEST(Airframe, DragModelsOfTheShippedAirframes) {
  EXPECT_EQ(LoadAirframeByName("generic_quad").drag_model, DragModel::kAirSim);
  const QuadrotorParams racer = LoadAirframeByName("racer");
  EXPECT_EQ(racer.drag_model, DragModel::kRotorDiscs);
  EXPECT_NEAR(racer.rotor_face_area_z, M_PI * 0.127 * 0.127 / 4, 1e-12);
  EXPECT_NEAR(racer.rotor_face_area_xy, 0.127 * 0.01, 1e-12);
  const QuadrotorParams cf = LoadAirframeByName("crazyflie2");
  EXPECT_NEAR(cf.drag_area_B.z(), 0.065 * 0.065, 1e-12);  // body faces only
}

TEST_F(AirframeFileTest, MissingFileAndUnknownName) {
  EXPECT_NE(ErrorOf([&] { LoadAirframe(dir_.path() / "nope.toml"); }).find("nope.toml"), std::string::npos);
  const std::string msg = ErrorOf([] { LoadAirframeByName("blimp"); });
  EXPECT_NE(msg.find("blimp"), std::string::npos) << msg;
  EXPECT_NE(msg.find("generic_quad"), std::string::npos) << msg;  // lists the available ones
  EXPECT_NE(ErrorOf([] { LoadAirframeByName("../x"); }), "");
}

}  // namespace
}  // namespace counterswarm::physics
