// Synthetic calibration flights. Each radar scans at its own rate with its own
// random phase; each detection is of the drone's true position at that
// detection's own time, with v = p(t) - antenna and b = atan2(v.east, v.north):
//   range     = |v| + range_bias + range_sigma * T_range            (slant, 3D)
//   azimuth   = az'(v) + azimuth_bias + azimuth_sigma * T_azimuth
//               + a1 cos b + b1 sin b + a2 cos 2b + b2 sin 2b + k |v|
//                                                           in [0, 2 pi)
//   elevation = el'(v) + elevation_sigma * N(0, 1)               (3D radars)
//   stamp     = t + time_offset
// az', el': azimuth and elevation in the (tilted) antenna frame; T: N(0, 1) or
// Student-t N(0, 1) / sqrt(V / dof). Faults (detection range, minimum radial
// speed, detection probability, clutter) then remove or corrupt detections.
// Every scan draws the same random numbers whether or not a fault is on, so
// switching a fault on changes only the samples it acts on. Each radar has
// three streams: the first (index i + 1) holds everything the first problems
// used, the second (index kSecondStreamOffset + i + 1) the per-radar draws
// added since, the third (index kScanStreamOffset + i + 1) seeds one generator
// per scan for the per-scan draws added since; so no stream's numbers ever move
// when another grows (problems/README.md gives every order).
#ifndef RADARCAL_SIM_SIMULATOR_H_
#define RADARCAL_SIM_SIMULATOR_H_

#include <cstdint>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/sim/problem.h"
#include "radarcal/sim/route.h"

namespace radarcal {

// Stream index offsets of each radar's second (per-radar) and third (per-scan)
// random streams.
inline constexpr std::uint64_t kSecondStreamOffset = 0x10000;
inline constexpr std::uint64_t kScanStreamOffset = 0x20000;

struct SimulateOptions {
  // Write the drawn noise sigmas into the network (an operator who knows them);
  // by default the network carries none and the batch estimator estimates them
  // (or, with faults.stated_sigma_scale, wrong ones). This option wins over the
  // problem's stated_sigma_scale.
  bool write_sigmas = false;
};

struct SimulatedFlight {
  FlightLog log;
  SimulationTruth truth;
  FlightPath path;
  // Per row of log.measurements: replaced by an outlier.
  std::vector<bool> clutter;
  // Scenes (sim/scene.h): per row, the object it is a detection of (0: the
  // friend drone, k >= 1: object k), and each object's label ("friend",
  // the scene target's label, "false_track"). Empty without a scene.
  std::vector<int> object;
  std::vector<std::string> object_labels;
};

// Simulates one flight of `problem` from `seed`. Fails only when the route is
// invalid.
bool Simulate(const Problem& problem, std::uint64_t seed,
              const SimulateOptions& options, SimulatedFlight* flight,
              std::string* error);

// Appends radar `index`'s detections of a target that flies `path` starting
// at flight time `start_s` (scans of the radar's schedule within the target's
// life and the flight's [0, flight_end_s]), drawn from `stream_seed` alone.
void ScanTarget(const ProblemRadar& radar, int index, const RadarTruth& truth,
                const FlightPath& path, double start_s, double flight_end_s,
                const FaultModel& faults, std::uint64_t stream_seed,
                std::vector<Measurement>* rows);

// Adds the problem's scene to a simulated flight (simulator_scene.cc): the
// other targets' and false tracks' detections, and every row's track id.
// Simulate calls it when the problem has a scene.
void AddScene(const Problem& problem, std::uint64_t seed,
              SimulatedFlight* flight);

// Azimuth (clockwise from the antenna's north) and elevation of the line of
// sight `line_of_sight_enu` as an antenna measures them whose up axis leans by
// `tilt_rad` toward the azimuth `tilt_direction_rad`: its frame is ENU rotated
// by the tilt about the horizontal axis perpendicular to the lean (no twist).
// To first order: azimuth += tilt tan(E) sin(b - d), elevation += tilt cos(b -
// d).
void TiltedAzimuthElevation(const Eigen::Vector3d& line_of_sight_enu,
                            double tilt_rad, double tilt_direction_rad,
                            double* azimuth_rad, double* elevation_rad);

// The sample interval (s) of trajectory_truth.csv unless simulate's
// --trajectory_step_s asks for another.
inline constexpr double kTrajectoryStepS = 1.0;

// The true path sampled every `step_s` seconds (and at the end of the flight).
std::vector<TrajectorySample> SampleTruePath(const FlightPath& path,
                                             double step_s);

}  // namespace radarcal

#endif  // RADARCAL_SIM_SIMULATOR_H_
