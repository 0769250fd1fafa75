// Batch calibration: initialise without the compass, solve robustly, refine
// estimated azimuth sigmas from the fit, classify outliers, and take each
// unknown's sigma from the Schur complement of the inlier information.
#include "radarcal/estimators/batch.h"

#include <glog/logging.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/information.h"
#include "radarcal/estimators/initialization.h"
#include "radarcal/estimators/noise.h"
#include "radarcal/estimators/radar_series.h"

namespace radarcal {
namespace {

// An estimated azimuth sigma is re-estimated from the fit; the residuals are
// rebuilt with it when it moves by more than this fraction (clutter inflates
// the fit-free estimate).
constexpr double kSigmaRefitThreshold = 0.05;
constexpr int kMinResidualsForSigma = 20;
// A radar whose inlier range residuals have a median beyond this share of its
// range sigma (and 0.5 m) is reported: a range bias or clock offset the model
// lacks.
constexpr double kRangeOffsetWarningSigmas = 0.5;
constexpr double kRangeOffsetWarningM = 0.5;
// Iteration steps below these count as converged: 1e-5 rad (6e-4 deg) is ~1.5%
// of the paper network's bound and, with the ~5x per-iteration contraction of
// the robust steps, leaves an error below 0.5% of it; noise-free data converge
// quadratically.
constexpr double kBiasToleranceRad = 1e-5;
constexpr double kRangeBiasToleranceM = 1e-3;
constexpr double kTimeOffsetToleranceS = 1e-4;
constexpr double kHeightToleranceM = 1e-2;
// A segment of the trajectory with fewer measurements than this cannot fix the
// drone there on its own (the motion prior does not bridge the gap to it): its
// rows are left out, with a warning.
constexpr int kMinSegmentMeasurements = 10;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

std::string FormatDeg(double angle_rad) {
  std::ostringstream out;
  out.precision(3);
  out << RadToDeg(angle_rad) << " deg";
  return out.str();
}

BatchResult Failed(const FlightLog& log, const std::string& message) {
  BatchResult result;
  result.calibration.estimator = "batch";
  result.calibration.status = CalibrationStatus::kFailed;
  result.calibration.message = message;
  for (const RadarSite& radar : log.network.radars) {
    RadarCalibration r;
    r.id = radar.id;
    result.calibration.radars.push_back(r);
  }
  return result;
}

// One built problem over `parameters` with its residual block ids.
struct BuiltProblem {
  std::unique_ptr<ceres::Problem> problem;
  BatchBlocks blocks;
};

BuiltProblem Build(const FlightLog& log, const BatchModel& model,
                   const std::vector<NoiseSigmas>& sigmas, const KnotGrid& grid,
                   ceres::LossFunction* loss, BatchParameters* parameters) {
  BuiltProblem built;
  built.problem = std::make_unique<ceres::Problem>(BatchProblemOptions());
  BuildBatchProblem(log, model, sigmas, grid, loss, parameters,
                    built.problem.get(), &built.blocks);
  return built;
}

// Per-measurement residuals (measured - model) without the loss, robust weights
// and outlier flags; `inliers` gets the blocks whose whitened norm is within
// the scale.
std::vector<ResidualRecord> ClassifyResiduals(
    const FlightLog& log, const std::vector<NoiseSigmas>& sigmas,
    const BuiltProblem& built, const ceres::LossFunction* loss,
    double loss_scale, std::vector<ceres::ResidualBlockId>* inliers) {
  std::vector<ResidualRecord> records;
  records.reserve(log.measurements.size());
  inliers->clear();
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const Measurement& m = log.measurements[i];
    const NoiseSigmas& sigma = sigmas[m.radar];
    double whitened[3] = {0.0, 0.0, 0.0};
    built.problem->EvaluateResidualBlock(built.blocks.measurements[i], false,
                                         nullptr, whitened, nullptr);
    const double norm2 = whitened[0] * whitened[0] + whitened[1] * whitened[1] +
                         whitened[2] * whitened[2];
    ResidualRecord record;
    record.time_s = m.time_s;
    record.radar = m.radar;
    record.range_residual_m = -whitened[0] * sigma.range_m;
    record.azimuth_residual_rad = -whitened[1] * sigma.azimuth_rad;
    if (m.HasElevation())
      record.elevation_residual_rad = -whitened[2] * sigma.elevation_rad;
    if (loss != nullptr) {
      double rho[3];
      loss->Evaluate(norm2, rho);
      record.robust_weight = rho[1];
    }
    record.outlier = std::sqrt(norm2) > loss_scale;
    if (!record.outlier) inliers->push_back(built.blocks.measurements[i]);
    records.push_back(record);
  }
  return records;
}

// Estimated azimuth sigmas re-estimated from the inlier azimuth residuals
// (their fit leverage is negligible: positions come from the ranges). True when
// any moved by more than kSigmaRefitThreshold.
bool RefineAzimuthSigmas(const std::vector<ResidualRecord>& residuals,
                         std::vector<NoiseSigmas>* sigmas) {
  std::vector<std::vector<double>> per_radar(sigmas->size());
  for (const ResidualRecord& r : residuals) {
    if (!r.outlier) per_radar[r.radar].push_back(r.azimuth_residual_rad);
  }
  bool changed = false;
  for (size_t r = 0; r < sigmas->size(); ++r) {
    NoiseSigmas& sigma = (*sigmas)[r];
    if (!sigma.estimated || per_radar[r].size() < kMinResidualsForSigma)
      continue;
    const double refined = RobustSigma(per_radar[r]);
    if (!(refined > 0.0)) continue;
    if (std::abs(refined / sigma.azimuth_rad - 1.0) > kSigmaRefitThreshold)
      changed = true;
    sigma.azimuth_rad = refined;
  }
  return changed;
}

// Ends a solve once an iteration moves none of the reported unknowns by more
// than its tolerance. Later iterations only polish knots next to outliers,
// which the robust loss refines by slowly converging reweighted steps. Needs
// Solver::Options::update_state_every_iteration.
class ReportedUnknownsConverged : public ceres::IterationCallback {
 public:
  // Each watched value with the change below which it counts as converged.
  void Watch(const double* value, double tolerance) {
    watched_.push_back({value, tolerance, *value});
  }

  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override {
    bool converged = summary.iteration > 0 && summary.step_is_successful;
    for (Watched& w : watched_) {
      if (std::abs(*w.value - w.last) > w.tolerance) converged = false;
      w.last = *w.value;
    }
    return converged ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                     : ceres::SOLVER_CONTINUE;
  }

