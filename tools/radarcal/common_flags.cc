// Shared flags (gflags) and their translation into estimator options.
#include "common_flags.h"

#include <algorithm>
#include <cmath>

#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/tables_io.h"

DEFINE_string(problem, "",
              "problem file (problems/*.json); default: the bundled "
              "problems/paper_4radar.json");
DEFINE_uint64(seed, 1,
              "random seed of the simulated flight (same seed, same bytes)");
DEFINE_string(output_dir, "", "folder for the outputs (created if missing)");
DEFINE_string(network, "",
              "network.json: radar ids, positions (ENU m or WGS-84), "
              "optional sigmas; for import also each radar's sapient_node_id "
              "or asterix_sac_sic and the ENU origin");
DEFINE_string(measurements, "",
              "measurements.csv: time_s,radar_id,range_m,azimuth_deg"
              "[,elevation_deg][,track_id]");
DEFINE_string(estimator, "batch", "batch | epoch_average | both");
DEFINE_string(track_id, "",
              "keep only the rows of this track_id (default: all rows)");
DEFINE_double(
    target_height_m, 0.0,
    "drone height, ENU up in metres above the network "
    "origin; when given, batch holds it fixed (else estimates it) and the "
    "baseline's known_height model uses it");

// Batch estimator.
DEFINE_double(knot_interval_s, 1.0, "batch: trajectory knot spacing, seconds");
DEFINE_double(segment_gap_s, radarcal::BatchModel().segment_gap_s,
              "batch: a gap longer than this, seconds, in which no radar sees "
              "the drone splits the trajectory into independent segments");
DEFINE_double(accel_sigma_mps2, 2.0,
              "batch: motion prior, sigma of the drone's "
              "acceleration averaged over one knot interval, m/s^2");
DEFINE_string(loss, "quad_log",
              "batch: robust loss none | huber | cauchy | quad_log "
              "(quadratic within the scale, Cauchy-like log tail beyond)");
DEFINE_double(loss_scale, 3.0,
              "batch: loss scale in sigmas of the whitened residual; "
              "beyond it a measurement counts as an outlier");
DEFINE_double(
    height_above_antennas_m, 20.0,
    "batch: prior mean of an unknown drone "
    "height (2D radars, no --target_height_m), metres above the mean antenna");
DEFINE_double(height_prior_sigma_m, 30.0,
              "batch: prior sigma of an unknown drone "
              "height, metres");
DEFINE_bool(estimate_range_bias, false,
            "batch: estimate a constant range bias per radar");
DEFINE_double(range_bias_prior_sigma_m, 10.0,
              "batch: prior sigma of a range bias, metres");
DEFINE_bool(estimate_time_offset, false,
            "batch: estimate a clock offset per radar "
            "(stamp = true time + offset); keep it below the knot interval");
DEFINE_double(time_offset_prior_sigma_s, 1.0,
              "batch: prior sigma of a clock offset, s");
DEFINE_string(linear_solver, "sparse_normal_cholesky",
              "batch: Ceres linear solver: "
              "sparse_normal_cholesky | sparse_schur | iterative_schur | cgnr "
              "| dense_qr");
DEFINE_int32(max_iterations, 100, "batch: Levenberg-Marquardt iteration cap");
DEFINE_bool(analytic_derivatives, true,
            "batch: hand-written Jacobians for 2D knots "
            "(false: Ceres autodiff; same model)");
DEFINE_int32(solver_threads, 1, "batch: Ceres threads per solve");

// Baseline (the paper's epoch_average).
DEFINE_double(max_gap_s, 2.5,
              "epoch_average: longest interval between the two "
              "measurements an epoch is interpolated from (Eq. 25), seconds");
DEFINE_double(assumed_elevation_deg, 5.0,
              "epoch_average: elevation assumed for 2D "
              "radars in Eq. (5), degrees (half the paper's 10 deg beam)");
DEFINE_string(
    baseline_height_model, "assumed_elevation",
    "epoch_average: "
    "assumed_elevation (the paper) | known_height (needs the drone height)");
DEFINE_string(approximation_radar, "",
              "epoch_average: id of the radar whose reading "
              "starts Gauss-Newton (Eq. 14); default: the first radar");
DEFINE_bool(
    baseline_eq14_as_printed, false,
    "epoch_average study switch: start "
    "Gauss-Newton from Eq. (14) as printed (cos for east, sin for north)");
DEFINE_bool(
    baseline_keep_capped_epochs, false,
    "epoch_average study switch: keep "
    "epochs that hit --max_gn_iterations (1: a single linearised step)");
DEFINE_int32(max_gn_iterations, 20,
             "epoch_average: Gauss-Newton iteration cap per "
             "epoch; epochs that hit it are dropped");

