// A route as the files an operator exchanges:
//   route.csv    one waypoint per row: waypoint, time_s (along the flown,
//                rounded path), east_m, north_m, up_m (ENU about the network
//                origin) and lat_deg, lon_deg, height_m (WGS-84); a reader
//                needs east_m, north_m or lat_deg, lon_deg, the rest optional;
//   mission.plan QGroundControl's plan file (JSON, "fileType": "Plan"): home
//                position, takeoff, cruise speed (DO_CHANGE_SPEED), one
//                NAV_WAYPOINT per waypoint at its altitude relative to home,
//                return to launch; PX4 and ArduPilot load it directly;
//   route.kml    the flown path and the radars, for a map.
// Altitudes: an ENU up coordinate is metres above the origin's height_m; a
// relative altitude is metres above the home position.
#ifndef RADARCAL_PLAN_ROUTE_FILES_H_
#define RADARCAL_PLAN_ROUTE_FILES_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "radarcal/core/geodetic_point.h"
#include "radarcal/core/types.h"
#include "radarcal/sim/route.h"

namespace radarcal {

// What a route file does not say (or what the command line overrides).
struct RouteReadOptions {
  double speed_mps = kNaN;  // NaN: the file's (times, cruise speed), else 10
  double height_m = kNaN;   // NaN: the file's heights; else a constant height
  double turn_radius_m = 50.0;
};

// route.csv of `route` flown as `path`; lat/lon columns empty without origin.
std::string RouteCsv(const Route& route, const FlightPath& path,
                     const std::optional<GeodeticPoint>& origin);

// mission.plan of `route`: home at `home_enu_m` (ENU up: the home's ground).
std::string MissionPlanJson(const Route& route, const GeodeticPoint& origin,
                            const Eigen::Vector3d& home_enu_m);

// route.kml: the path sampled every `step_s`, the waypoints and the radars.
std::string RouteKml(const FlightPath& path, const Network& network,
                     const GeodeticPoint& origin, double step_s = 2.0);

// Reads route.csv ("path:line: reason") or, for a name ending in .plan,
// mission.plan ("path:/json/pointer: reason"), geodetic positions converted
// about the network's origin. The route must build a FlightPath.
bool ReadRouteFile(const std::string& path, const Network& network,
                   const RouteReadOptions& options, Route* route,
                   std::string* error);

// ReadRouteFile on a text in memory; `name` stands for the path in messages
// and, by its ending, says which format the text is.
bool ParseRouteText(std::string text, const std::string& name,
                    const Network& network, const RouteReadOptions& options,
                    Route* route, std::string* error);

// Keep-out areas of a GeoJSON file (a FeatureCollection, Feature or geometry
// of Polygons and MultiPolygons; outer rings, [lon, lat]) as ENU polygons
// about `origin`. Errors "path:/json/pointer: reason".
bool ReadKeepOutGeoJson(const std::string& path, const GeodeticPoint& origin,
                        std::vector<std::vector<Eigen::Vector2d>>* polygons,
                        std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_PLAN_ROUTE_FILES_H_