 private:
  struct Watched {
    const double* value;
    double tolerance;
    double last;
  };
  std::vector<Watched> watched_;
};

// Median inlier range residual of each radar (NaN without residuals).
std::vector<double> MedianRangeResiduals(
    const std::vector<ResidualRecord>& residuals, int num_radars) {
  std::vector<std::vector<double>> per_radar(num_radars);
  for (const ResidualRecord& r : residuals) {
    if (!r.outlier) per_radar[r.radar].push_back(r.range_residual_m);
  }
  std::vector<double> medians(num_radars, kNaN);
  for (int r = 0; r < num_radars; ++r) {
    std::vector<double>& v = per_radar[r];
    if (v.empty()) continue;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    medians[r] = v[v.size() / 2];
  }
  return medians;
}

// The rows the fit uses, in time order (a FlightLog is sorted, but a caller's
// may not be): every row but those isolated in segments with fewer than
// kMinSegmentMeasurements rows. `kept` gets their indices in `log`; false when
// no knot grid can hold the rows.
bool FitRows(const FlightLog& log, const BatchModel& model,
             std::vector<int>* kept, std::string* why) {
  const int n = static_cast<int>(log.measurements.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return log.measurements[a].time_s < log.measurements[b].time_s;
  });
  std::vector<double> times(n);
  for (int i = 0; i < n; ++i) times[i] = log.measurements[order[i]].time_s;
  KnotGrid grid;
  if (!KnotGrid::ForTimes(times, model.knot_interval_s, model.segment_gap_s,
                          &grid, why)) {
    return false;
  }
  kept->clear();
  int row = 0;
  for (const KnotGrid::Segment& segment : grid.segments) {
    for (int i = 0; i < segment.measurements; ++i, ++row) {
      if (segment.measurements >= kMinSegmentMeasurements)
        kept->push_back(order[row]);
    }
  }
  return true;
}

// The residual records of the working log in the order of the full log, with
// the rows left out marked as excluded outliers.
std::vector<ResidualRecord> InLogOrder(const FlightLog& log,
                                       const std::vector<int>& kept,
                                       std::vector<ResidualRecord> residuals) {
  std::vector<ResidualRecord> all(log.measurements.size());
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    ResidualRecord& r = all[i];
    r.time_s = log.measurements[i].time_s;
    r.radar = log.measurements[i].radar;
    r.range_residual_m = r.azimuth_residual_rad = kNaN;
    r.robust_weight = 0.0;
    r.outlier = r.excluded = true;
  }
  for (size_t i = 0; i < kept.size(); ++i) all[kept[i]] = residuals[i];
  return all;
}

