// Flags of the route commands (crlb --route, plan, simulate --route): the
// route file, the drone's speed, height and turns, and the nominal radars
// where network.json does not state them.
#ifndef RADARCAL_TOOLS_ROUTE_FLAGS_H_
#define RADARCAL_TOOLS_ROUTE_FLAGS_H_

#include <gflags/gflags.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/plan/expected_bound.h"
#include "radarcal/plan/route_files.h"
#include "radarcal/sim/problem.h"

DECLARE_string(route);
DECLARE_double(speed_mps);
DECLARE_double(height_m);
DECLARE_double(min_turn_radius_m);
DECLARE_double(detection_range_m);
DECLARE_double(scan_rate_hz);
DECLARE_double(azimuth_sigma_deg);
DECLARE_double(range_sigma_m);

namespace radarcal::cli {

// The flag names, for the command tables.
extern const std::vector<std::string> kNominalRadarFlags;
extern const std::vector<std::string> kRouteShapeFlags;

// Each radar's nominal sigmas (network.json's where stated, else the flags),
// scan rate and detection range (flags); false on a bad flag value.
bool NominalFromFlags(const Network& network, std::vector<NominalRadar>* out,
                      std::string* why);

// What --speed_mps, --height_m and --min_turn_radius_m override in a route
// file (a flag left at its default NaN keeps the file's value).
RouteReadOptions RouteReadOptionsFromFlags();

// The problem simulate and study fly for --route: --problem with its route
// replaced, or --network with each radar's nominal sensor fixed (flags for
// what it does not state) and a bias uniform in +-15 deg.
bool ProblemForRoute(Problem* problem, std::string* error);

// Prints the per-radar table of an expected bound and returns it as JSON
// (radars: id, coverage_s, detections, scan_rate_hz, azimuth_sigma_deg,
// crlb_deg, floor_deg).
nlohmann::ordered_json ReportExpectedBound(
    const Network& network, const std::vector<NominalRadar>& nominal,
    const ExpectedBound& bound);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_ROUTE_FLAGS_H_
