// The per-knot and per-measurement tables for notebooks: trajectory.csv,
// trajectory_truth.csv and residuals.csv (one header line, fixed decimals).
#ifndef RADARCAL_IO_TABLES_IO_H_
#define RADARCAL_IO_TABLES_IO_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// time_s,east_m,north_m,up_m[,sigma_east_m,sigma_north_m,sigma_up_m]; the sigma
// columns appear when any sample has a finite sigma.
std::string TrajectoryToCsv(const std::vector<TrajectorySample>& samples);

// The columns of residuals.csv (README, "Output files"): the estimator, the
// row's input_row (0-based data row of measurements.csv, pandas' index) and
// input_line (1-based line), time, radar and track, then per component
// (range, azimuth, elevation) measured, predicted (the model's value, bias
// included), residual (measured - predicted) and whitened residual (over the
// fit's noise sigma), the robust weight and the outlier and excluded flags.
// Empty cells: not measured (elevation of a 2D radar) or not fitted.
const std::vector<std::string>& ResidualColumns();

// residuals.csv of `estimator`: `residuals` in the order of log.measurements
// (one per measurement); without `header`, the rows alone (to follow another
// estimator's).
std::string ResidualsToCsv(const FlightLog& log, const std::string& estimator,
                           const std::vector<ResidualRecord>& residuals,
                           bool header = true);

// epoch_deltas.csv, the paper estimator's per-epoch deltas (tidy):
// time_s,radar_id,delta_deg,east_m,north_m,gauss_newton_iterations (of that
// epoch's solve).
std::string EpochDeltasToCsv(const Network& network,
                             const std::vector<EpochSolution>& epochs);

}  // namespace radarcal

#endif  // RADARCAL_IO_TABLES_IO_H_