std::string FormatSeconds(double seconds) {
  std::ostringstream out;
  out << seconds << " s";
  return out.str();
}

// Counts the rows left out as their radars' outliers and warns about them.
void ReportExcludedRows(const FlightLog& log, Calibration* c,
                        const std::vector<ResidualRecord>& residuals) {
  const Measurement* first = nullptr;
  for (size_t i = 0; i < residuals.size(); ++i) {
    if (!residuals[i].excluded) continue;
    ++c->excluded;
    ++c->radars[residuals[i].radar].outliers;
    if (first == nullptr) first = &log.measurements[i];
  }
  if (first == nullptr) return;
  std::ostringstream warning;
  warning.precision(12);
  warning << c->excluded
          << " measurement(s) left out: isolated in stretches of fewer than "
          << kMinSegmentMeasurements
          << " measurements, away from the rest of the flight (the first at "
             "time_s "
          << first->time_s;
  if (first->line > 0) warning << ", line " << first->line;
  warning << "); counted as outliers";
  c->warnings.push_back(warning.str());
}

}  // namespace

BatchOptions::BatchOptions() {
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  solver.max_num_iterations = 100;
  solver.function_tolerance = 1e-8;
  solver.gradient_tolerance = 1e-14;
  solver.parameter_tolerance = 1e-12;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
}

bool BatchOptions::Check(std::string* why) const {
  if (!model.Check(why)) return false;
  if (!(loss_scale > 0.0)) {
    *why = "loss_scale must be > 0";
    return false;
  }
  if (!(warn_sigma_deg > 0.0)) {
    *why = "warn_sigma_deg must be > 0";
    return false;
  }
  return solver.IsValid(why);
}

