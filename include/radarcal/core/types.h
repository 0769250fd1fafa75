// The data every layer shares: the radar network, the measurements of one
// calibration flight, and the calibration an estimator returns. ENU metres,
// radians, seconds.
#ifndef RADARCAL_CORE_TYPES_H_
#define RADARCAL_CORE_TYPES_H_

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "radarcal/core/azimuth_model.h"
#include "radarcal/core/geodetic_point.h"
#include "radarcal/core/telemetry.h"

namespace radarcal {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One radar: its antenna position (known from GNSS) and, when the operator
// knows them, its noise sigmas. A NaN sigma means "not given": the batch
// estimator then estimates it.
struct RadarSite {
  std::string id;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();  // antenna, ENU
  double range_sigma_m = kNaN;        // 1-sigma slant-range noise
  double azimuth_sigma_rad = kNaN;    // 1-sigma azimuth noise
  double elevation_sigma_rad = kNaN;  // 1-sigma elevation noise (3D radars)
  // ENU up of the ground at the radar, at or below the antenna (NaN: not
  // stated). The batch estimator holds a 2D network's drone above the lowest
  // ground (batch_problem.h, DroneHeightLowerBound).
  double ground_up_m = kNaN;
  // What the radar's azimuth zero is: "true", "magnetic", "grid", "platform",
  // or "" (not stated; taken as true north). The bias estimated against the
  // network's ENU frame includes the difference to true north.
  std::string north_datum;
  std::string sapient_node_id;  // the SAPIENT node UUID, "" if none
  int asterix_sac = -1;         // ASTERIX System Area Code, -1 if none
  int asterix_sic = -1;         // ASTERIX System Identification Code
};

// The north datums network.json accepts (RadarSite::north_datum).
bool IsKnownNorthDatum(const std::string& datum);

// The radars of one deployment. `origin` is set when the file gave one;
// geodetic radar positions have already been converted to ENU about it.
struct Network {
  std::optional<GeodeticPoint> origin;
  std::vector<RadarSite> radars;

  // Index of the radar with this id, or -1.
  int FindRadar(const std::string& id) const;
};

// One calibration warning per radar whose north is not true north: a magnetic
// datum puts the declination into the correction, a platform datum the
// vehicle's heading, a grid datum the grid convergence.
std::vector<std::string> NorthDatumWarnings(const Network& network);

// One detection as the radar reported it: slant range, its own (uncorrected)
// azimuth and, for 3D radars, elevation (NaN when the radar measures none).
struct Measurement {
  double time_s = 0.0;
  int radar = -1;  // index into Network::radars
  double range_m = 0.0;
  double azimuth_rad = 0.0;     // clockwise from the radar's own north
  double elevation_rad = kNaN;  // NaN: not measured
  std::string track_id;         // empty: not given
  int line = 0;  // 1-based line in the source file, 0 if synthetic
  // 0-based index among the file's data rows (header, comment and blank
  // lines not counted: the index pandas' read_csv(comment="#") gives it);
  // -1 if synthetic.
  int row = -1;

  bool HasElevation() const { return !std::isnan(elevation_rad); }
};

// A calibration flight: the network and its measurements, sorted by time
// (stable, so rows with equal times keep their file order).
struct FlightLog {
  Network network;
  std::vector<Measurement> measurements;
  DroneTelemetry telemetry;  // the drone's own GNSS log, if given

