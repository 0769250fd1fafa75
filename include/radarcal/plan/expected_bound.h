// The expected Cramer-Rao bound of a route before it is flown. Each radar
// scans at its nominal rate (phase: half a scan interval) and detects the
// drone whenever its slant range is within the detection range; the noise-free
// detections form a flight log whose Fisher information is that of the batch
// model (crlb.h) evaluated on the planned path. The information of Gaussian
// noise does not depend on the noise values, so this is the expected
// information of any flight of the route with those sigmas and rates: no seed.
// Every term of the batch model (and any term added to it later) enters the
// bound through ComputeCrlb. The floor sigma_A / sqrt(N), N the radar's
// detections, is the bound with the drone's position known exactly.
#ifndef RADARCAL_PLAN_EXPECTED_BOUND_H_
#define RADARCAL_PLAN_EXPECTED_BOUND_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"
#include "radarcal/sim/problem.h"
#include "radarcal/sim/route.h"

namespace radarcal {

// What a radar is expected to deliver (nominal values, not draws).
struct NominalRadar {
  double range_sigma_m = 1.0;
  double azimuth_sigma_rad = 0.0174533;
  double scan_rate_hz = 1.0;
  double detection_range_m = 0.0;  // slant; 0: unlimited
};

// Per radar: how long it sees the drone, how often, and its expected bound.
struct ExpectedRadarBound {
  double coverage_s = 0.0;  // detections / scan rate
  int detections = 0;
  double azimuth_bias_sigma_rad = kNaN;  // the bound; NaN when singular
  double floor_rad = kNaN;               // sigma_A / sqrt(detections)
};

struct ExpectedBound {
  std::vector<ExpectedRadarBound> radars;
  bool singular = false;
  double flight_s = 0.0;
};

// Whether radar `nominal` at `site` detects a drone at `position_enu_m`.
bool InCoverage(const RadarSite& site, const NominalRadar& nominal,
                const Eigen::Vector3d& position_enu_m);

// The noise-free detections of every radar along `path` (sorted by time), 2D
// radars: slant range and azimuth, no bias.
FlightLog ExpectedLog(const Network& network,
                      const std::vector<NominalRadar>& nominal,
                      const FlightPath& path);

// The expected bound of every radar of `network` flying `path` under `model`.
ExpectedBound ComputeExpectedBound(const Network& network,
                                   const std::vector<NominalRadar>& nominal,
                                   const FlightPath& path,
                                   const BatchModel& model);

// The nominal radars of a problem whose sigmas and scan rates are drawn per
// flight: the bound scales as sigma_A / sqrt(rate), so its root mean square
// over the draws is the bound at sqrt(E[sigma^2]) and 1 / E[1 / rate]
// (range sigmas likewise by their root mean square). Detection range from
// the problem's faults.
std::vector<NominalRadar> NominalFromProblem(const Problem& problem);

// The network a problem's flights have (ids and positions, no sigmas).
Network NetworkOfProblem(const Problem& problem);

}  // namespace radarcal

#endif  // RADARCAL_PLAN_EXPECTED_BOUND_H_
