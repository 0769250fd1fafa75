// The Cramer-Rao lower bound of each radar's azimuth bias under the batch
// estimator's own measurement model: asynchronous measurement times, the same
// knots and motion prior, and the nuisance unknowns that are switched on. The
// Fisher information J^T J of the whitened residuals is evaluated at a given
// state (the truth for a simulation, the estimate for a log) and reduced onto
// the radar unknowns with the sparse Schur complement (information.h).
#ifndef RADARCAL_ESTIMATORS_CRLB_H_
#define RADARCAL_ESTIMATORS_CRLB_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"

namespace radarcal {

// The unknowns of the batch model at one point (ENU m, rad, m, s).
struct BatchState {
  std::vector<Eigen::Vector3d> knot_positions;  // one per knot of the grid
  double height_m = 0.0;                        // drone up (2D knots)
  std::vector<double> azimuth_bias_rad;         // per radar
  std::vector<double> range_bias_m;             // per radar
  std::vector<double> time_offset_s;            // per radar
  // Per radar, the azimuth error terms (NaN or empty: 0).
  std::vector<AzimuthTerms> azimuth_terms;
};

// Bounds per radar, NaN where a radar has no measurements or the information is
// singular.
struct CrlbResult {
  std::vector<double> azimuth_bias_sigma_rad;
  std::vector<double> range_bias_sigma_m;         // NaN unless estimated
  std::vector<double> time_offset_sigma_s;        // NaN unless estimated
  std::vector<AzimuthTerms> azimuth_term_sigmas;  // NaN unless estimated
  bool singular = false;
  double min_scaled_eigenvalue = 0.0;
};

// The bound for `log` (every row counts: drop rows the model does not describe,
// such as clutter, before calling) with noise `sigmas` at `state`.
CrlbResult ComputeCrlb(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const BatchState& state);

struct BatchResult;

// The bound for a logged flight, at the batch estimate: its knots, biases,
// nuisances and noise sigmas, over the rows it did not flag as outliers.
// `result` must be usable and come from CalibrateBatch(log, ...) with the same
// model.
CrlbResult CrlbAtEstimate(const FlightLog& log, const BatchModel& model,
                          const BatchResult& result);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_CRLB_H_