namespace radarcal::cli {

const std::vector<std::string> kBatchFlags = {"target_height_m",
                                              "knot_interval_s",
                                              "segment_gap_s",
                                              "accel_sigma_mps2",
                                              "loss",
                                              "loss_scale",
                                              "estimate_range_bias",
                                              "range_bias_prior_sigma_m",
                                              "estimate_time_offset",
                                              "time_offset_prior_sigma_s",
                                              "linear_solver",
                                              "max_iterations",
                                              "analytic_derivatives",
                                              "solver_threads"};
const std::vector<std::string> kBaselineFlags = {"max_gap_s",
                                                 "assumed_elevation_deg",
                                                 "baseline_height_model",
                                                 "approximation_radar",
                                                 "max_gn_iterations",
                                                 "baseline_eq14_as_printed",
                                                 "baseline_keep_capped_epochs"};

namespace {

bool FlagSet(const char* name) {
  gflags::CommandLineFlagInfo info;
  return gflags::GetCommandLineFlagInfo(name, &info) && !info.is_default;
}

bool ParseLinearSolver(const std::string& name, ceres::LinearSolverType* type) {
  if (name == "sparse_normal_cholesky")
    *type = ceres::SPARSE_NORMAL_CHOLESKY;
  else if (name == "sparse_schur")
    *type = ceres::SPARSE_SCHUR;
  else if (name == "iterative_schur")
    *type = ceres::ITERATIVE_SCHUR;
  else if (name == "cgnr")
    *type = ceres::CGNR;
  else if (name == "dense_qr")
    *type = ceres::DENSE_QR;
  else
    return false;
  return true;
}

}  // namespace

bool BatchOptionsFromFlags(BatchOptions* options, std::string* why) {
  BatchModel& model = options->model;
  model.knot_interval_s = FLAGS_knot_interval_s;
  model.segment_gap_s = FLAGS_segment_gap_s;
  model.accel_sigma_mps2 = FLAGS_accel_sigma_mps2;
  if (FlagSet("target_height_m")) model.target_height_m = FLAGS_target_height_m;
  model.height_above_antennas_m = FLAGS_height_above_antennas_m;
  model.height_prior_sigma_m = FLAGS_height_prior_sigma_m;
  model.estimate_range_bias = FLAGS_estimate_range_bias;
  model.range_bias_prior_sigma_m = FLAGS_range_bias_prior_sigma_m;
  model.estimate_time_offset = FLAGS_estimate_time_offset;
  model.time_offset_prior_sigma_s = FLAGS_time_offset_prior_sigma_s;
  model.analytic_derivatives = FLAGS_analytic_derivatives;
  if (!ParseLossKind(FLAGS_loss, &options->loss)) {
    *why = "--loss must be none, huber, cauchy or quad_log, got '" +
           FLAGS_loss + "'";
    return false;
  }
  options->loss_scale = FLAGS_loss_scale;
  if (!ParseLinearSolver(FLAGS_linear_solver,
                         &options->solver.linear_solver_type)) {
    *why = "--linear_solver: unknown solver '" + FLAGS_linear_solver + "'";
    return false;
  }
  if (options->solver.linear_solver_type == ceres::ITERATIVE_SCHUR ||
      options->solver.linear_solver_type == ceres::CGNR) {
    options->solver.preconditioner_type = ceres::JACOBI;
  }
  options->solver.max_num_iterations = FLAGS_max_iterations;
  options->solver.num_threads = FLAGS_solver_threads;
  if (!options->Check(why)) {
    *why = "batch options: " + *why;
    return false;
  }
  return true;
}

bool EpochAverageOptionsFromFlags(const Network& network, double known_height_m,
                                  EpochAverageOptions* options,
                                  std::string* why) {
  options->max_gap_s = FLAGS_max_gap_s;
  options->assumed_elevation_deg = FLAGS_assumed_elevation_deg;
  options->max_iterations = FLAGS_max_gn_iterations;
  options->eq14_as_printed = FLAGS_baseline_eq14_as_printed;
  options->keep_capped_epochs = FLAGS_baseline_keep_capped_epochs;
  if (FLAGS_baseline_height_model == "assumed_elevation") {
    options->height_model = BaselineHeightModel::kAssumedElevation;
  } else if (FLAGS_baseline_height_model == "known_height") {
    options->height_model = BaselineHeightModel::kKnownHeight;
  } else {
    *why =
        "--baseline_height_model must be assumed_elevation or known_height, "
        "got '" +
        FLAGS_baseline_height_model + "'";
    return false;
  }
  options->target_height_m =
      FlagSet("target_height_m") ? FLAGS_target_height_m : known_height_m;
  options->approximation_radar = 0;
  if (!FLAGS_approximation_radar.empty()) {
    options->approximation_radar = network.FindRadar(FLAGS_approximation_radar);
    if (options->approximation_radar < 0) {
      *why = "--approximation_radar: no radar '" + FLAGS_approximation_radar +
             "' in the network";
      return false;
    }
  }
  if (!options->Check(why)) {
    *why = "epoch_average options: " + *why;
    return false;
  }
  return true;
}

std::string DefaultProblemPath() {
  return std::string(RADARCAL_SOURCE_DIR) + "/problems/paper_4radar.json";
}

bool WriteSimulatedFlight(const SimulatedFlight& flight, OutputFolder* out,
                          std::string* error) {
  return out->Write("network.json", NetworkToJson(flight.log.network), error) &&
         out->Write("measurements.csv", MeasurementsToCsv(flight.log), error) &&
         out->Write("truth.json", TruthToJson(flight.truth), error) &&
         out->Write("trajectory_truth.csv",
                    TrajectoryToCsv(SampleTruePath(flight.path, 1.0)), error);
}

bool FilterTrack(const std::string& track_id, FlightLog* log,
                 std::string* why) {
  if (track_id.empty()) return true;
  std::vector<Measurement>& rows = log->measurements;
  rows.erase(std::remove_if(
                 rows.begin(), rows.end(),
                 [&](const Measurement& m) { return m.track_id != track_id; }),
             rows.end());
  if (rows.empty()) {
    *why =
        "--track_id=" + track_id + ": no measurement rows carry this track_id";
    return false;
  }
  if (log->RadarsSeen() < 2) {
    *why = "--track_id=" + track_id +
           ": only one radar reports this track; "
           "calibration needs at least 2";
    return false;
  }
  return true;
}

}  // namespace radarcal::cli
