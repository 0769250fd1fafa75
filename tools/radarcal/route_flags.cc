// Route and nominal-radar flags.
#include "route_flags.h"

#include <cmath>
#include <cstdio>

#include "common_flags.h"
#include "radarcal/core/angles.h"
#include "radarcal/core/limits.h"
#include "radarcal/io/json.h"
#include "radarcal/io/network_io.h"
#include "report.h"

DEFINE_string(route, "",
              "route.csv (waypoint, time_s, east_m/north_m/up_m or "
              "lat_deg/lon_deg/height_m) or a QGroundControl mission.plan");
DEFINE_double(speed_mps, NAN,
              "drone ground speed (m/s); default: the route file's, plan: 10");
DEFINE_double(height_m, NAN,
              "drone height, ENU up above the network origin (m); default: "
              "the route file's, plan: 20");
DEFINE_double(min_turn_radius_m, 50.0,
              "turn radius of the drone at a waypoint (m)");
DEFINE_double(detection_range_m, 2500.0,
              "slant detection range of every radar (m), 0: unlimited; with "
              "--network (a --problem gives its own)");
DEFINE_double(scan_rate_hz, 1.0,
              "nominal scan rate of every radar (Hz), with --network");
DEFINE_double(azimuth_sigma_deg, 1.0,
              "nominal azimuth noise sigma (deg) of radars network.json "
              "gives none");
DEFINE_double(range_sigma_m, 1.0,
              "nominal range noise sigma (m) of radars network.json gives "
              "none");

namespace radarcal::cli {

const std::vector<std::string> kNominalRadarFlags = {
    "detection_range_m", "scan_rate_hz", "azimuth_sigma_deg", "range_sigma_m"};
const std::vector<std::string> kRouteShapeFlags = {"speed_mps", "height_m",
                                                   "min_turn_radius_m"};

bool NominalFromFlags(const Network& network, std::vector<NominalRadar>* out,
                      std::string* why) {
  if (!(FLAGS_scan_rate_hz > 0.0 && FLAGS_scan_rate_hz <= 1000.0)) {
    *why = "--scan_rate_hz must be in (0, 1000]";
    return false;
  }
  if (!(FLAGS_azimuth_sigma_deg > 0.0 &&
        FLAGS_azimuth_sigma_deg <= limits::kMaxAngleSigmaDeg) ||
      !(FLAGS_range_sigma_m > 0.0 &&
        FLAGS_range_sigma_m <= limits::kMaxRangeSigmaM)) {
    *why =
        "--azimuth_sigma_deg must be in (0, 45], --range_sigma_m in "
        "(0, 1000]";
    return false;
  }
  if (!(FLAGS_detection_range_m >= 0.0 &&
        FLAGS_detection_range_m <= limits::kMaxRangeM)) {
    *why = "--detection_range_m must be in [0, 1e6]";
    return false;
  }
  out->clear();
  for (const RadarSite& site : network.radars) {
    NominalRadar n;
    n.range_sigma_m = std::isfinite(site.range_sigma_m) ? site.range_sigma_m
                                                        : FLAGS_range_sigma_m;
    n.azimuth_sigma_rad = std::isfinite(site.azimuth_sigma_rad)
                              ? site.azimuth_sigma_rad
                              : DegToRad(FLAGS_azimuth_sigma_deg);
    n.scan_rate_hz = FLAGS_scan_rate_hz;
    n.detection_range_m = FLAGS_detection_range_m;
    out->push_back(n);
  }
  return true;
}

RouteReadOptions RouteReadOptionsFromFlags() {
  RouteReadOptions options;
  options.speed_mps = FLAGS_speed_mps;
  options.height_m = FLAGS_height_m;
  options.turn_radius_m = FLAGS_min_turn_radius_m;
  return options;
}

bool ProblemForRoute(Problem* problem, std::string* error) {
  if (FLAGS_problem.empty() == FLAGS_network.empty()) {
    *error = "--route needs --network (nominal sensors) or --problem";
    return false;
  }
  Network network;
  if (!FLAGS_problem.empty()) {
    if (!ReadProblem(FLAGS_problem, problem, error)) return false;
    network = NetworkOfProblem(*problem);
    network.origin = problem->origin;
  } else {
    std::vector<NominalRadar> nominal;
    if (!ReadNetwork(FLAGS_network, &network, error) ||
        !NominalFromFlags(network, &nominal, error))
      return false;
    *problem = Problem();
    problem->name = "route";
    problem->origin = network.origin;
    for (size_t r = 0; r < network.radars.size(); ++r) {
      ProblemRadar radar;
      radar.id = network.radars[r].id;
      radar.position_enu_m = network.radars[r].position_enu_m;
      SensorModel& s = radar.sensor;
      s.range_sigma_m = Distribution::Fixed(nominal[r].range_sigma_m);
      s.azimuth_sigma_deg =
          Distribution::Fixed(RadToDeg(nominal[r].azimuth_sigma_rad));
      s.scan_rate_hz = Distribution::Fixed(nominal[r].scan_rate_hz);
      s.azimuth_bias_deg = {Distribution::Kind::kUniform, {-15.0, 15.0}};
      problem->radars.push_back(radar);
    }
    problem->faults.detection_range_m = FLAGS_detection_range_m;
  }
  return ReadRouteFile(FLAGS_route, network, RouteReadOptionsFromFlags(),
                       &problem->route, error);
}

nlohmann::ordered_json ReportExpectedBound(
    const Network& network, const std::vector<NominalRadar>& nominal,
    const ExpectedBound& bound) {
  const int width = IdColumnWidth(network);
  std::printf("%*s %11s %11s %8s %13s %10s %10s\n", width, "radar",
              "coverage_s", "detections", "rate_hz", "sigma_az_deg", "crlb_deg",
              "floor_deg");
  nlohmann::ordered_json radars = nlohmann::ordered_json::array();
  for (size_t r = 0; r < network.radars.size(); ++r) {
    const ExpectedRadarBound& b = bound.radars[r];
    const double crlb_deg = RadToDeg(b.azimuth_bias_sigma_rad);
    const double floor_deg = RadToDeg(b.floor_rad);
    std::printf("%*s %11.1f %11d %8.3f %13.3f %10.5f %10.5f\n", width,
                network.radars[r].id.c_str(), b.coverage_s, b.detections,
                nominal[r].scan_rate_hz, RadToDeg(nominal[r].azimuth_sigma_rad),
                crlb_deg, floor_deg);
    radars.push_back(
        {{"radar_id", network.radars[r].id},
         {"coverage_s", b.coverage_s},
         {"detections", b.detections},
         {"scan_rate_hz", nominal[r].scan_rate_hz},
         {"azimuth_sigma_deg", RadToDeg(nominal[r].azimuth_sigma_rad)},
         {"range_sigma_m", nominal[r].range_sigma_m},
         {"crlb_deg", JsonNumberOrNull(crlb_deg)},
         {"floor_deg", JsonNumberOrNull(floor_deg)}});
  }
  if (bound.singular)
    std::fprintf(stderr, "radarcal: warning: the information is singular\n");
  return radars;
}

}  // namespace radarcal::cli
