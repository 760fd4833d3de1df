#include "counterswarm/comms/pdr.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace counterswarm::comms {
namespace {

TEST(Friis, CaseStudyValues) {
  EXPECT_NEAR(FriisRssi_dBm(1.0), -40.046, 1e-12);
  EXPECT_NEAR(FriisRssi_dBm(10.0), -60.046, 1e-12);
  EXPECT_NEAR(FriisRssi_dBm(100.0), -80.046, 1e-12);
  // The three Friis variants subtract 0 / 20 / 40 dB.
  EXPECT_NEAR(FriisRssi_dBm(10.0, 0.0, 40.0), -100.046, 1e-12);
  // Transmit power shifts the curve.
  EXPECT_NEAR(FriisRssi_dBm(1.0, 5.0), -35.046, 1e-12);
}

TEST(Friis, FreeSpaceConstantIsTwoPointFourGigahertz) {
  const double f = 2.4e9, c = 3e8;
  EXPECT_NEAR(20 * std::log10(4 * M_PI * f / c), kFriisLoss1m_dB, 5e-4);
}

TEST(Friis, DistanceInvertsPower) {
  for (double d : {0.5, 1.0, 7.0, 70.0, 704.0}) {
    EXPECT_NEAR(FriisDistanceForRssi_m(FriisRssi_dBm(d, 0, 20), 0, 20), d, 1e-9 * d);
  }
  // friis_lower reaches PDR 0 (-97 dBm) at 10^(16.954 / 20) = 7.05 m.
  EXPECT_NEAR(FriisDistanceForRssi_m(-97.0, 0, 40), std::pow(10.0, 16.954 / 20), 1e-9);
}

TEST(Pdr, TableKnotsAndInterpolation) {
  for (int i = 0; i < 19; ++i) EXPECT_DOUBLE_EQ(PdrFromRssi(-97.0 + i), kPdrTable[i]);
  // -93.6 dBm lies 0.4 of the way from -94 (0.4071) to -93 (0.6359).
  EXPECT_NEAR(PdrFromRssi(-93.6), 0.4071 + 0.4 * (0.6359 - 0.4071), 1e-12);
  EXPECT_NEAR(PdrFromRssi(-93.6), 0.4986, 1e-4);
  EXPECT_NEAR(PdrFromRssi(-96.5), 0.0747, 1e-12);
}

TEST(Pdr, ClippedAtBothEnds) {
  EXPECT_EQ(PdrFromRssi(-79.0), 1.0);
  EXPECT_EQ(PdrFromRssi(-40.0), 1.0);
  EXPECT_EQ(PdrFromRssi(-97.0), 0.0);
  EXPECT_EQ(PdrFromRssi(-130.0), 0.0);
  EXPECT_EQ(PdrFromRssi(std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(PdrFromRssi(-std::numeric_limits<double>::infinity()), 0.0);
  EXPECT_EQ(PdrFromRssi(std::numeric_limits<double>::infinity()), 1.0);
}

TEST(Pdr, MonotoneAndContinuous) {
  double prev = 0;
  for (double r = -98; r <= -78; r += 0.01) {
    const double p = PdrFromRssi(r);
    EXPECT_GE(p, prev - 1e-15) << r;
    EXPECT_LE(std::abs(p - prev), 0.2) << r;  // no jumps beyond the steepest 1 dB segment
    prev = p;
  }
}

}  // namespace
}  // namespace counterswarm::comms
