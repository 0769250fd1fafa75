// Angle wrapping and circular statistics, including the 0/360 and +-180 seams.
#include "radarcal/core/angles.h"

#include <gtest/gtest.h>

#include <cmath>

namespace radarcal {
namespace {

TEST(WrapToPi, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapToPi(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapToPi(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapToPi(-kPi), kPi);  // (-pi, pi]: -pi maps to +pi
  EXPECT_NEAR(WrapToPi(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapToPi(DegToRad(359.0)), DegToRad(-1.0), 1e-12);
  EXPECT_NEAR(WrapToPi(DegToRad(-181.0)), DegToRad(179.0), 1e-12);
  EXPECT_NEAR(WrapToPi(DegToRad(720.5)), DegToRad(0.5), 1e-12);
}

TEST(WrapToTwoPi, MapsIntoZeroToTwoPi) {
  EXPECT_DOUBLE_EQ(WrapToTwoPi(0.0), 0.0);
  EXPECT_NEAR(WrapToTwoPi(DegToRad(-1.0)), DegToRad(359.0), 1e-12);
  EXPECT_NEAR(WrapToTwoPi(DegToRad(361.0)), DegToRad(1.0), 1e-12);
  EXPECT_LT(WrapToTwoPi(-1e-18), 2.0 * kPi);
  EXPECT_GE(WrapToTwoPi(-1e-18), 0.0);
}

TEST(DegreesRadians, RoundTrip) {
  EXPECT_DOUBLE_EQ(DegToRad(180.0), kPi);
  EXPECT_DOUBLE_EQ(RadToDeg(kPi / 2.0), 90.0);
}

TEST(CircularMean, AveragesAcrossTheNorthSeam) {
  // 359 and 1 degrees average to 0, not 180.
  EXPECT_NEAR(CircularMean({DegToRad(359.0), DegToRad(1.0)}), 0.0, 1e-12);
  EXPECT_NEAR(CircularMean({DegToRad(179.0), DegToRad(-179.0)}), kPi, 1e-12);
  EXPECT_NEAR(CircularMean({0.1, 0.2, 0.3}), 0.2, 1e-3);
}

TEST(CircularMean, UndefinedForEmptyOrBalanced) {
  EXPECT_TRUE(std::isnan(CircularMean({})));
  EXPECT_TRUE(std::isnan(CircularMean({0.0, kPi})));
}

TEST(CircularMedian, IgnoresOutliersAndWraps) {
  // Centre at 180 deg (the seam in (-pi, pi]); two gross outliers.
  const std::vector<double> angles = {
      DegToRad(178.0), DegToRad(179.0), DegToRad(-179.5), DegToRad(-178.0),
      DegToRad(180.0), DegToRad(60.0),  DegToRad(-90.0)};
  EXPECT_NEAR(RadToDeg(WrapToPi(CircularMedian(angles) - kPi)), 0.0, 1e-9);
  EXPECT_NEAR(CircularMedian({0.3}), 0.3, 1e-15);
  EXPECT_NEAR(CircularMedian({0.1, 0.2, 0.4, 0.5}), 0.3, 1e-12);
  EXPECT_TRUE(std::isnan(CircularMedian({})));
}

}  // namespace
}  // namespace radarcal
