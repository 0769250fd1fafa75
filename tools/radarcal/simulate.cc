// radarcal simulate: one synthetic calibration flight of a problem file,
// written as a real log (network.json, measurements.csv) plus its truth
// (truth.json, trajectory_truth.csv). Same problem and seed give byte-identical
// files.
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/tables_io.h"
#include "radarcal/sim/simulator.h"

DEFINE_bool(write_sigmas, false,
            "simulate: put the drawn noise sigmas into network.json "
            "(by default the network carries none and batch estimates them)");

namespace radarcal::cli {

int RunSimulate() {
  if (FLAGS_output_dir.empty())
    return BadInput("simulate: --output_dir is required");
  const std::string path =
      FLAGS_problem.empty() ? DefaultProblemPath() : FLAGS_problem;
  Problem problem;
  std::string error;
  if (!ReadProblem(path, &problem, &error)) return BadInput(error);
  SimulatedFlight flight;
  SimulateOptions options;
  options.write_sigmas = FLAGS_write_sigmas;
  if (!Simulate(problem, FLAGS_seed, options, &flight, &error)) {
    return BadInput(InputError(path, 0, error));
  }
  if (flight.log.RadarsSeen() < 2) {
    return BadInput(InputError(
        path, 0, "fewer than 2 radars detect the drone in this flight"));
  }
  const std::string& dir = FLAGS_output_dir;
  OutputFolder out(dir);
  if (!WriteSimulatedFlight(flight, &out, &error)) return BadInput(error);
  out.Commit();
  const std::vector<int> counts = flight.log.CountPerRadar();
  std::printf("simulated %s, seed %llu: %.1f s flight, %zu measurements (",
              problem.name.c_str(), static_cast<unsigned long long>(FLAGS_seed),
              flight.truth.flight_duration_s, flight.log.measurements.size());
  for (size_t r = 0; r < counts.size(); ++r) {
    std::printf("%s%s %d", r ? ", " : "",
                flight.log.network.radars[r].id.c_str(), counts[r]);
  }
  std::printf(") -> %s\n", dir.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