  // Number of measurements of each radar, indexed like network.radars.
  std::vector<int> CountPerRadar() const;
  // Number of distinct radars that have at least one measurement.
  int RadarsSeen() const;
  // True when any measurement carries an elevation.
  bool HasElevation() const;
};

// One stretch of the drone's trajectory between gaps in which no radar saw it
// (batch estimator; the motion prior does not bridge a gap).
struct TrajectorySegment {
  double start_s = 0.0;  // first knot
  double end_s = 0.0;    // last knot
  int knots = 0;
  int measurements = 0;
};

// Outcome of an estimator. Only kConverged results carry numbers a user may
// apply.
enum class CalibrationStatus { kConverged, kFailed };

// "converged" / "failed", the strings used in calibration.json.
const char* CalibrationStatusName(CalibrationStatus status);

// Eq. (23): the correction of a radar is the negative of its azimuth bias
// (measured = true + bias; corrected = measured + correction), wrapped to
// (-pi, pi]; and back.
double CorrectionFromBias(double bias_rad);
double BiasFromCorrection(double correction_rad);

// One test of a radar's post-fit residuals (estimators/diagnostics.h): a
// score test of one unmodelled effect, or of the noise sigma.
struct DiagnosticTest {
  std::string name;     // e.g. "azimuth_bearing_harmonic1"
  bool tested = false;  // false: does not apply or cannot be tested (`note`)
  std::string note;     // why not tested, or what the test allowed for
  // The statistic and its law under "no such effect": "F" (dof1, dof2) or
  // "chi2" (dof1); p_value = P(statistic >= observed).
  std::string distribution;
  double statistic = kNaN;
  double dof1 = kNaN;
  double dof2 = kNaN;
  double p_value = kNaN;
  // The same test once the radar's strongest effect (`given`) is allowed for;
  // NaN for that effect itself.
  std::string given;
  double conditional_p_value = kNaN;
  bool failed = false;  // the effect is there (see diagnostics.h for the rule)
  // The estimated effect in `unit` (an amplitude, slope, offset or ratio) and
  // its 1-sigma, and the raw coefficients of the test's regressors.
  std::string unit;
  double effect = kNaN;
  double effect_sigma = kNaN;
  std::vector<double> coefficients;
  std::vector<double> coefficient_sigmas;
};

// The residual diagnostics of one radar (batch estimator).
struct RadarDiagnostics {
  bool computed = false;
  int residuals = 0;          // inlier measurements tested
  double p_threshold = kNaN;  // a test fails below this p-value
  // Per component (range, azimuth, elevation): lag-1 autocorrelation of the
  // residuals once every tested effect is removed, and the factor their
  // variance was inflated by for it (1: none).
  double range_autocorrelation = kNaN;
  double azimuth_autocorrelation = kNaN;
  double elevation_autocorrelation = kNaN;
  double range_variance_inflation = kNaN;
  double azimuth_variance_inflation = kNaN;
  double elevation_variance_inflation = kNaN;
  std::vector<DiagnosticTest> tests;

