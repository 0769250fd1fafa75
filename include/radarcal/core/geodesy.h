// WGS-84 geodetic <-> local ENU (east, north, up; metres) about a network
// origin, via GeographicLib's LocalCartesian (exact ellipsoidal transformation,
// no flat-earth approximation).
#ifndef RADARCAL_CORE_GEODESY_H_
#define RADARCAL_CORE_GEODESY_H_

#include <Eigen/Core>
#include <GeographicLib/LocalCartesian.hpp>

namespace radarcal {

// A WGS-84 point: latitude and longitude in degrees, ellipsoidal height in
// metres.
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
};

// The local ENU frame tangent to the ellipsoid at `origin`.
class LocalFrame {
 public:
  explicit LocalFrame(const GeodeticPoint& origin);

  // ENU coordinates (metres) of a geodetic point.
  Eigen::Vector3d ToEnu(const GeodeticPoint& point) const;

  // Geodetic coordinates of an ENU point.
  GeodeticPoint ToGeodetic(const Eigen::Vector3d& enu_m) const;

 private:
  GeographicLib::LocalCartesian frame_;
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_GEODESY_H_
