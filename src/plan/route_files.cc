// route.csv, mission.plan (QGroundControl) and route.kml of a route.
#include "radarcal/plan/route_files.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "radarcal/core/geodesy.h"
#include "radarcal/core/limits.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/json.h"

namespace radarcal {
namespace {

// MAVLink commands and frames of the items radarcal writes and reads.
constexpr int kNavWaypoint = 16;
constexpr int kNavReturnToLaunch = 20;
constexpr int kNavLand = 21;
constexpr int kNavTakeoff = 22;
constexpr int kDoChangeSpeed = 178;
constexpr int kFrameGlobal = 0;          // altitude above mean sea level
constexpr int kFrameMission = 2;         // not a position
constexpr int kFrameGlobalRelative = 3;  // altitude above home
constexpr double kDefaultSpeedMps = 10.0;
constexpr double kDefaultHeightM = 20.0;

// One waypoint as a file gives it: ENU up NaN when the file has none.
struct FileWaypoint {
  Eigen::Vector3d enu_m;
  double time_s = kNaN;
};

// Heights, speed and turn radius from the file and the options; builds the
// path to check the route.
bool FinishRoute(const std::string& path, const std::vector<FileWaypoint>& w,
                 double file_speed_mps, const RouteReadOptions& options,
                 Route* route, std::string* error) {
  *route = Route();
  if (w.size() < 2)
    return (*error = InputError(path, 0, "a route needs 2 or more waypoints")),
           false;
  // Heights within a file's rounding (cm) of the first are one height.
  bool heights_given = true, heights_equal = true;
  for (const FileWaypoint& p : w) {
    route->waypoints_enu_m.push_back(p.enu_m.head<2>());
    heights_given = heights_given && std::isfinite(p.enu_m.z());
    heights_equal =
        heights_equal && std::abs(p.enu_m.z() - w[0].enu_m.z()) <= 0.02;
  }
  if (!(options.turn_radius_m >= 0.0 && options.turn_radius_m <= 1000.0) ||
      !(std::isnan(options.height_m) ||
        std::abs(options.height_m) <= limits::kMaxAbsHeightM)) {
    *error = InputError(path, 0,
                        "the turn radius must be in [0, 1000] m and the "
                        "height within 20 km");
    return false;
  }
  route->turn_radius_m = options.turn_radius_m;
  route->height_m = std::isfinite(options.height_m) ? options.height_m
                    : heights_given                 ? w[0].enu_m.z()
                                                    : kDefaultHeightM;
  if (heights_given && !heights_equal && !std::isfinite(options.height_m)) {
    for (const FileWaypoint& p : w) route->heights_m.push_back(p.enu_m.z());
  }
  route->speed_mps = 1.0;
  FlightPath flight_path;
  std::string why;
  if (!FlightPath::FromRoute(*route, &flight_path, &why))
    return (*error = InputError(path, 0, why)), false;
  const double span_s = w.back().time_s - w.front().time_s;
  route->speed_mps = std::isfinite(options.speed_mps) ? options.speed_mps
                     : std::isfinite(file_speed_mps)  ? file_speed_mps
                     : std::isfinite(span_s) && span_s > 0.0
                         ? flight_path.length_m() / span_s
                         : kDefaultSpeedMps;
  if (!(route->speed_mps > 0.0 && route->speed_mps <= limits::kMaxSpeedMps)) {
    return (*error = InputError(path, 0,
                                "the route's speed must be in (0, 1000] m/s")),
           false;
  }
  return true;
}

// A number of a CSV cell, or NaN for an absent column; false when the cell is
// not a finite number.
bool CellOrNaN(const CsvRow& row, int column, double* value) {
  *value = kNaN;
  return column < 0 || ParseFiniteDouble(row.fields[column], value);
}

// route.csv read into `table`; `path` names it in messages.
bool RouteFromCsv(const std::string& path, const CsvTable& table,
                  const Network& network, const RouteReadOptions& options,
                  Route* route, std::string* error) {
  const int east = table.Column("east_m"), north = table.Column("north_m"),
            up = table.Column("up_m"), lat = table.Column("lat_deg"),
            lon = table.Column("lon_deg"), height = table.Column("height_m"),
            time = table.Column("time_s");
  const bool enu = east >= 0 && north >= 0;
  if (!enu && (lat < 0 || lon < 0)) {
    return (*error = InputError(path, table.header_line,
                                "needs columns east_m,north_m (ENU) or "
                                "lat_deg,lon_deg (WGS-84)")),
           false;
  }
  if (!enu && !network.origin) {
    return (*error = InputError(path, table.header_line,
                                "WGS-84 waypoints need the network's origin")),
           false;
  }
  std::optional<LocalFrame> frame;
  if (network.origin) frame.emplace(*network.origin);
  std::vector<FileWaypoint> waypoints;
  for (const CsvRow& row : table.rows) {
    double v[7];
    const int columns[7] = {east, north, up, lat, lon, height, time};
    for (int c = 0; c < 7; ++c) {
      if (!CellOrNaN(row, columns[c], &v[c])) {
        return (*error = InputError(
                    path, row.line,
                    table.header[columns[c]] + " is not a finite number")),
               false;
      }
    }
    FileWaypoint p;
    p.time_s = v[6];
    if (enu) {
      p.enu_m = {v[0], v[1], v[2]};
    } else if (!(std::abs(v[3]) <= 90.0 && std::abs(v[4]) <= 180.0)) {
      return (*error = InputError(path, row.line,
                                  "lat_deg must lie in [-90, 90] and lon_deg "
                                  "in [-180, 180]")),
             false;
    } else {
      p.enu_m = frame->ToEnu({v[3], v[4], std::isfinite(v[5]) ? v[5] : 0.0});
      if (!std::isfinite(v[5])) p.enu_m.z() = kNaN;
    }
    // Written to refuse a NaN too.
    if (!(p.enu_m.head<2>().lpNorm<Eigen::Infinity>() <=
          limits::kMaxHorizontalM) ||
        std::abs(p.enu_m.z()) > limits::kMaxAbsHeightM) {
      return (*error = InputError(path, row.line,
                                  "waypoint too far from the network origin")),
             false;
    }
    if (!waypoints.empty() && std::isfinite(p.time_s) &&
        !(p.time_s > waypoints.back().time_s)) {
      return (*error = InputError(path, row.line,
                                  "time_s must increase from row to row")),
             false;
    }
    waypoints.push_back(p);
  }
  return FinishRoute(path, waypoints, kNaN, options, route, error);
}

}  // namespace

std::string RouteCsv(const Route& route, const FlightPath& path,
                     const std::optional<GeodeticPoint>& origin) {
  std::optional<LocalFrame> frame;
  if (origin) frame.emplace(*origin);
  std::string csv = CsvHeader({"waypoint", "time_s", "east_m", "north_m",
                               "up_m", "lat_deg", "lon_deg", "height_m"});
  const std::vector<double>& distance = path.waypoint_distances_m();
  for (size_t i = 0; i < route.waypoints_enu_m.size(); ++i) {
    const double up =
        route.heights_m.empty() ? route.height_m : route.heights_m[i];
    const Eigen::Vector3d enu(route.waypoints_enu_m[i].x(),
                              route.waypoints_enu_m[i].y(), up);
    CsvLine line;
    line.Integer(static_cast<long long>(i) + 1)
        .Fixed(distance[i] / route.speed_mps, 2)
        .Fixed(enu.x(), 2)
        .Fixed(enu.y(), 2)
        .Fixed(enu.z(), 2);
    if (frame) {
      const GeodeticPoint g = frame->ToGeodetic(enu);
      line.Fixed(g.lat_deg, 8).Fixed(g.lon_deg, 8).Fixed(g.height_m, 2);
    } else {
      line.Text("").Text("").Text("");
    }
    line.AppendTo(&csv);
  }
  return csv;
}

namespace {

nlohmann::ordered_json SimpleItem(int jump_id, int command, int frame,
                                  const std::vector<double>& params) {
  nlohmann::ordered_json item;
  item["autoContinue"] = true;
  item["command"] = command;
  item["doJumpId"] = jump_id;
  item["frame"] = frame;
  item["params"] = nlohmann::ordered_json::array();
  for (double p : params) item["params"].push_back(JsonNumberOrNull(p));
  item["type"] = "SimpleItem";
  return item;
}

// A position item (takeoff, waypoint) at `altitude_m` above home.
nlohmann::ordered_json PositionItem(int jump_id, int command,
                                    const GeodeticPoint& g, double altitude_m) {
  nlohmann::ordered_json item =
      SimpleItem(jump_id, command, kFrameGlobalRelative,
                 {0.0, 0.0, 0.0, kNaN, g.lat_deg, g.lon_deg, altitude_m});
  nlohmann::ordered_json full;
  full["AMSLAltAboveTerrain"] = nullptr;
  full["Altitude"] = altitude_m;
  full["AltitudeMode"] = 1;  // relative to home
  full.update(item);
  return full;
}

}  // namespace

std::string MissionPlanJson(const Route& route, const GeodeticPoint& origin,
                            const Eigen::Vector3d& home_enu_m) {
  const LocalFrame frame(origin);
  const GeodeticPoint home = frame.ToGeodetic(home_enu_m);
  nlohmann::ordered_json items = nlohmann::ordered_json::array();
  int jump_id = 1;
  const double first_up =
      route.heights_m.empty() ? route.height_m : route.heights_m[0];
  items.push_back(
      PositionItem(jump_id++, kNavTakeoff, home, first_up - home_enu_m.z()));
  // Ground speed (param 1 = 1), no throttle change (-1).
  items.push_back(SimpleItem(jump_id++, kDoChangeSpeed, kFrameMission,
                             {1.0, route.speed_mps, -1.0, 0, 0, 0, 0}));
  for (size_t i = 0; i < route.waypoints_enu_m.size(); ++i) {
    const double up =
        route.heights_m.empty() ? route.height_m : route.heights_m[i];
    const Eigen::Vector3d enu(route.waypoints_enu_m[i].x(),
                              route.waypoints_enu_m[i].y(), up);
    const GeodeticPoint g = frame.ToGeodetic(enu);
    items.push_back(
        PositionItem(jump_id++, kNavWaypoint, g, g.height_m - home.height_m));
  }
  items.push_back(SimpleItem(jump_id++, kNavReturnToLaunch, kFrameMission,
                             {0, 0, 0, 0, 0, 0, 0}));
  nlohmann::ordered_json plan;
  plan["fileType"] = "Plan";
  plan["geoFence"] = {{"circles", nlohmann::ordered_json::array()},
                      {"polygons", nlohmann::ordered_json::array()},
                      {"version", 2}};
  plan["groundStation"] = "QGroundControl";
  plan["mission"] = {
      {"cruiseSpeed", route.speed_mps},
      {"firmwareType", 12},  // PX4; ArduPilot loads it too
      {"globalPlanAltitudeMode", 1},
      {"hoverSpeed", route.speed_mps},
      {"items", items},
      {"plannedHomePosition", {home.lat_deg, home.lon_deg, home.height_m}},
      {"vehicleType", 2},  // multirotor
      {"version", 2}};
  plan["rallyPoints"] = {{"points", nlohmann::ordered_json::array()},
                         {"version", 2}};
  plan["version"] = 1;
  return plan.dump(4) + "\n";
}

std::string RouteKml(const FlightPath& path, const Network& network,
                     const GeodeticPoint& origin, double step_s) {
  const LocalFrame frame(origin);
  auto coordinates = [&](const Eigen::Vector3d& enu) {
    const GeodeticPoint g = frame.ToGeodetic(enu);
    return FormatFixed(g.lon_deg, 8) + "," + FormatFixed(g.lat_deg, 8) + "," +
           FormatFixed(g.height_m, 2);
  };
  std::string kml =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      "<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n"
      "<name>radarcal calibration route</name>\n"
      "<Placemark><name>route</name><LineString><altitudeMode>absolute"
      "</altitudeMode><coordinates>\n";
  for (double t = 0.0;; t += step_s) {
    const double time = std::min(t, path.duration_s());
    kml += coordinates(path.Position(time)) + "\n";
    if (time >= path.duration_s()) break;
  }
  kml += "</coordinates></LineString></Placemark>\n";
  for (const RadarSite& site : network.radars) {
    kml += "<Placemark><name>" + site.id + "</name><Point><coordinates>" +
           coordinates(site.position_enu_m) + "</coordinates></Point>" +
           "</Placemark>\n";
  }
  return kml + "</Document>\n</kml>\n";
}

namespace {

// One NAV_WAYPOINT item's position; `home_height_m` (WGS-84) NaN without a
// home position. A relative altitude is above the home's height.
void ReadWaypointItem(JsonFields* f, const LocalFrame& frame,
                      double home_height_m,
                      std::vector<FileWaypoint>* waypoints) {
  long long item_frame = -1;
  f->OptionalInteger("frame", &item_frame);
  const nlohmann::json* params = f->Array("params", true);
  if (!f->ok()) return;
  if (params->size() != 7 || !(*params)[4].is_number() ||
      !(*params)[5].is_number() || !(*params)[6].is_number()) {
    return f->Fail("params",
                   "a waypoint needs 7 params with latitude, "
                   "longitude and altitude numbers");
  }
  const double lat = (*params)[4], lon = (*params)[5], alt = (*params)[6];
  if (!(std::abs(lat) <= 90.0 && std::abs(lon) <= 180.0 &&
        std::abs(alt) <= limits::kMaxAbsHeightM)) {
    return f->Fail("params", "latitude, longitude or altitude out of range");
  }
  FileWaypoint p;
  if (item_frame == kFrameGlobalRelative) {
    if (!std::isfinite(home_height_m)) {
      return f->Fail("frame",
                     "altitude relative to home needs plannedHomePosition");
    }
    p.enu_m = frame.ToEnu({lat, lon, home_height_m + alt});
  } else if (item_frame == kFrameGlobal) {
    p.enu_m = frame.ToEnu({lat, lon, alt});
  } else {
    return f->Fail("frame",
                   "only frames 0 (AMSL) and 3 (relative to home) "
                   "are supported, got " +
                       std::to_string(item_frame));
  }
  waypoints->push_back(p);
}

// The waypoints and the speed of the mission's items.
void ReadMissionItems(const std::string& path, const nlohmann::json& items,
                      const LocalFrame& frame, double home_height_m,
                      JsonFields* mission, std::vector<FileWaypoint>* w,
                      double* speed_mps) {
  for (size_t i = 0; i < items.size() && mission->ok(); ++i) {
    const std::string pointer = "/mission/items/" + std::to_string(i);
    JsonFields f(path, pointer, items[i]);
    std::string type;
    long long command = -1;
    f.String("type", &type);
    if (f.ok() && type != "SimpleItem") {
      f.Fail("type", "only SimpleItem mission items are supported, got \"" +
                         Printable(type) + "\"");
    }
    f.OptionalInteger("command", &command);
    if (!f.ok()) {
      mission->Absorb(f);
      return;
    }
    if (command == kNavWaypoint) {
      ReadWaypointItem(&f, frame, home_height_m, w);
    } else if (command == kDoChangeSpeed) {
      const nlohmann::json* params = f.Array("params", true);
      if (f.ok() && (params->size() < 2 || !(*params)[1].is_number() ||
                     !((*params)[1].get<double>() > 0.0))) {
        f.Fail("params", "DO_CHANGE_SPEED needs a positive speed, params[1]");
      }
      if (f.ok()) *speed_mps = (*params)[1].get<double>();
    } else if (command != kNavTakeoff && command != kNavReturnToLaunch &&
               command != kNavLand) {
      f.Fail("command", "unsupported MAVLink command " +
                            std::to_string(command) +
                            " (waypoint 16, takeoff 22, speed 178, return "
                            "20, land 21)");
    }
    mission->Absorb(f);
  }
}

// mission.plan parsed into `json`; `path` names it in messages.
bool RouteFromMissionPlan(const std::string& path, const nlohmann::json& json,
                          const Network& network,
                          const RouteReadOptions& options, Route* route,
                          std::string* error) {
  if (!network.origin) {
    return (*error = InputError(path, 0,
                                "a mission plan needs the network's origin")),
           false;
  }
  const LocalFrame frame(*network.origin);
  JsonFields top(path, "", json);
  std::string file_type;
  top.String("fileType", &file_type);
  if (top.ok() && file_type != "Plan")
    top.Fail("fileType", "must be \"Plan\" (a QGroundControl plan file)");
  const nlohmann::json* mission = top.Object("mission", true);
  if (!top.ok()) return (*error = top.error()), false;
  JsonFields m(path, "/mission", *mission);
  double speed_mps = kNaN, home_height_m = kNaN;
  m.OptionalNumber("cruiseSpeed", &speed_mps);
  std::vector<double> home;
  m.OptionalNumberList("plannedHomePosition", &home);
  if (m.ok() && !home.empty()) {
    if (home.size() != 3 || std::abs(home[0]) > 90.0 ||
        std::abs(home[1]) > 180.0) {
      m.Fail("plannedHomePosition", "must be [lat_deg, lon_deg, altitude_m]");
    } else {
      home_height_m = home[2];
    }
  }
  const nlohmann::json* items = m.Array("items", true);
  std::vector<FileWaypoint> waypoints;
  if (m.ok())
    ReadMissionItems(path, *items, frame, home_height_m, &m, &waypoints,
                     &speed_mps);
  if (!m.ok()) return (*error = m.error()), false;
  return FinishRoute(path, waypoints, speed_mps, options, route, error);
}

// A name ending in .plan is a mission plan, any other a route.csv.
bool IsMissionPlanName(const std::string& path) {
  const std::string suffix = ".plan";
  return path.size() >= suffix.size() &&
         path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool ReadRouteFile(const std::string& path, const Network& network,
                   const RouteReadOptions& options, Route* route,
                   std::string* error) {
  if (IsMissionPlanName(path)) {
    nlohmann::json json;
    return ReadJsonFile(path, &json, error) &&
           RouteFromMissionPlan(path, json, network, options, route, error);
  }
  CsvTable table;
  return ReadCsv(path, &table, error) &&
         RouteFromCsv(path, table, network, options, route, error);
}

bool ParseRouteText(std::string text, const std::string& name,
                    const Network& network, const RouteReadOptions& options,
                    Route* route, std::string* error) {
  if (IsMissionPlanName(name)) {
    nlohmann::json json;
    return ParseJsonText(std::move(text), name, &json, error) &&
           RouteFromMissionPlan(name, json, network, options, route, error);
  }
  CsvTable table;
  return ParseCsv(text, name, &table, error) &&
         RouteFromCsv(name, table, network, options, route, error);
}

namespace {

// One outer ring [[lon, lat], ...] at `pointer`.
bool ReadRing(const std::string& path, const std::string& pointer,
              const nlohmann::json& ring, const LocalFrame& frame,
              std::vector<std::vector<Eigen::Vector2d>>* polygons,
              std::string* error) {
  if (!ring.is_array() || ring.size() < 4) {
    *error = JsonError(path, pointer,
                       "a polygon ring needs 4 or more [lon, lat] positions");
    return false;
  }
  std::vector<Eigen::Vector2d> polygon;
  for (size_t k = 0; k < ring.size(); ++k) {
    const nlohmann::json& p = ring[k];
    if (!p.is_array() || p.size() < 2 || !p[0].is_number() ||
        !p[1].is_number() || std::abs(p[0].get<double>()) > 180.0 ||
        std::abs(p[1].get<double>()) > 90.0) {
      *error = JsonError(path, pointer + "/" + std::to_string(k),
                         "must be [lon_deg, lat_deg] within range");
      return false;
    }
    polygon.push_back(frame.ToEnu({p[1], p[0], 0.0}).head<2>());
  }
  polygons->push_back(polygon);
  return true;
}

bool ReadGeometry(const std::string& path, const std::string& pointer,
                  const nlohmann::json& geometry, const LocalFrame& frame,
                  std::vector<std::vector<Eigen::Vector2d>>* polygons,
                  std::string* error) {
  const std::string type = geometry.is_object() && geometry.contains("type") &&
                                   geometry["type"].is_string()
                               ? geometry["type"].get<std::string>()
                               : "";
  if (type == "FeatureCollection" || type == "Feature") {
    const char* key = type == "Feature" ? "geometry" : "features";
    if (!geometry.contains(key) ||
        (type == "FeatureCollection" && !geometry[key].is_array())) {
      *error = JsonError(path, pointer, type + " without \"" + key + "\"");
      return false;
    }
    if (type == "Feature")
      return ReadGeometry(path, pointer + "/geometry", geometry[key], frame,
                          polygons, error);
    for (size_t i = 0; i < geometry[key].size(); ++i) {
      if (!ReadGeometry(path, pointer + "/features/" + std::to_string(i),
                        geometry[key][i], frame, polygons, error))
        return false;
    }
    return true;
  }
  if (type != "Polygon" && type != "MultiPolygon") {
    *error = JsonError(path, pointer,
                       "keep-out areas must be Polygon or MultiPolygon "
                       "geometries, got \"" +
                           Printable(type) + "\"");
    return false;
  }
  const nlohmann::json* c =
      geometry.contains("coordinates") ? &geometry["coordinates"] : nullptr;
  if (c == nullptr || !c->is_array() || c->empty()) {
    *error = JsonError(path, pointer + "/coordinates", "missing or empty");
    return false;
  }
  if (type == "Polygon")
    return ReadRing(path, pointer + "/coordinates/0", (*c)[0], frame, polygons,
                    error);
  for (size_t i = 0; i < c->size(); ++i) {
    if (!(*c)[i].is_array() || (*c)[i].empty() ||
        !ReadRing(path, pointer + "/coordinates/" + std::to_string(i) + "/0",
                  (*c)[i][0], frame, polygons, error))
      return false;
  }
  return true;
}

}  // namespace

bool ReadKeepOutGeoJson(const std::string& path, const GeodeticPoint& origin,
                        std::vector<std::vector<Eigen::Vector2d>>* polygons,
                        std::string* error) {
  nlohmann::json json;
  if (!ReadJsonFile(path, &json, error)) return false;
  polygons->clear();
  if (!ReadGeometry(path, "", json, LocalFrame(origin), polygons, error))
    return false;
  if (polygons->empty()) {
    *error = InputError(path, 0, "no keep-out polygon in the file");
    return false;
  }
  return true;
}

}  // namespace radarcal