  // The test of this name, or null.
  const DiagnosticTest* Find(const std::string& name) const;
};

// How the route spread one radar's measurements, against what its azimuth
// error terms need to be told apart from its bias (batch, radars with terms);
// NaN where it does not apply.
struct RouteSpread {
  double bearing_span_rad = kNaN;  // the arc its bearings to the track span
  double range_mean_m = kNaN;      // its measured ranges' mean and sd
  double range_sd_m = kNaN;
  // The spread that would separate its terms (estimators/
  // azimuth_model_choice.h): bearings evenly over this arc, ranges with this
  // sd about the same mean; NaN for a family of terms it does not have.
  double needed_bearing_span_rad = kNaN;
  double needed_range_sd_m = kNaN;
  // False when the route does not separate its terms from its bias (the bias
  // sigma grows more than kTermInflationLimit times by them).
  bool separated = true;
};

// The result for one radar. Optional estimates are NaN when not estimated.
struct RadarCalibration {
  std::string id;
  double azimuth_correction_rad = kNaN;        // c = -bias (Eq. 23)
  double azimuth_correction_sigma_rad = kNaN;  // 1-sigma of c
  // Detections of this radar in the log the estimator was given; of them,
  // those that entered the estimate (batch: fitted and not outliers;
  // epoch_average: read by the interpolation of a solved common epoch), and
  // those the estimator rejected as outliers (batch; epoch_average has no
  // outlier rejection: 0).
  int detections = 0;
  int detections_used = 0;
  int outliers = 0;
  double range_bias_m = kNaN;  // measured range = true range + range_bias_m
  double range_bias_sigma_m = kNaN;
  double time_offset_s = kNaN;  // stamped time = true time + time_offset_s
  double time_offset_sigma_s = kNaN;
  double range_sigma_m = kNaN;        // noise sigma used for whitening
  double azimuth_sigma_rad = kNaN;    // noise sigma used for whitening
  double elevation_sigma_rad = kNaN;  // noise sigma used (3D radars)
  bool sigmas_estimated = false;      // true when the sigmas came from the data
  // The two sigmas of the correction (the reported one is chosen by the
  // batch option covariance): the noise model's, and the sandwich's.
  double azimuth_correction_model_sigma_rad = kNaN;
  double azimuth_correction_sandwich_sigma_rad = kNaN;
  // The fitted inlier/clutter mixture (batch with loss mixture): the share of
  // clutter and the half-widths of its window; NaN when not fitted.
  double clutter_share = kNaN;
  double clutter_range_spread_m = kNaN;
  double clutter_azimuth_spread_rad = kNaN;
  RadarDiagnostics diagnostics;  // residual tests (batch)
  // The azimuth error terms beyond the bias (core/azimuth_model.h) and their
  // sigmas; NaN for a term not in the model. The correction of a measurement
  // is then TrueBearing(measured, -correction, terms, range) - measured (with
  // tilt, TrueBearingElevation, which corrects the elevation too).
  AzimuthTerms azimuth_terms = NoAzimuthTerms();
  AzimuthTerms azimuth_term_sigmas = NoAzimuthTerms();
  // The bias's model sigma over what it would be with the terms known: how
  // well the route separates them from the bias (1: fully).
  double azimuth_term_inflation = kNaN;
  RouteSpread route_spread;  // radars with terms
  bool HasAzimuthTerms() const;
};

// One test of the automatic model choice (batch, --model=auto): a term added
// to a radar, its Wald test and separation, and whether it was kept.
struct ModelTest {
  std::string term;         // "range_bias", "clock_offset"
  std::string radar;        // the radar's id
  double statistic = kNaN;  // Wald: (estimate / sigma)^2, chi-square 1 dof
  double p_value = kNaN;    // of the statistic
  // The growth of its radar's bias sigma and of the drone height's sigma over
  // the fit without it (NaN: no such fit, or no estimated height).
  double inflation = kNaN;
  double height_inflation = kNaN;
  bool kept = false;
  std::string reason;  // why it was dropped ("" when kept)
};

// What an estimator returns: one entry per radar of the network, in network
// order.
struct Calibration {
  std::string estimator;  // "batch", "epoch_average"
  CalibrationStatus status = CalibrationStatus::kFailed;
  std::string message;  // why it failed, or a short summary
  std::vector<RadarCalibration> radars;
  std::vector<std::string> warnings;  // observability and data warnings
  // The azimuth model fitted ("constant", a list, or "auto: ..." with what the
  // automatic choice did per radar); empty for the baseline.
  std::string azimuth_model;
  // The drone height model of a 2D network ("constant", "profile", or
  // "auto: ..." with what the automatic choice did); empty for the baseline
  // and for 3D radars, whose knots always carry the height.
  std::string height_model;
  // True when that model put the height at every knot (a 2D profile).
  bool height_profile = false;
  // Each radar's range bias and clock offset ("constant", a list, or "auto:
  // ..." with what the automatic choice did per radar); empty for the
  // baseline.
  std::string nuisance_model;
  // The tests of the automatic choice of range bias and clock offset.
  std::vector<ModelTest> model_tests;

  // Solver report. `iterations` counts what `iterations_key` names, the key
  // it has in the files: "lm_iterations" (batch: Levenberg-Marquardt
  // iterations summed over its solves) or "gauss_newton_iterations"
  // (epoch_average: Gauss-Newton iterations summed over its epochs).
  int iterations = 0;
  std::string iterations_key = "iterations";
  double solve_time_s = 0.0;
  std::string termination;

  // Estimator-specific counts; -1 when they do not apply.
  int epochs_used = -1;      // epoch_average: common epochs solved
  int epochs_dropped = -1;   // epoch_average: epochs that hit the iteration cap
  int epochs_singular = -1;  // epoch_average: epochs the geometry left open
  int knots = -1;            // batch: trajectory knots
  double knot_interval_s = kNaN;  // batch: knot spacing within a segment
  std::vector<TrajectorySegment> segments;  // batch: the trajectory's pieces
  int excluded = 0;  // batch: rows left out, isolated in too short a segment

