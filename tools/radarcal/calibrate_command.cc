// radarcal calibrate: every radar's azimuth correction from a flight log, by
// the batch estimator, the paper's epoch_average, or both; writes
// calibration.json, trajectory.csv and residuals.csv and prints a per-radar
// table.
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "friend_flags.h"
#include "output_folder.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/tables_io.h"
#include "report.h"
#include "telemetry_flags.h"

DEFINE_bool(epoch_deltas, false,
            "calibrate: also write epoch_average's per-epoch deltas "
            "to epoch_deltas.csv");

namespace radarcal::cli {

int RunCalibrate() {
  if (const int code =
          RequireFlags("calibrate", {"network", "measurements", "output_dir"});
      code != kExitOk) {
    return code;
  }
  const bool run_batch =
      FLAGS_estimator == "batch" || FLAGS_estimator == "both";
  const bool run_baseline =
      FLAGS_estimator == "epoch_average" || FLAGS_estimator == "both";
  if (!run_batch && !run_baseline) {
    return BadInput(
        "calibrate: --estimator must be batch, epoch_average or both, got '" +
        FLAGS_estimator + "'");
  }
  FlightLog log;
  std::string error;
  if (!ReadFlightLog(FLAGS_network, FLAGS_measurements, &log, &error,
                     RadarsNeededFromFlags()))
    return BadInput(error);
  if (!FilterTrack(FLAGS_track_id, &log, &error) ||
      !ReadDroneLogFromFlags(&log, &error)) {
    return BadInput(error);
  }
  BatchOptions batch_options;
  EpochAverageOptions baseline_options;
  if ((run_batch && !BatchOptionsFromFlags(&batch_options, &error)) ||
      (run_baseline && !EpochAverageOptionsFromFlags(
                           log.network, kNaN, &baseline_options, &error))) {
    return BadInput("calibrate: " + error);
  }
  OutputFolder out(FLAGS_output_dir);
  if (!out.CheckUsable(&error)) return BadInput(error);
  std::vector<std::string> association_warnings;
  if (const int code =
          SelectFriend(batch_options, &log, &out, &association_warnings);
      code != kExitOk) {
    return code;
  }

  std::vector<Calibration> results;
  BatchResult batch;
  EpochAverageResult baseline;
  if (run_batch) {
    batch = CalibrateBatch(log, batch_options);
    results.push_back(batch.calibration);
  }
  if (run_baseline) {
    baseline = CalibrateEpochAverage(log, baseline_options);
    results.push_back(baseline.calibration);
  }
  for (Calibration& c : results) {
    c.warnings.insert(c.warnings.end(), association_warnings.begin(),
                      association_warnings.end());
  }
  bool ok = out.Write("calibration.json",
                      CalibrationsToJson(log.network, results), &error);
  // residuals.csv: every usable estimator's rows, batch's first.
  std::string residuals;
  if (run_batch && batch.calibration.IsUsable()) {
    ok = ok &&
         out.Write("trajectory.csv", TrajectoryToCsv(batch.trajectory), &error);
    residuals = ResidualsToCsv(log, "batch", batch.residuals);
  }
  if (run_baseline && baseline.calibration.IsUsable()) {
    residuals +=
        ResidualsToCsv(log, "epoch_average",
                       EpochAverageResiduals(log, baseline_options, baseline),
                       residuals.empty());
  }
  if (ok && !residuals.empty())
    ok = out.Write("residuals.csv", residuals, &error);
  if (ok && run_baseline && FLAGS_epoch_deltas) {
    ok = out.Write("epoch_deltas.csv",
                   EpochDeltasToCsv(log.network, baseline.epochs), &error);
  }
  if (!ok) return BadInput(error);
  out.Commit();
  std::printf("%s", CalibrationTable(log.network, results, nullptr).c_str());
  std::fflush(stdout);
  std::fprintf(stderr, "%s", CalibrationWarnings(results).c_str());
  return ExitCodeOf(results);
}

}  // namespace radarcal::cli
