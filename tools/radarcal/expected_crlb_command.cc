// radarcal crlb --route / --expected: the expected Cramer-Rao bound of a route
// before it is flown (plan/expected_bound.h): nominal sigmas and scan rates,
// no seed. The radars and their nominal values come from --network (and the
// flags for what it does not state) or from --problem (the root mean square
// of its drawn sensors); the route from --route or the problem's own.
#include <cmath>
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "output_folder.h"
#include "radarcal/io/network_io.h"
#include "radarcal/sim/problem.h"
#include "route_flags.h"

DEFINE_bool(expected, false,
            "crlb: the expected bound of a route (no seed): --problem's own "
            "route unless --route gives one");

namespace radarcal::cli {
namespace {

// The radars, their nominal values and the route from the flags.
bool LoadRouteInputs(Network* network, std::vector<NominalRadar>* nominal,
                     Route* route, std::string* source, std::string* error) {
  const RouteReadOptions read = RouteReadOptionsFromFlags();
  if (!FLAGS_problem.empty()) {
    Problem problem;
    if (!ReadProblem(FLAGS_problem, &problem, error)) return false;
    *network = NetworkOfProblem(problem);
    *nominal = NominalFromProblem(problem);
    *route = problem.route;
    *source = problem.name + ", root mean square over its drawn sensors";
    if (std::isfinite(read.speed_mps)) route->speed_mps = read.speed_mps;
    if (std::isfinite(read.height_m)) {
      route->height_m = read.height_m;
      route->heights_m.clear();
    }
  } else {
    if (!ReadNetwork(FLAGS_network, network, error)) return false;
    if (!NominalFromFlags(*network, nominal, error)) return false;
    *source = "nominal sigmas and scan rates";
  }
  if (!FLAGS_route.empty() &&
      !ReadRouteFile(FLAGS_route, *network, read, route, error)) {
    return false;
  }
  return true;
}

}  // namespace

int RunExpectedCrlb() {
  if (FLAGS_problem.empty() == FLAGS_network.empty()) {
    return BadInput(
        "crlb: an expected bound needs --network (with --route) or --problem");
  }
  if (FLAGS_problem.empty() && FLAGS_route.empty())
    return BadInput("crlb: --network needs --route for an expected bound");
  if (!FLAGS_measurements.empty())
    return BadInput("crlb: --measurements is for a logged flight, not --route");
  BatchOptions options;
  std::string error;
  if (!BatchOptionsFromFlags(&options, &error))
    return BadInput("crlb: " + error);
  Network network;
  std::vector<NominalRadar> nominal;
  Route route;
  std::string source;
  if (!LoadRouteInputs(&network, &nominal, &route, &source, &error))
    return BadInput(error);
  FlightPath path;
  if (!FlightPath::FromRoute(route, &path, &error))
    return BadInput((FLAGS_route.empty() ? FLAGS_problem : FLAGS_route) +
                    ":0: " + error);
  const ExpectedBound bound =
      ComputeExpectedBound(network, nominal, path, options.model);
  std::printf(
      "expected Cramer-Rao bound of each radar's azimuth bias (%s), %.1f s "
      "flight, %.0f m\n",
      source.c_str(), path.duration_s(), path.length_m());
  nlohmann::ordered_json json;
  json["source"] = "expected: " + source;
  json["flight_s"] = path.duration_s();
  json["length_m"] = path.length_m();
  json["singular"] = bound.singular;
  json["radars"] = ReportExpectedBound(network, nominal, bound);
  if (FLAGS_output_dir.empty()) return kExitOk;
  OutputFolder out(FLAGS_output_dir);
  if (!out.Write("crlb.json", json.dump(2) + "\n", &error))
    return BadInput(error);
  out.Commit();
  return kExitOk;
}

}  // namespace radarcal::cli
