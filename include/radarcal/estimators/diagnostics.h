// Residual diagnostics of a batch fit: for each radar, score (Lagrange
// multiplier) tests of the effects the model lacks, on its inlier residuals,
// and a test of each stated noise sigma.
//
// Each effect is a small set of regressors X (a column per coefficient, the
// model's derivative with respect to that coefficient, whitened). With the
// whitened residuals y, the Jacobian J of everything the fit estimated (knots,
// height, biases, range biases, clock offsets), its information H = J^T J +
// priors and its gradient G on the inlier rows (the outliers' pull),
//   Z = H^-1 J^T X,  M = X^T X - X^T J Z   (the effect's information),
//   g = X^T y - Z^T G                      (the efficient score),
//   V = X~^T S X~, X~ = X - J Z            (the score's variance, a sandwich),
// where S is each radar component's residual variance, estimated from its
// residuals with their leverage less the priors' share of it (so a wrong
// stated sigma does not make effects appear) and inflated by the long-run
// variance factor of their autocorrelation. The statistic g^T V^-1 g / k is
// tested against F(k, dof of S); the effect estimate is M^-1 g with covariance
// M^-1 V M^-1. The tests' trajectory has a motion prior looser than the fit's.
//
// Naming the cause: effects share regressors, and through the shared
// trajectory one radar's effect shows in the others' residuals. So every
// radar's effects are selected together: of those whose p-value given the ones
// already selected is below p_threshold, the one explaining most (BIC) joins,
// then any that the others explain leaves. Only selected effects fail. The
// drone's height change is one effect of the flight.
//
// Sigma tests: the leverage-standardised residuals of one component, within
// +-3 stated sigmas, against the truncated normal of the stated sigma (a scaled
// chi-square matched to its mean and variance). A sigma estimated from the data
// cannot be tested against itself: such components are reported, untested.
#ifndef RADARCAL_ESTIMATORS_DIAGNOSTICS_H_
#define RADARCAL_ESTIMATORS_DIAGNOSTICS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"

namespace radarcal {

// Test names (DiagnosticTest::name), in calibration.json's order.
inline constexpr const char* kTestBearingHarmonic1 =
    "azimuth_bearing_harmonic1";
inline constexpr const char* kTestBearingHarmonic2 =
    "azimuth_bearing_harmonic2";
inline constexpr const char* kTestAzimuthRangeSlope = "azimuth_range_slope";
inline constexpr const char* kTestAzimuthDrift = "azimuth_time_drift";
inline constexpr const char* kTestAzimuthElevation = "azimuth_elevation";
inline constexpr const char* kTestElevationHarmonic1 =
    "elevation_bearing_harmonic1";
inline constexpr const char* kTestRangeOffset = "range_offset";
inline constexpr const char* kTestRangeScale = "range_scale";
inline constexpr const char* kTestClockOffset = "clock_offset";
inline constexpr const char* kTestHeightChange = "height_change";
inline constexpr const char* kTestRangeSigma = "range_sigma";
inline constexpr const char* kTestAzimuthSigma = "azimuth_sigma";
inline constexpr const char* kTestElevationSigma = "elevation_sigma";

struct DiagnosticsOptions {
  bool enabled = true;
  // A test fails below this p-value. With 10-12 tests per radar, 1e-3 keeps a
  // clean radar's false alarms of all its tests together below ~1%.
  double p_threshold = 1e-3;
  // Residual autocorrelation is measured to this lag (in the radar's scans).
  int autocorrelation_lags = 5;
  // A radar with fewer inlier measurements is not tested.
  int min_residuals = 30;
  // Legendre polynomials P1..Pn of flight time in the height-change signature
  // (P0 too when the height is held fixed or sits at its bound).
  int height_change_order = 6;
  // Sigma tests: residuals beyond this many stated sigmas are left out.
  double sigma_test_truncation = 3.0;
  // The tests' trajectory follows a motion prior this many times looser than
  // the fit's: the fit's prior cuts the drone's corners, which seen from a
  // radar nearby looks like a late clock (22-53% false clock alarms on an
  // orbit about one radar with 1 m/s^2 turns at scale 1, none at 3; the paper
  // routes' rates do not change).
  double motion_prior_scale = 3.0;

  bool Check(std::string* why) const;
};

// What the diagnostics need of a fit. The pointers must outlive the call.
struct FitForDiagnostics {
  const FlightLog* log = nullptr;  // the fitted rows, in time order
  // One per row of `log`: measured - modelled, outlier flags.
  const std::vector<ResidualRecord>* residuals = nullptr;
  const KnotGrid* grid = nullptr;
  // Fitted knot positions, ENU; for 2D knots the up coordinate is the height.
  std::vector<Eigen::Vector3d> knots;
  int knot_dim = 2;                 // 2: east, north + one height; 3: ENU
  std::vector<NoiseSigmas> sigmas;  // used for whitening, per radar
  BatchModel model;                 // what was estimated, and its priors
  // 2D knots: the height was estimated and is off its lower bound (so a
  // constant height error is absorbed).
  bool height_free = true;
  std::vector<double> time_offsets_s;  // per radar, fitted (0: not estimated)
  std::vector<double> range_biases_m;  // per radar, fitted (0: not estimated)
  // The drone log's fitted unknowns (BatchParameters::telemetry()); null
  // without a log in the fit. Its fixes are priors on the knots.
  const double* telemetry = nullptr;
};

// The diagnostics of every radar of fit.log->network, in network order.
std::vector<RadarDiagnostics> DiagnoseResiduals(
    const FitForDiagnostics& fit, const DiagnosticsOptions& options);

// One warning per failed effect (and one for the flight when the height is
// not the one the model holds): the radar, the effect, its size and the
// remedy. `height_free` as in FitForDiagnostics.
std::vector<std::string> DiagnosticWarnings(
    const Network& network, const std::vector<RadarDiagnostics>& diagnostics,
    const BatchModel& model, bool height_free);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_DIAGNOSTICS_H_