  // Drone height used or estimated (ENU up); with a height profile, the
  // profile's mean over the knots (no sigma).
  double target_height_m = kNaN;
  double target_height_sigma_m = kNaN;
  // With a drone log (estimators/telemetry.h): fixes used, the log's clock
  // offset (stamped = true + offset) and its constant position offset
  // (log = true + offset, ENU); NaN when not estimated.
  int telemetry_fixes = 0;
  double telemetry_clock_offset_s = kNaN;
  double telemetry_clock_offset_sigma_s = kNaN;
  Eigen::Vector3d telemetry_offset_enu_m = Eigen::Vector3d::Constant(kNaN);
  // The horizontal and vertical sigma given to the fixes whose log states
  // none (NaN: every fix states its own), estimated from the log or the
  // default.
  Eigen::Vector2d telemetry_fix_sigma_m = Eigen::Vector2d::Constant(kNaN);
  bool telemetry_fix_sigma_estimated = false;

  bool IsUsable() const { return status == CalibrationStatus::kConverged; }
};

// A failed result of `estimator`: one entry per radar of the network, with its
// id and no numbers, and the reason in `message`.
Calibration FailedCalibration(const Network& network,
                              const std::string& estimator,
                              const std::string& message);

// A drone position at one time (trajectory.csv, trajectory_truth.csv). Sigmas
// are NaN when unknown.
struct TrajectorySample {
  double time_s = 0.0;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_enu_m = Eigen::Vector3d::Constant(kNaN);
};

// The fit of one measurement (residuals.csv): measured minus modelled.
struct ResidualRecord {
  double time_s = 0.0;
  int radar = -1;
  double range_residual_m = 0.0;
  double azimuth_residual_rad = 0.0;
  double elevation_residual_rad = kNaN;  // NaN without elevation
  // The same divided by the noise sigmas of the fit (NaN: not measured or
  // not fitted).
  double range_whitened = kNaN;
  double azimuth_whitened = kNaN;
  double elevation_whitened = kNaN;
  double robust_weight = 1.0;  // loss-function weight at the solution
  bool outlier = false;
  // Left out of the fit: isolated in a segment too short to fix the drone
  // (residuals NaN, counted as an outlier).
  bool excluded = false;
};

// One epoch's solution of the paper's estimator (epoch_deltas.csv).
struct EpochSolution {
  double time_s = 0.0;
  Eigen::Vector2d position_en_m = Eigen::Vector2d::Zero();
  std::vector<double> delta_rad;  // per radar: azimuth error at this epoch
  int iterations = 0;
  bool singular = false;  // the epoch's geometry does not determine it
};

// What the simulator drew for one radar (truth.json).
struct RadarTruth {
  std::string id;
  // Measured = true + bias; expected correction = -bias.
  double azimuth_bias_rad = 0.0;
  double range_bias_m = 0.0;
  double time_offset_s = 0.0;
  double range_sigma_m = 0.0;
  double azimuth_sigma_rad = 0.0;
  double elevation_sigma_rad = kNaN;  // NaN for 2D radars
  double scan_rate_hz = 0.0;
  double scan_phase_s = 0.0;  // time of the first scan after the flight starts
  // Deviations from the estimators' model (problems/README.md), 0 when off.
  // Student-t degrees of freedom of the azimuth / range noise (0: Gaussian);
  // the sigmas above are then the t scales.
  double azimuth_noise_dof = 0.0;
  double range_noise_dof = 0.0;
  // Azimuth error a1 cos(b) + b1 sin(b) + a2 cos(2b) + b2 sin(2b) of the true
  // bearing b, and k * slant range.
  double azimuth_harmonic1_cos_rad = 0.0, azimuth_harmonic1_sin_rad = 0.0;
  double azimuth_harmonic2_cos_rad = 0.0, azimuth_harmonic2_sin_rad = 0.0;
  double azimuth_range_slope_rad_per_m = 0.0;
  // Levelling error: the antenna's up axis leans by tilt_rad toward the
  // azimuth tilt_direction_rad (clockwise from north).
  double tilt_rad = 0.0;
  double tilt_direction_rad = 0.0;
  // The five above and the tilt as core/azimuth_model.h terms.
  AzimuthTerms Terms() const;
};

// The truth behind one simulated flight.
struct SimulationTruth {
  std::string problem;  // problem name
  unsigned long long seed = 0;
  double target_height_m = 0.0;  // ENU up of the drone (time mean if it varies)
  double flight_duration_s = 0.0;
  // The network's stated sigmas are the drawn ones times this (an operator's
  // wrong sigma); NaN when the problem states none.
  double stated_sigma_scale = kNaN;
  std::vector<RadarTruth> radars;
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_TYPES_H_
