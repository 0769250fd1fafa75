// radarcal demo (README's first command): simulates the bundled paper 4-radar
// flight, calibrates it with both estimators and prints each correction next to
// the truth.
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "report.h"

namespace radarcal::cli {

int RunDemo() {
  std::string path, error;
  if (!ProblemPathFromFlags(&path, &error)) return BadInput("demo: " + error);
  Problem problem;
  SimulatedFlight flight;
  if (!ReadProblem(path, &problem, &error)) return BadInput(error);
  if (!Simulate(problem, FLAGS_seed, SimulateOptions(), &flight, &error)) {
    return BadInput(path + ": " + error);
  }
  BatchOptions batch_options;
  EpochAverageOptions baseline_options;
  if (!BatchOptionsFromFlags(&batch_options, &error) ||
      !EpochAverageOptionsFromFlags(flight.log.network,
                                    flight.truth.target_height_m,
                                    &baseline_options, &error)) {
    return BadInput("demo: " + error);
  }
  std::printf(
      "radarcal demo: %s (seed %llu), %zu radars, %.0f s flight, %zu "
      "measurements\n"
      "%s\n\n",
      problem.name.c_str(), static_cast<unsigned long long>(FLAGS_seed),
      flight.log.network.radars.size(), flight.truth.flight_duration_s,
      flight.log.measurements.size(), problem.description.c_str());
  const std::vector<Calibration> results = {
      CalibrateBatch(flight.log, batch_options).calibration,
      CalibrateEpochAverage(flight.log, baseline_options).calibration};
  const std::vector<double> bound =
      CrlbAtTruth(flight, batch_options.model).azimuth_bias_sigma_rad;
  std::printf(
      "%s", CalibrationTable(flight.log.network, results, &flight.truth, &bound)
                .c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "%s", CalibrationWarnings(results).c_str());
  if (!FLAGS_output_dir.empty()) {
    OutputFolder out(FLAGS_output_dir);
    if (!WriteSimulatedFlight(flight, kTrajectoryStepS, &out, &error) ||
        !out.Write("calibration.json",
                   CalibrationsToJson(flight.log.network, results), &error)) {
      return BadInput(error);
    }
    out.Commit();
  }
  return ExitCodeOf(results);
}

}  // namespace radarcal::cli
