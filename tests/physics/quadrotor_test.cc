#include "counterswarm/physics/quadrotor.h"

#include <gtest/gtest.h>

#include "counterswarm/physics/airframe.h"

namespace counterswarm::physics {
namespace {

TEST(Quadrotor, GenericQuadHoverSignalAndThrustToWeight) {
  const QuadrotorParams p = GenericQuad();
  EXPECT_NEAR(ThrustToWeight(p), 4 * 4.179 / 9.81, 0.002);
  EXPECT_NEAR(HoverSignal(p), 0.587, 0.001);
}

TEST(Quadrotor, QuadraticHoverSignalIsSqrtOfThrustFraction) {
  QuadrotorParams p = GenericQuad();
  p.thrust_model = ThrustModel::kQuadratic;
  EXPECT_NEAR(HoverSignal(p), std::sqrt(0.587), 0.001);
  EXPECT_DOUBLE_EQ(ThrustFraction(ThrustModel::kQuadratic, 0.5), 0.25);
  EXPECT_DOUBLE_EQ(ThrustFraction(ThrustModel::kLinear, 0.5), 0.5);
}

TEST(Quadrotor, StateHashSeesEveryField) {
  QuadrotorState a;
  const uint64_t h0 = StateHash(a);
  EXPECT_EQ(h0, StateHash(QuadrotorState{}));
  auto changed = [&](auto mutate) {
    QuadrotorState s;
    mutate(s);
    return StateHash(s) != h0;
  };
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.p_WB.z() = 1e-12; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.v_WB.x() = 1; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.w_WB_B.y() = 1; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.q_WB.coeffs() << 0, 0, 1, 0; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.motor[3] = 0.5; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.landed = false; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.crashed = true; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.invalid = true; }));
  EXPECT_TRUE(changed([](QuadrotorState& s) { s.time_s = 1; }));
}

}  // namespace
}  // namespace counterswarm::physics
