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
#include "radarcal/estimators/batch_model.h"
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

// The mirror-image ambiguity of range-only fixes with two radars (or radars on
// a line): at knot k, implied_bias_rad[k][c][i] is the bias that reading i
// (of radar knot_radars[k][i]) implies if the drone is at candidate c (0 or
// 1; one candidate: unambiguous; none: no fix). Each radar gets a reference
// bias: the circular median of its implied biases at unambiguous fixes, or,
// without 3 of those, the densest of its implied biases over both candidates
// (the true images agree across the flight, the mirror images scatter). Each
// ambiguous knot keeps the candidate whose implied biases lie nearer the
// references. Returns the chosen candidate per knot (-1: no candidates).
std::vector<int> ResolveMirrorImages(
    const std::vector<std::vector<int>>& knot_radars,
    const std::vector<std::vector<std::vector<double>>>& implied_bias_rad,
    int num_radars);

struct InitialGuess {
  std::vector<Eigen::Vector3d> knots;  // ENU position per knot
  // Per radar; 0 where nothing overlapped.
  std::vector<double> azimuth_bias_rad;
  std::vector<bool> bias_observed;  // per radar: had fixes to compare against
  double height_m = 0.0;            // drone height used or estimated (ENU up)
  int fixed_knots = 0;              // knots placed by multilateration
};

// Builds the guess on `grid`. `height_m` is the known or assumed drone height
// for 2D radars; 3D radars' elevations override it. `known_knots` (empty, or
// one per knot, NaN where unknown) are positions known beforehand, a drone
// log's: they place the knots the ranges do not fix, so one radar is enough.
// Fails when no knot can be fixed (never two radars seeing the drone at once,
// and nothing known).
bool InitializeBatch(const FlightLog& log,
                     const std::vector<RadarSeries>& series,
                     const KnotGrid& grid, double height_m, InitialGuess* guess,
                     std::string* error,
                     const std::vector<Eigen::Vector3d>& known_knots = {});

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_INITIALIZATION_H_
