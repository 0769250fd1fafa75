// A WGS-84 position, the one geodetic type every layer may hold.
#ifndef RADARCAL_CORE_GEODETIC_POINT_H_
#define RADARCAL_CORE_GEODETIC_POINT_H_

namespace radarcal {

// Latitude and longitude in degrees, ellipsoidal height in metres.
struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double height_m = 0.0;
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_GEODETIC_POINT_H_
