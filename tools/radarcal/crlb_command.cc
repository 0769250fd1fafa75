// radarcal crlb: the Cramer-Rao lower bound of each radar's bias, under the
// batch estimator's model: at the truth of a simulated problem flight, or at
// the batch estimate of a logged flight.
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "output_folder.h"
#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/crlb.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/json.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/schema.h"
#include "radarcal/study/simulated_crlb.h"
#include "report.h"
#include "route_flags.h"

DECLARE_bool(expected);
#include "telemetry_flags.h"

namespace radarcal::cli {
namespace {

// `height_model`: the bound's drone height model ("" for 3D radars).
int Report(const std::string& source, const Network& network,
           const std::vector<int>& counts,
           const std::vector<double>& azimuth_sigma_rad,
           const std::string& height_model, const CrlbResult& bound) {
  const int width = IdColumnWidth(network);
  std::printf(
      "Cramer-Rao bound of each radar's azimuth bias (%s)\n%*s %12s %14s "
      "%12s\n",
      source.c_str(), width, "radar", "detections", "sigma_az_deg", "crlb_deg");
  nlohmann::ordered_json json;
  json["schema_version"] = kSchemaVersion;
  json["source"] = source;
  json["singular"] = bound.singular;
  if (!height_model.empty()) json["height_model"] = height_model;
  json["radars"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < network.radars.size(); ++r) {
    const double crlb_deg = RadToDeg(bound.azimuth_bias_sigma_rad[r]);
    std::printf("%*s %12d %14.3f %12.5f\n", width, network.radars[r].id.c_str(),
                counts[r], RadToDeg(azimuth_sigma_rad[r]), crlb_deg);
    nlohmann::ordered_json entry = {
        {"radar_id", network.radars[r].id},
        {"crlb_deg", JsonNumberOrNull(crlb_deg)},
        {"detections", counts[r]},
        {"azimuth_sigma_deg",
         JsonNumberOrNull(RadToDeg(azimuth_sigma_rad[r]))}};
    if (std::isfinite(bound.range_bias_sigma_m[r])) {
      entry["range_bias_crlb_m"] = bound.range_bias_sigma_m[r];
    }
    if (std::isfinite(bound.time_offset_sigma_s[r])) {
      entry["time_offset_crlb_s"] = bound.time_offset_sigma_s[r];
    }
    for (int k = 0; k < kNumAzimuthTerms; ++k) {
      const double sigma = bound.azimuth_term_sigmas[r][k];
      if (!std::isfinite(sigma)) continue;
      entry[std::string(AzimuthTermName(k)) + "_crlb_" + AzimuthTermUnit(k)] =
          sigma * AzimuthTermUnitScale(k);
    }
    json["radars"].push_back(entry);
  }
  if (bound.singular)
    std::fprintf(stderr, "radarcal: warning: the information is singular\n");
  if (FLAGS_output_dir.empty()) return kExitOk;
  std::string error;
  OutputFolder out(FLAGS_output_dir);
  if (!out.Write("crlb.json", json.dump(2) + "\n", &error)) {
    return BadInput(error);
  }
  out.Commit();
  return kExitOk;
}

}  // namespace

int RunCrlb() {
  if (!FLAGS_route.empty() || FLAGS_expected) return RunExpectedCrlb();
  const bool from_log = !FLAGS_network.empty() || !FLAGS_measurements.empty();
  if (from_log && (FLAGS_network.empty() || FLAGS_measurements.empty())) {
    return BadInput(
        "crlb: give --network and --measurements together (a logged flight)");
  }
  if (from_log && !FLAGS_problem.empty()) {
    return BadInput(
        "crlb: give either --problem (a simulated flight) or --network and "
        "--measurements (a logged flight), not both");
  }
  BatchOptions options;
  std::string error;
  if (!BatchOptionsFromFlags(&options, &error))
    return BadInput("crlb: " + error);
  if (from_log) {
    FlightLog log;
    if (!ReadFlightLog(FLAGS_network, FLAGS_measurements, &log, &error,
                       RadarsNeededFromFlags()))
      return BadInput(error);
    if (!FilterTrack(FLAGS_track_id, &log, &error) ||
        !ReadDroneLogFromFlags(&log, &error)) {
      return BadInput(error);
    }
    const BatchResult result = CalibrateBatch(log, options);
    if (!result.calibration.IsUsable()) {
      std::fprintf(
          stderr,
          "crlb: the batch estimate failed (%s); no bound at the estimate\n",
          result.calibration.message.c_str());
      return kExitEstimationFailed;
    }
    std::vector<double> sigma;
    for (const RadarCalibration& r : result.calibration.radars) {
      sigma.push_back(r.azimuth_sigma_rad);
    }
    const BatchModel fitted = FittedModel(options.model, result.calibration);
    return Report("logged flight, at the batch estimate", log.network,
                  log.CountPerRadar(), sigma,
                  log.HasElevation() ? "" : HeightModelName(fitted),
                  CrlbAtEstimate(log, fitted, result));
  }
  std::string path;
  Problem problem;
  SimulatedFlight flight;
  if (!ProblemPathFromFlags(&path, &error) ||
      !ReadProblem(path, &problem, &error)) {
    return BadInput(error);
  }
  if (!Simulate(problem, FLAGS_seed, SimulateOptions(), &flight, &error)) {
    return BadInput(InputError(path, 0, error));
  }
  std::vector<double> sigma;
  for (const RadarTruth& r : flight.truth.radars)
    sigma.push_back(r.azimuth_sigma_rad);
  return Report(
      problem.name + " seed " + std::to_string(FLAGS_seed) + ", at the truth",
      flight.log.network, flight.log.CountPerRadar(), sigma,
      flight.log.HasElevation() ? "" : HeightModelName(options.model),
      CrlbAtTruth(flight, options.model));
}

}  // namespace radarcal::cli
