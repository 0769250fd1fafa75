// WGS-84 geodetic <-> local ENU (east, north, up; metres) about a network
// origin, via GeographicLib's LocalCartesian (exact ellipsoidal
// transformation, no flat-earth approximation). GeographicLib stays in
// geodesy.cc: this header does not include it.
#ifndef RADARCAL_CORE_GEODESY_H_
#define RADARCAL_CORE_GEODESY_H_

#include <Eigen/Core>
#include <memory>

#include "radarcal/core/geodetic_point.h"

namespace GeographicLib {
class LocalCartesian;
}  // namespace GeographicLib

namespace radarcal {

// The local ENU frame tangent to the ellipsoid at `origin`.
class LocalFrame {
 public:
  explicit LocalFrame(const GeodeticPoint& origin);
  LocalFrame(const LocalFrame& other);
  LocalFrame& operator=(const LocalFrame& other);
  ~LocalFrame();

  // ENU coordinates (metres) of a geodetic point.
  Eigen::Vector3d ToEnu(const GeodeticPoint& point) const;

  // Geodetic coordinates of an ENU point.
  GeodeticPoint ToGeodetic(const Eigen::Vector3d& enu_m) const;

 private:
  std::unique_ptr<GeographicLib::LocalCartesian> frame_;
};

// UTM (or UPS, zone 0) coordinates of a zone and hemisphere to WGS-84 and
// back; false for coordinates outside the projection's domain.
bool UtmToGeodetic(int zone, bool north, double easting_m, double northing_m,
                   GeodeticPoint* point);
bool GeodeticToUtm(const GeodeticPoint& point, int* zone, bool* north,
                   double* easting_m, double* northing_m);

}  // namespace radarcal

#endif  // RADARCAL_CORE_GEODESY_H_
