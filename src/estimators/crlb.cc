// Fisher information of the batch model at a given state, reduced onto the
// biases.
#include "radarcal/estimators/crlb.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/information.h"

namespace radarcal {

CrlbResult ComputeCrlb(const FlightLog& log, const BatchModel& stated,
                       const std::vector<NoiseSigmas>& sigmas,
                       const BatchState& state) {
  std::vector<std::string> no_tilt;  // the batch fit's warning says so
  const BatchModel model = TiltOnlyWithElevations(log, stated, &no_tilt);
  const int num_radars = static_cast<int>(log.network.radars.size());
  CrlbResult result;
  result.azimuth_bias_sigma_rad.assign(num_radars, kNaN);
  result.range_bias_sigma_m.assign(num_radars, kNaN);
  result.time_offset_sigma_s.assign(num_radars, kNaN);
  result.azimuth_term_sigmas.assign(num_radars, NoAzimuthTerms());
  KnotGrid grid;
  std::string why;
  if (!BatchGrid(log, model, &grid, &why)) {
    result.singular = true;
    return result;
  }
  const int knot_dim = KnotDim(log, model);
  BatchParameters parameters(grid.count, knot_dim, num_radars);
  for (int k = 0; k < grid.count; ++k) {
    for (int c = 0; c < knot_dim; ++c)
      parameters.knot(k)[c] = state.knot_positions[k][c];
  }
  *parameters.height() = state.height_m;
  for (int r = 0; r < num_radars; ++r) {
    *parameters.azimuth_bias(r) = state.azimuth_bias_rad[r];
    *parameters.range_bias(r) = state.range_bias_m[r];
    *parameters.time_offset(r) = state.time_offset_s[r];
    for (int k = 0; k < kNumAzimuthTerms; ++k) {
      const double value = r < static_cast<int>(state.azimuth_terms.size())
                               ? state.azimuth_terms[r][k]
                               : kNaN;
      *parameters.azimuth_term(r, k) = std::isnan(value) ? 0.0 : value;
    }
  }
  // Evaluated once and never solved: the terms alone, without a Problem.
  TermList terms;
  terms.Reserve(log.measurements.size() + grid.count);
  BatchBlocks blocks;
  BuildBatchProblem(log, model, sigmas, grid, {}, &parameters, &terms, &blocks);

  std::vector<ceres::ResidualBlockId> residual_blocks = blocks.measurements;
  residual_blocks.insert(residual_blocks.end(), blocks.priors.begin(),
                         blocks.priors.end());
  ReducedInformation information;
  if (!information.Compute(
          terms, residual_blocks, blocks.variable_parameters,
          [&](const double* block) { return parameters.IsKnot(block); })) {
    result.singular = true;
    return result;
  }
  result.singular = information.marginal().singular;
  result.min_scaled_eigenvalue = information.marginal().min_scaled_eigenvalue;
  for (int r = 0; r < num_radars; ++r) {
    result.azimuth_bias_sigma_rad[r] =
        information.Sigma(parameters.azimuth_bias(r));
    if (model.EstimatesRangeBias(r))
      result.range_bias_sigma_m[r] =
          information.Sigma(parameters.range_bias(r));
    if (model.EstimatesTimeOffset(r)) {
      result.time_offset_sigma_s[r] =
          information.Sigma(parameters.time_offset(r));
    }
    for (int term : model.AzimuthTermList(r)) {
      result.azimuth_term_sigmas[r][term] =
          information.Sigma(parameters.azimuth_term(r, term));
    }
  }
  return result;
}

CrlbResult CrlbAtEstimate(const FlightLog& log, const BatchModel& model,
                          const BatchResult& result) {
  FlightLog inliers;
  inliers.network = log.network;
  inliers.telemetry = log.telemetry;  // the drone log's terms count too
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    if (!result.residuals[i].outlier)
      inliers.measurements.push_back(log.measurements[i]);
  }
  const Calibration& c = result.calibration;
  std::vector<NoiseSigmas> sigmas;
  BatchState state;
  for (const RadarCalibration& r : c.radars) {
    NoiseSigmas s;
    s.range_m = std::isfinite(r.range_sigma_m) ? r.range_sigma_m : 1.0;
    s.azimuth_rad = std::isfinite(r.azimuth_sigma_rad) ? r.azimuth_sigma_rad
                                                       : DegToRad(1.0);
    s.elevation_rad = std::isfinite(r.elevation_sigma_rad)
                          ? r.elevation_sigma_rad
                          : DegToRad(1.0);
    sigmas.push_back(s);
    state.azimuth_bias_rad.push_back(
        std::isfinite(r.azimuth_correction_rad)
            ? BiasFromCorrection(r.azimuth_correction_rad)
            : 0.0);
    state.range_bias_m.push_back(std::isfinite(r.range_bias_m) ? r.range_bias_m
                                                               : 0.0);
    state.time_offset_s.push_back(
        std::isfinite(r.time_offset_s) ? r.time_offset_s : 0.0);
    state.azimuth_terms.push_back(r.azimuth_terms);
  }
  // The inlier rows span the same knot grid unless the first or last row was an
  // outlier; take each knot of the bound's grid from the estimate at that time.
  KnotGrid grid, estimate_grid;
  std::string why;
  if (!BatchGrid(inliers, model, &grid, &why) ||
      !BatchGrid(log, model, &estimate_grid, &why)) {
    return ComputeCrlb(inliers, model, sigmas, state);  // all NaN
  }
  for (int k = 0; k < grid.count; ++k) {
    const double t = grid.Time(k);
    const int a = estimate_grid.Bracket(t);
    const double w = (t - estimate_grid.Time(a)) / estimate_grid.interval_s;
    state.knot_positions.push_back((1.0 - w) *
                                       result.trajectory[a].position_enu_m +
                                   w * result.trajectory[a + 1].position_enu_m);
  }
  state.height_m = std::isfinite(c.target_height_m)
                       ? c.target_height_m
                       : HeightPriorMean(log.network, model);
  return ComputeCrlb(inliers, model, sigmas, state);
}

}  // namespace radarcal