BatchResult CalibrateBatch(const FlightLog& full_log,
                           const BatchOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.Check(&why)) return Failed(full_log, "invalid options: " + why);
  if (full_log.RadarsSeen() < 2)
    return Failed(full_log, "fewer than 2 radars have measurements");

  // 1. The knot grid, without rows isolated in segments too short to fix the
  //    drone; noise; a compass-free starting point.
  const BatchModel& model = options.model;
  std::vector<int> kept;
  if (!FitRows(full_log, model, &kept, &why)) return Failed(full_log, why);
  // Work on a copy only when rows are left out or out of order.
  bool identity = kept.size() == full_log.measurements.size();
  for (size_t i = 0; identity && i < kept.size(); ++i)
    identity = kept[i] == static_cast<int>(i);
  FlightLog working;
  if (!identity) {
    working.network = full_log.network;
    working.measurements.reserve(kept.size());
    for (int i : kept) working.measurements.push_back(full_log.measurements[i]);
  }
  const FlightLog& log = identity ? full_log : working;
  KnotGrid grid;
  if (log.RadarsSeen() < 2 || !BatchGrid(log, model, &grid, &why)) {
    return Failed(full_log,
                  "no stretch of the flight (between gaps longer than " +
                      FormatSeconds(model.segment_gap_s) +
                      ") holds 10 measurements of 2 radars or more");
  }
  const int num_radars = static_cast<int>(log.network.radars.size());
  const std::vector<RadarSeries> series = RadarSeries::FromLog(log);
  std::vector<NoiseSigmas> sigmas = NoiseSigmasFor(log, series);
  const std::vector<int> counts = log.CountPerRadar();
  const int knot_dim = log.HasElevation() ? 3 : 2;
  const double height_guess =
      model.target_height_m.value_or(HeightPriorMean(log.network, model));
  InitialGuess guess;
  if (!InitializeBatch(log, series, grid, height_guess, &guess, &why)) {
    return Failed(log, "initialisation failed: " + why);
  }
  BatchParameters parameters(grid.count, knot_dim, num_radars);
  for (int k = 0; k < grid.count; ++k) {
    for (int c = 0; c < knot_dim; ++c)
      parameters.knot(k)[c] = guess.knots[k][c];
  }
  *parameters.height() = knot_dim == 2 ? height_guess : guess.height_m;
  for (int r = 0; r < num_radars; ++r)
    *parameters.azimuth_bias(r) = guess.azimuth_bias_rad[r];
  BatchTimings timings;
  timings.initialization_s = SecondsSince(start);

  // 2. Solve; solve again from there if the fit moves an estimated sigma.
  const std::unique_ptr<ceres::LossFunction> loss =
      MakeLoss(options.loss, options.loss_scale);
  BuiltProblem built = Build(log, model, sigmas, grid, loss.get(), &parameters);
  timings.build_s = SecondsSince(start) - timings.initialization_s;
  BatchResult result;
  ceres::Solver::Options solver = options.solver;
  ReportedUnknownsConverged converged;
  if (options.stop_on_reported_unknowns) {
    for (int r = 0; r < num_radars; ++r) {
      if (counts[r] == 0) continue;
      converged.Watch(parameters.azimuth_bias(r), kBiasToleranceRad);
      if (model.estimate_range_bias)
        converged.Watch(parameters.range_bias(r), kRangeBiasToleranceM);
      if (model.estimate_time_offset)
        converged.Watch(parameters.time_offset(r), kTimeOffsetToleranceS);
    }
    if (knot_dim == 2 && !model.target_height_m)
      converged.Watch(parameters.height(), kHeightToleranceM);
    solver.callbacks.push_back(&converged);
    solver.update_state_every_iteration = true;
  }
  ceres::Solve(solver, built.problem.get(), &result.summary);
  int iterations = static_cast<int>(result.summary.iterations.size()) - 1;
  std::vector<ceres::ResidualBlockId> inliers;
  result.residuals = ClassifyResiduals(log, sigmas, built, loss.get(),
                                       options.loss_scale, &inliers);
  // Refined sigmas change the estimate only to second order in their change,
  // but the reported uncertainty and the outlier test to first order: rebuild
  // the residuals with them (no second solve) before classifying and
  // marginalising.
  if (result.summary.IsSolutionUsable() &&
      RefineAzimuthSigmas(result.residuals, &sigmas)) {
    built = Build(log, model, sigmas, grid, loss.get(), &parameters);
    result.residuals = ClassifyResiduals(log, sigmas, built, loss.get(),
                                         options.loss_scale, &inliers);
  }
  VLOG(1) << result.summary.FullReport();
  timings.solve_s =
      SecondsSince(start) - timings.initialization_s - timings.build_s;

  Calibration& c = result.calibration;
  c.estimator = "batch";
  c.iterations = iterations;
  c.termination =
      ceres::TerminationTypeToString(result.summary.termination_type);
  c.knots = grid.count;
  const bool converged_ok =
      result.summary.termination_type == ceres::CONVERGENCE ||
      result.summary.termination_type == ceres::USER_SUCCESS;
  if (!converged_ok || !result.summary.IsSolutionUsable()) {
    BatchResult failed =
        Failed(log, "solver did not converge: " + result.summary.message);
    failed.calibration.iterations = c.iterations;
    failed.calibration.termination = c.termination;
    failed.calibration.knots = c.knots;
    failed.summary = result.summary;
    failed.timings = timings;
    failed.timings.total_s = SecondsSince(start);
    failed.calibration.solve_time_s = failed.timings.total_s;
    return failed;
  }

  // 3. Uncertainty: Schur complement of the inlier information onto the radar
  //    unknowns (and the height), the knots eliminated.
  std::vector<double*> nuisance, interest;
  for (double* block : built.blocks.variable_parameters) {
    const bool is_knot =
        block >= parameters.knot(0) && block <= parameters.knot(grid.count - 1);
    (is_knot ? nuisance : interest).push_back(block);
  }
  inliers.insert(inliers.end(), built.blocks.priors.begin(),
                 built.blocks.priors.end());
  MarginalInformation marginal;
  const bool have_uncertainty = options.compute_uncertainty &&
                                MarginalizeOnto(built.problem.get(), inliers,
                                                nuisance, interest, &marginal);
  auto sigma_of = [&](const double* block) {
    if (!have_uncertainty) return kNaN;
    const auto it = std::find(interest.begin(), interest.end(), block);
    if (it == interest.end()) return kNaN;
    const int index = static_cast<int>(it - interest.begin());
    const double variance = marginal.covariance(index, index);
    return variance > 0.0 ? std::sqrt(variance) : kNaN;
  };

  // 4. The calibration, radar by radar.
  std::vector<int> used(num_radars, 0), outliers(num_radars, 0);
  for (const ResidualRecord& r : result.residuals)
    ++(r.outlier ? outliers : used)[r.radar];
  const std::vector<double> range_offsets =
      MedianRangeResiduals(result.residuals, num_radars);
  c.status = CalibrationStatus::kConverged;
  for (int r = 0; r < num_radars; ++r) {
    const RadarSite& radar = log.network.radars[r];
    RadarCalibration rc;
    rc.id = radar.id;
    rc.measurements_used = used[r];
    rc.outliers = outliers[r];
    rc.range_sigma_m = sigmas[r].range_m;
    rc.azimuth_sigma_rad = sigmas[r].azimuth_rad;
    if (knot_dim == 3) rc.elevation_sigma_rad = sigmas[r].elevation_rad;
    rc.sigmas_estimated = sigmas[r].estimated;
    if (counts[r] == 0) {
      c.warnings.push_back("radar " + radar.id +
                           ": no measurements; no correction");
      c.radars.push_back(rc);
      continue;
    }
    if (!guess.bias_observed[r]) {
      c.warnings.push_back(
          "radar " + radar.id +
          ": never sees the drone together with another radar; its "
          "correction rests on the motion prior alone");
    }
    rc.azimuth_correction_rad =
        -WrapToPi(*parameters.azimuth_bias(r));  // Eq. (23)
    rc.azimuth_correction_sigma_rad = sigma_of(parameters.azimuth_bias(r));
    if (model.estimate_range_bias) {
      rc.range_bias_m = *parameters.range_bias(r);
      rc.range_bias_sigma_m = sigma_of(parameters.range_bias(r));
    }
    if (model.estimate_time_offset) {
      rc.time_offset_s = *parameters.time_offset(r);
      rc.time_offset_sigma_s = sigma_of(parameters.time_offset(r));
    }
    if (!model.estimate_range_bias &&
        std::abs(range_offsets[r]) >
            std::max(kRangeOffsetWarningM,
                     kRangeOffsetWarningSigmas * sigmas[r].range_m)) {
      std::ostringstream warning;
      warning.precision(2);
      warning
          << "radar " << radar.id << ": range residuals are offset (median "
          << range_offsets[r]
          << " m): a range bias or clock offset? try --estimate_range_bias or "
             "--estimate_time_offset";
      c.warnings.push_back(warning.str());
    }
    if (options.compute_uncertainty) {
      if (std::isnan(rc.azimuth_correction_sigma_rad)) {
        c.warnings.push_back(
            "radar " + radar.id +
            ": azimuth bias is not observable (singular information)");
      } else if (rc.azimuth_correction_sigma_rad >
                 DegToRad(options.warn_sigma_deg)) {
        c.warnings.push_back("radar " + radar.id +
                             ": azimuth bias poorly observable (sigma " +
                             FormatDeg(rc.azimuth_correction_sigma_rad) + ")");
      }
    }
    c.radars.push_back(rc);
  }
  if (model.estimate_time_offset) {
    c.warnings.push_back(
        "clock offsets are relative: an offset common to all radars only "
        "shifts the drone's track in time and is not observable, so their mean "
        "is held at 0 s and the track's times carry that common offset");
  }
  if (have_uncertainty && marginal.singular) {
    c.warnings.push_back(
        "the information about the radar unknowns is near-singular (scaled "
        "eigenvalue " +
        std::to_string(marginal.min_scaled_eigenvalue) +
        "): some combination is not determined by this flight");
  }
  if (knot_dim == 2) {
    c.target_height_m = *parameters.height();
    if (!model.target_height_m)
      c.target_height_sigma_m = sigma_of(parameters.height());
  }
  std::ostringstream summary;
  summary << grid.count << " knots, " << log.measurements.size()
          << " measurements, " << c.iterations << " iterations";
  c.message = summary.str();
  for (std::string& w : NorthDatumWarnings(log.network))
    c.warnings.push_back(std::move(w));

  result.trajectory.reserve(grid.count);
  for (int k = 0; k < grid.count; ++k) {
    result.trajectory.push_back({grid.Time(k), parameters.KnotPosition(k)});
  }
  for (const KnotGrid::Segment& segment : grid.segments) {
    c.segments.push_back({segment.start_s,
                          grid.Time(segment.first_knot + segment.count - 1),
                          segment.count, segment.measurements});
  }
  if (grid.segments.size() > 1) {
    c.warnings.push_back(
        "the flight falls into " + std::to_string(grid.segments.size()) +
        " segments separated by gaps longer than " +
        FormatSeconds(model.segment_gap_s) +
        " in which no radar saw the drone; each has its own trajectory, the "
        "biases are shared (calibration.json: segments)");
  }
  if (!identity) {
    result.residuals = InLogOrder(full_log, kept, std::move(result.residuals));
    ReportExcludedRows(full_log, &c, result.residuals);
  }
  result.grid = grid;
  timings.total_s = SecondsSince(start);
  timings.uncertainty_s = timings.total_s - timings.initialization_s -
                          timings.build_s - timings.solve_s;
  result.timings = timings;
  c.solve_time_s = timings.total_s;
  return result;
}

}  // namespace radarcal
