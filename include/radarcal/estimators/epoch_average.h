// The paper's estimator (Nowak, Naus, Maksimiuk 2019, Section 2), implemented
// as written: the baseline every other result is compared with. Its steps:
// clang-format off
//   1. Common epochs: the scan times of the slowest radar, kept where every
//      radar has a measurement before and after within max_gap_s.
//   2. Every radar's azimuth (unwrapped) and range are interpolated linearly
//      to each epoch (Eq. 25).
//   3. Slant range becomes horizontal range by Eq. (5) with the measured
//      elevation (3D) or an assumed one (2D), or, as a study switch, from the
//      known drone height.
//   4. First approximation from one radar's uncorrected reading (Eq. 14, with
//      the sin/cos of Eq. 1).
//   5. Gauss-Newton on the linearised system (Eqs. 15-21), unknowns
//      (dx, dy, delta_1..n), unweighted least squares (Eq. 20), until |dx|
//      and |dy| <= 1 m (Eq. 22).
//   6. The per-epoch deltas are averaged (Eq. 12, as a circular mean); the
//      correction is c = -delta (Eq. 23).
// clang-format on
#ifndef RADARCAL_ESTIMATORS_EPOCH_AVERAGE_H_
#define RADARCAL_ESTIMATORS_EPOCH_AVERAGE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

enum class BaselineHeightModel {
  kAssumedElevation,  // 2D radars: E = assumed_elevation_deg in Eq. (5) (the
                      // paper)
  kKnownHeight,       // 2D radars: E from the known drone height (study switch)
};

struct EpochAverageOptions {
  double max_gap_s = 2.5;  // longest bracket t1 - t0 allowed in Eq. (25)
  double assumed_elevation_deg = 5.0;  // half the paper's 10 deg elevation beam
  BaselineHeightModel height_model = BaselineHeightModel::kAssumedElevation;
  // ENU up of the drone; required by kKnownHeight.
  double target_height_m = kNaN;
  int approximation_radar = 0;  // index of the radar giving Eq. (14)'s start
  double convergence_m = 1.0;   // Eq. (22) threshold on |dx| and |dy|
  int max_iterations = 20;      // epochs that hit it are dropped and counted
  double warn_sigma_deg = 1.0;  // warn when a correction's sigma exceeds this

  // Study switches for the paper-discrepancy analysis (README); off by default.
  // Start from Eq. (14) as printed (east = D cos A, north = D sin A), not Eq.
  // (1).
  bool eq14_as_printed = false;
  // Keep an epoch that hits max_iterations with its last deltas; with
  // max_iterations = 1 this is a single linearised step.
  bool keep_capped_epochs = false;

  bool Check(std::string* why) const;
};

struct EpochAverageResult {
  Calibration calibration;
  std::vector<EpochSolution> epochs;  // the epochs kept, in time order
};

// Solves one epoch (steps 4-5): `horizontal_m` and `azimuth_rad` are every
// radar's interpolated readings, `antennas` their positions. Returns false when
// the iteration cap is hit, or when the geometry does not determine the epoch
// (solution->singular: the lines of sight do not cross, or A^T A is singular).
bool SolveEpoch(const std::vector<Eigen::Vector2d>& antennas,
                const std::vector<double>& horizontal_m,
                const std::vector<double>& azimuth_rad,
                const EpochAverageOptions& options, EpochSolution* solution);

// An upper bound on the 1-norm condition number of Eq. (20)'s A^T A for
// radars at horizontal distances `ranges_m` from the linearisation point,
// whose range rows' information has smallest eigenvalue
// `range_min_eigenvalue` (epoch_average.cc derives it). SolveEpoch skips the
// LDLT's condition estimate where the bound shows it would pass.
double NormalConditionBound(const std::vector<double>& ranges_m,
                            double range_min_eigenvalue);

EpochAverageResult CalibrateEpochAverage(const FlightLog& log,
                                         const EpochAverageOptions& options);

// Every detection against the baseline's fit, in log order: the drone
// interpolated between the two solved epochs around it (at most max_gap_s
// apart), its bearing plus the estimated bias, and its slant range by the
// paper's own range model (Eq. 5: the measured or assumed elevation, or the
// known height). Detections outside the epochs are marked excluded, with NaN
// residuals; whitened residuals need the network's stated sigmas (else NaN).
// The baseline has no elevation model and no outliers.
std::vector<ResidualRecord> EpochAverageResiduals(
    const FlightLog& log, const EpochAverageOptions& options,
    const EpochAverageResult& result);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_EPOCH_AVERAGE_H_
