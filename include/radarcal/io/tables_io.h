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

// time_s,radar_id,range_residual_m,azimuth_residual_deg,elevation_residual_deg,
// robust_weight,outlier (elevation empty for 2D rows; outlier 0/1).
std::string ResidualsToCsv(const Network& network,
                           const std::vector<ResidualRecord>& residuals);

// epoch_deltas.csv, the paper estimator's per-epoch deltas (tidy):
// time_s,radar_id,delta_deg,east_m,north_m,iterations.
std::string EpochDeltasToCsv(const Network& network,
                             const std::vector<EpochSolution>& epochs);

}  // namespace radarcal

#endif  // RADARCAL_IO_TABLES_IO_H_
