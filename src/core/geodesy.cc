// Geodetic <-> ENU conversion on the WGS-84 ellipsoid.
#include "radarcal/core/geodesy.h"

#include <GeographicLib/Geocentric.hpp>

namespace radarcal {

LocalFrame::LocalFrame(const GeodeticPoint& origin)
    : frame_(origin.lat_deg, origin.lon_deg, origin.height_m,
             GeographicLib::Geocentric::WGS84()) {}

Eigen::Vector3d LocalFrame::ToEnu(const GeodeticPoint& point) const {
  Eigen::Vector3d enu;
  frame_.Forward(point.lat_deg, point.lon_deg, point.height_m, enu.x(), enu.y(),
                 enu.z());
  return enu;
}

GeodeticPoint LocalFrame::ToGeodetic(const Eigen::Vector3d& enu_m) const {
  GeodeticPoint point;
  frame_.Reverse(enu_m.x(), enu_m.y(), enu_m.z(), point.lat_deg, point.lon_deg,
                 point.height_m);
  return point;
}

}  // namespace radarcal
