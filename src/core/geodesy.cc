// Geodetic <-> ENU conversion on the WGS-84 ellipsoid.
#include "radarcal/core/geodesy.h"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <exception>

namespace radarcal {

LocalFrame::LocalFrame(const GeodeticPoint& origin)
    : frame_(std::make_unique<GeographicLib::LocalCartesian>(
          origin.lat_deg, origin.lon_deg, origin.height_m,
          GeographicLib::Geocentric::WGS84())) {}

LocalFrame::LocalFrame(const LocalFrame& other)
    : frame_(std::make_unique<GeographicLib::LocalCartesian>(*other.frame_)) {}

LocalFrame& LocalFrame::operator=(const LocalFrame& other) {
  *frame_ = *other.frame_;
  return *this;
}

LocalFrame::~LocalFrame() = default;

Eigen::Vector3d LocalFrame::ToEnu(const GeodeticPoint& point) const {
  Eigen::Vector3d enu;
  frame_->Forward(point.lat_deg, point.lon_deg, point.height_m, enu.x(),
                  enu.y(), enu.z());
  return enu;
}

GeodeticPoint LocalFrame::ToGeodetic(const Eigen::Vector3d& enu_m) const {
  GeodeticPoint point;
  frame_->Reverse(enu_m.x(), enu_m.y(), enu_m.z(), point.lat_deg, point.lon_deg,
                  point.height_m);
  return point;
}

bool UtmToGeodetic(int zone, bool north, double easting_m, double northing_m,
                   GeodeticPoint* point) {
  try {
    GeographicLib::UTMUPS::Reverse(zone, north, easting_m, northing_m,
                                   point->lat_deg, point->lon_deg);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

bool GeodeticToUtm(const GeodeticPoint& point, int* zone, bool* north,
                   double* easting_m, double* northing_m) {
  try {
    GeographicLib::UTMUPS::Forward(point.lat_deg, point.lon_deg, *zone, *north,
                                   *easting_m, *northing_m);
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace radarcal
