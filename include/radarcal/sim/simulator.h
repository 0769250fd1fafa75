// Synthetic calibration flights. Each radar scans at its own rate with its own
// random phase; each detection is of the drone's true position at that
// detection's own time:
//   range     = |p(t) - antenna| + range_bias + N(0, range_sigma)       (slant,
//   3D) azimuth   = atan2(east, north) + azimuth_bias + N(0, azimuth_sigma)  in
//   [0, 2 pi) elevation = atan2(up, horizontal) + N(0, elevation_sigma) (3D
//   radars) stamp     = t + time_offset
// Faults (detection range, minimum radial speed, detection probability,
// clutter) then remove or corrupt detections. Every scan draws the same random
// numbers whether or not a fault is on, so switching a fault on changes only
// the samples it acts on.
#ifndef RADARCAL_SIM_SIMULATOR_H_
#define RADARCAL_SIM_SIMULATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/sim/problem.h"
#include "radarcal/sim/route.h"

namespace radarcal {

struct SimulateOptions {
  // Write the drawn noise sigmas into the network (an operator who knows them);
  // by default the network carries none and the batch estimator estimates them.
  bool write_sigmas = false;
};

struct SimulatedFlight {
  FlightLog log;
  SimulationTruth truth;
  FlightPath path;
  std::vector<bool>
      clutter;  // per row of log.measurements: replaced by an outlier
};

// Simulates one flight of `problem` from `seed`. Fails only when the route is
// invalid.
bool Simulate(const Problem& problem, std::uint64_t seed,
              const SimulateOptions& options, SimulatedFlight* flight,
              std::string* error);

// The true path sampled every `step_s` seconds (and at the end of the flight).
std::vector<TrajectorySample> SampleTruePath(const FlightPath& path,
                                             double step_s);

}  // namespace radarcal

#endif  // RADARCAL_SIM_SIMULATOR_H_
