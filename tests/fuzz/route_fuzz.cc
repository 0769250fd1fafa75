// libFuzzer harness of the route input of `crlb --route` and `simulate
// --route` (ParseRouteText): the first byte picks the format (even: route.csv,
// odd: a QGroundControl mission.plan), the rest is the file, read against a
// fixed network with an origin. Any bytes give a route that builds a flight
// path with finite waypoints, speed and heights, or one error line naming the
// input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "radarcal/plan/route_files.h"
#include "radarcal/sim/route.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  if (size == 0) return 0;
  static const Network network = [] {
    Network n = FuzzSquareNetwork();
    n.origin = GeodeticPoint{54.3520, 18.6466, 0.0};
    return n;
  }();
  const std::string name = (data[0] & 1) ? "mission.plan" : "route.csv";
  Route route;
  std::string error;
  const bool ok = ParseRouteText(
      std::string(reinterpret_cast<const char*>(data) + 1, size - 1), name,
      network, RouteReadOptions(), &route, &error);
  CheckOutcome(ok, error, name);
  if (!ok) return 0;
  FuzzAssert(route.waypoints_enu_m.size() >= 2, "fewer than 2 waypoints");
  for (const Eigen::Vector2d& w : route.waypoints_enu_m)
    FuzzAssert(w.allFinite(), "waypoint not finite");
  for (double h : route.heights_m) FuzzAssert(std::isfinite(h), "height");
  FuzzAssert(std::isfinite(route.speed_mps) && route.speed_mps > 0.0,
             "speed not positive and finite");
  FlightPath path;
  std::string why;
  FuzzAssert(FlightPath::FromRoute(route, &path, &why),
             "accepted a route that builds no flight path", why);
  FuzzAssert(std::isfinite(path.duration_s()), "duration not finite");
  return 0;
}
