// radarcal apply: the measurements with every azimuth corrected by its radar's
// correction (Eq. 24), all other columns unchanged, rows in file order.
#include <cmath>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"

DEFINE_string(calibration, "",
              "apply: calibration.json written by radarcal calibrate");
DEFINE_string(output, "", "apply: the corrected measurements CSV to write");

namespace radarcal::cli {

int RunApply() {
  if (const int code =
          RequireFlags("apply", {"calibration", "measurements", "output"});
      code != kExitOk) {
    return code;
  }
  std::vector<Calibration> results;
  std::string error;
  if (!ReadCalibrations(FLAGS_calibration, &results, &error))
    return BadInput(error);
  const Calibration* chosen = nullptr;
  std::string available;
  for (const Calibration& c : results) {
    available += (available.empty() ? "" : ", ") + c.estimator;
    if (c.estimator == FLAGS_estimator) chosen = &c;
  }
  if (chosen == nullptr) {
    return BadInput(FLAGS_calibration + ":0: no result for estimator '" +
                    FLAGS_estimator + "' (available: " + available +
                    "); choose one with --estimator");
  }
  if (!chosen->IsUsable()) {
    return BadInput(
        FLAGS_calibration + ":0: the " + chosen->estimator +
        " result has status failed; there are no corrections to apply");
  }
  // Radars without a correction are left out, so their rows fail as unknown
  // ids.
  Network network;
  std::vector<RadarCalibration> corrections;
  for (const RadarCalibration& r : chosen->radars) {
    if (!std::isfinite(r.azimuth_correction_rad)) continue;
    RadarSite site;
    site.id = r.id;
    network.radars.push_back(site);
    corrections.push_back(r);
  }
  std::vector<Measurement> measurements;
  if (!ReadMeasurements(FLAGS_measurements, network, &measurements, &error,
                        1)) {
    return BadInput(error + " [radars with a correction in " +
                    FLAGS_calibration + "]");
  }
  CsvTable table;
  if (!ReadCsv(FLAGS_measurements, &table, &error)) return BadInput(error);
  if (!WriteFileAtomically(
          FLAGS_output, CorrectedMeasurementsCsv(table, network, corrections),
          &error)) {
    return BadInput(error);
  }
  std::printf("applied %s corrections to %zu rows -> %s\n",
              chosen->estimator.c_str(), measurements.size(),
              FLAGS_output.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
