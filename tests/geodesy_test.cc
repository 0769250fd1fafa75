// WGS-84 <-> ENU about a network origin against an independently computed pair.
#include "radarcal/core/geodesy.h"

#include <gtest/gtest.h>

namespace radarcal {
namespace {

// Gdansk origin and a point 0.0001 deg north, 0.0305 deg east, 2.5 m up. The
// ENU values below were computed with the closed-form geodetic -> ECEF -> ENU
// chain on the WGS-84 ellipsoid (a = 6378137, f = 1/298.257223563) in double
// precision.
TEST(LocalFrame, KnownGeodeticEnuPairToOneMillimetre) {
  const LocalFrame frame({54.3520, 18.6466, 0.0});
  const Eigen::Vector3d enu = frame.ToEnu({54.3521, 18.6771, 2.5});
  EXPECT_NEAR(enu.x(), 1983.1459, 1e-3);
  EXPECT_NEAR(enu.y(), 11.5601, 1e-3);
  EXPECT_NEAR(enu.z(), 2.1924, 1e-3);
}

TEST(LocalFrame, OriginIsZeroAndRoundTripIsExact) {
  const GeodeticPoint origin{-33.8688, 151.2093, 58.0};
  const LocalFrame frame(origin);
  EXPECT_LT(frame.ToEnu(origin).norm(), 1e-9);
  const Eigen::Vector3d enu(-2345.6, 1234.5, 31.0);
  const GeodeticPoint back = frame.ToGeodetic(enu);
  EXPECT_LT((frame.ToEnu(back) - enu).norm(), 1e-6);
}

}  // namespace
}  // namespace radarcal
