// radarcal plan: the shortest calibration flight that reaches a target bound
// on every radar's azimuth bias (plan/planner.h), written as route.csv,
// mission.plan (QGroundControl), route.kml, plan.json (the predicted bound per
// radar, flight time, floor, why the route has its shape) and problem.json
// (the network and the planned route as a problem file, for simulate and
// study). The radars and their nominal sigmas and rates come from --network
// (and the flags) or from --problem (the root mean square of its draws).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "output_folder.h"
#include "radarcal/core/angles.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/json.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/schema.h"
#include "radarcal/plan/planner.h"
#include "radarcal/plan/route_files.h"
#include "radarcal/sim/problem.h"
#include "route_flags.h"

DEFINE_double(target_sigma_deg, NAN,
              "plan: the bound (1 sigma, deg) every radar's azimuth bias must "
              "reach");
DEFINE_string(takeoff, "",
              "plan: take-off point lat_deg,lon_deg (default: the network "
              "origin)");
DEFINE_string(keep_out, "",
              "plan: GeoJSON of polygons the drone must not enter");
DEFINE_double(max_flight_s, 3600.0,
              "plan: longest acceptable flight (s); a longer plan is refused");

namespace radarcal::cli {
namespace {

struct PlanInputs {
  Network network;
  std::vector<NominalRadar> nominal;
  nlohmann::ordered_json problem;  // problem.json without its route
};

// A problem file of the network with its nominal sensors fixed, each radar's
// bias uniform in +-15 deg.
nlohmann::ordered_json ProblemOfNetwork(const PlanInputs& in) {
  nlohmann::ordered_json p;
  p["name"] = "planned";
  p["description"] =
      "A network and its planned calibration route (radarcal plan).";
  if (in.network.origin) {
    p["origin"] = {{"lat_deg", in.network.origin->lat_deg},
                   {"lon_deg", in.network.origin->lon_deg},
                   {"height_m", in.network.origin->height_m}};
  }
  p["radars"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < in.network.radars.size(); ++r) {
    const RadarSite& site = in.network.radars[r];
    const NominalRadar& n = in.nominal[r];
    p["radars"].push_back(
        {{"id", site.id},
         {"east_m", site.position_enu_m.x()},
         {"north_m", site.position_enu_m.y()},
         {"up_m", site.position_enu_m.z()},
         {"sensor",
          {{"range_sigma_m", n.range_sigma_m},
           {"azimuth_sigma_deg", RadToDeg(n.azimuth_sigma_rad)},
           {"scan_rate_hz", n.scan_rate_hz}}}});
  }
  p["sensor"] = {{"azimuth_bias_deg", {{"uniform", {-15, 15}}}}};
  if (in.nominal[0].detection_range_m > 0.0)
    p["faults"] = {{"detection_range_m", in.nominal[0].detection_range_m}};
  return p;
}

bool LoadPlanInputs(PlanInputs* in, std::string* error) {
  if (FLAGS_problem.empty() == FLAGS_network.empty()) {
    *error =
        "plan: give --network (nominal sensors from it and the flags) or "
        "--problem (its drawn sensors)";
    return false;
  }
  if (!FLAGS_problem.empty()) {
    Problem problem;
    if (!ReadProblem(FLAGS_problem, &problem, error)) return false;
    in->network = NetworkOfProblem(problem);
    in->nominal = NominalFromProblem(problem);
    nlohmann::json raw;
    if (!ReadJsonFile(FLAGS_problem, &raw, error)) return false;
    in->problem = nlohmann::ordered_json::parse(raw.dump());
    in->problem["name"] = problem.name + "_planned";
    return true;
  }
  if (!ReadNetwork(FLAGS_network, &in->network, error) ||
      !NominalFromFlags(in->network, &in->nominal, error))
    return false;
  in->problem = ProblemOfNetwork(*in);
  return true;
}

// "lat,lon" of --takeoff as ENU about the origin.
bool ParseTakeoff(const Network& network, Eigen::Vector2d* enu,
                  std::string* error) {
  *enu = Eigen::Vector2d::Zero();
  if (FLAGS_takeoff.empty()) return true;
  const size_t comma = FLAGS_takeoff.find(',');
  double lat = 0.0, lon = 0.0;
  if (comma == std::string::npos ||
      !ParseFiniteDouble(FLAGS_takeoff.substr(0, comma), &lat) ||
      !ParseFiniteDouble(FLAGS_takeoff.substr(comma + 1), &lon) ||
      std::abs(lat) > 90.0 || std::abs(lon) > 180.0) {
    *error = "plan: --takeoff must be lat_deg,lon_deg, got '" +
             Printable(FLAGS_takeoff) + "'";
    return false;
  }
  if (!network.origin) {
    *error = "plan: --takeoff needs the network's origin";
    return false;
  }
  *enu = LocalFrame(*network.origin).ToEnu({lat, lon, 0.0}).head<2>();
  return true;
}

bool PlanOptionsFromFlags(const Network& network, PlanOptions* options,
                          std::string* error) {
  BatchOptions batch;
  if (!BatchOptionsFromFlags(&batch, error)) return false;
  options->model = batch.model;
  options->target_sigma_rad = DegToRad(FLAGS_target_sigma_deg);
  options->speed_mps = std::isfinite(FLAGS_speed_mps) ? FLAGS_speed_mps : 10.0;
  options->height_m = std::isfinite(FLAGS_height_m) ? FLAGS_height_m : 20.0;
  options->turn_radius_m = FLAGS_min_turn_radius_m;
  options->max_flight_s = FLAGS_max_flight_s;
  if (!ParseTakeoff(network, &options->takeoff_enu_m, error)) return false;
  if (!FLAGS_keep_out.empty()) {
    if (!network.origin) {
      *error = "plan: --keep_out needs the network's origin";
      return false;
    }
    if (!ReadKeepOutGeoJson(FLAGS_keep_out, *network.origin,
                            &options->keep_out_enu_m, error))
      return false;
  }
  if (!options->Check(error)) {
    *error = "plan: " + *error;
    return false;
  }
  return true;
}

nlohmann::ordered_json PlanJson(const PlanInputs& in, const PlanOptions& o,
                                const Plan& plan) {
  nlohmann::ordered_json j;
  j["schema_version"] = kSchemaVersion;
  j["target_sigma_deg"] = RadToDeg(o.target_sigma_rad);
  j["flight_s"] = plan.flight_s;
  j["floor_s"] = plan.floor_s;
  j["transit_s"] = plan.transit_s;
  j["flight_over_floor_plus_transit"] =
      plan.flight_s / (plan.floor_s + plan.transit_s);
  j["speed_mps"] = o.speed_mps;
  j["height_m"] = o.height_m;
  j["turn_radius_m"] = o.turn_radius_m;
  j["takeoff_enu_m"] = {o.takeoff_enu_m.x(), o.takeoff_enu_m.y()};
  j["clusters"] = nlohmann::ordered_json::array();
  for (const PlanCluster& c : plan.clusters) {
    nlohmann::ordered_json ids = nlohmann::ordered_json::array(),
                           owned = nlohmann::ordered_json::array();
    for (int r : c.radars) ids.push_back(in.network.radars[r].id);
    for (int r : c.owned) owned.push_back(in.network.radars[r].id);
    j["clusters"].push_back(
        {{"radars", ids},
         {"planned_for", owned},
         {"shape", c.shape},
         {"centre_enu_m", {c.centre_enu_m.x(), c.centre_enu_m.y()}},
         {"loop_s", c.loop_s},
         {"time_s", c.time_s}});
  }
  j["why"] = plan.reasons;
  j["radars"] = ReportExpectedBound(in.network, in.nominal, plan.bound);
  for (size_t r = 0; r < in.network.radars.size(); ++r) {
    const RadarSite& s = in.network.radars[r];
    j["radars"][r]["east_m"] = s.position_enu_m.x();
    j["radars"][r]["north_m"] = s.position_enu_m.y();
    j["radars"][r]["detection_range_m"] = in.nominal[r].detection_range_m;
  }
  return j;
}

}  // namespace

int RunPlan() {
  if (const int code = RequireFlags("plan", {"output_dir"}); code != kExitOk)
    return code;
  if (!(FLAGS_target_sigma_deg > 0.0 && FLAGS_target_sigma_deg <= 45.0))
    return BadInput("plan: --target_sigma_deg must be in (0, 45]");
  PlanInputs in;
  PlanOptions options;
  std::string error;
  if (!LoadPlanInputs(&in, &error) ||
      !PlanOptionsFromFlags(in.network, &options, &error))
    return BadInput(error);
  OutputFolder out(FLAGS_output_dir);
  if (!out.CheckUsable(&error)) return BadInput(error);
  const auto start = std::chrono::steady_clock::now();
  const Plan plan = PlanCalibrationFlight(in.network, in.nominal, options);
  const double planning_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  if (plan.status != PlanStatus::kOk) return BadInput("plan: " + plan.message);
  std::printf("%s; planned in %.2f s\n", plan.message.c_str(), planning_s);
  FlightPath path;
  if (!FlightPath::FromRoute(plan.route, &path, &error))
    return BadInput("plan: internal: " + error);
  nlohmann::ordered_json json = PlanJson(in, options, plan);
  json["planning_s"] = planning_s;
  nlohmann::ordered_json problem = in.problem;
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
  for (const Eigen::Vector2d& w : plan.route.waypoints_enu_m)
    waypoints.push_back(
        {std::round(w.x() * 100) / 100, std::round(w.y() * 100) / 100});
  problem["route"] = {{"comment", plan.reasons.empty() ? "" : plan.reasons[0]},
                      {"waypoints_enu_m", waypoints},
                      {"speed_mps", options.speed_mps},
                      {"height_m", options.height_m},
                      {"turn_radius_m", options.turn_radius_m}};
  bool ok = out.Write("plan.json", json.dump(2) + "\n", &error) &&
            out.Write("route.csv",
                      RouteCsv(plan.route, path, in.network.origin), &error) &&
            out.Write("problem.json", problem.dump(2) + "\n", &error);
  if (ok && in.network.origin) {
    const Eigen::Vector3d home(options.takeoff_enu_m.x(),
                               options.takeoff_enu_m.y(), 0.0);
    ok = out.Write("mission.plan",
                   MissionPlanJson(plan.route, *in.network.origin, home),
                   &error) &&
         out.Write("route.kml", RouteKml(path, in.network, *in.network.origin),
                   &error);
  } else if (ok) {
    std::printf(
        "note: the network has no origin: no mission.plan or route.kml "
        "(WGS-84)\n");
  }
  if (!ok) return BadInput(error);
  out.Commit();
  std::printf("-> %s\n", FLAGS_output_dir.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
