// A starting point for the batch problem that does not trust the compass.
// Ranges do not depend on the azimuth biases, so the drone is first placed at
// each knot by range-only multilateration; each radar's bias is then the
// circular median of its azimuth residuals at those fixes. This converges for
// biases anywhere in (-180, 180].
#ifndef RADARCAL_ESTIMATORS_INITIALIZATION_H_
#define RADARCAL_ESTIMATORS_INITIALIZATION_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/radar_series.h"

namespace radarcal {

// Horizontal drone positions that fit the given slant ranges from antennas at a
// known drone height (ENU up). With 3 or more radars not on one line: one
// candidate (linear least squares, refined by Gauss-Newton). With 2 radars, or
// radars on one line: the two mirror-image candidates. Each candidate comes
// with its RMS range residual.
struct MultilaterationFix {
  Eigen::Vector2d position_en_m;
  double rms_residual_m;
};
std::vector<MultilaterationFix> Multilaterate(
    const std::vector<Eigen::Vector3d>& antennas,
    const std::vector<double>& slant_m, double height_m);

struct InitialGuess {
  std::vector<Eigen::Vector3d> knots;  // ENU position per knot
  std::vector<double>
      azimuth_bias_rad;             // per radar; 0 where nothing overlapped
  std::vector<bool> bias_observed;  // per radar: had fixes to compare against
  double height_m = 0.0;            // drone height used or estimated (ENU up)
  int fixed_knots = 0;              // knots placed by multilateration
};

// Builds the guess on `grid`. `height_m` is the known or assumed drone height
// for 2D radars; 3D radars' elevations override it. Fails when no knot can be
// fixed (never two radars seeing the drone at once).
bool InitializeBatch(const FlightLog& log,
                     const std::vector<RadarSeries>& series,
                     const KnotGrid& grid, double height_m, InitialGuess* guess,
                     std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_INITIALIZATION_H_
