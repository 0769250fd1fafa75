// The batch calibration problem as a Ceres problem: what is estimated
// (BatchModel), where the unknowns live (BatchParameters) and how the residual
// blocks are built. Shared by the batch estimator and by the Cramer-Rao bound,
// which evaluates the same model at the truth.
#ifndef RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_
#define RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_

#include <ceres/ceres.h>

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "radarcal/core/azimuth_model.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/noise_sigmas.h"
#include "radarcal/estimators/telemetry_model.h"

namespace radarcal {

// What is estimated and what is held fixed (kept apart from how it is solved).
struct BatchModel {
  double knot_interval_s = 1.0;  // spacing of the trajectory knots
  // A gap longer than this with no measurement from any radar splits the
  // trajectory into independent segments (the biases stay shared).
  double segment_gap_s = 30.0;
  // Motion prior: sigma of the knot-mean acceleration.
  double accel_sigma_mps2 = 2.0;
  // Drone height (ENU up) for 2D radars: known and fixed when set, else one
  // estimated constant. Ignored when radars measure elevation (knots are then
  // 3D).
  std::optional<double> target_height_m;
  // An estimated height gets a weak Gaussian prior: mean this far above the
  // mean antenna height, sigma height_prior_sigma_m. Two 2D radars (or
  // unmodelled range biases) leave the height nearly unobservable; without the
  // prior the solver wanders along that valley or sinks to the antenna height,
  // where d(range)/dh = 0.
  double height_above_antennas_m = 20.0;
  double height_prior_sigma_m = 30.0;
  bool estimate_range_bias = false;
  double range_bias_prior_sigma_m = 10.0;
  bool estimate_time_offset = false;
  double time_offset_prior_sigma_s = 1.0;
  // Use the hand-written Jacobian for 2D knots (same model as the autodiff
  // functor).
  bool analytic_derivatives = true;
  // Azimuth error terms estimated beyond each radar's constant bias
  // (core/azimuth_model.h), each with a zero-mean Gaussian prior: the
  // harmonic coefficients with sigma azimuth_harmonic_prior_sigma_deg, the
  // range slope with azimuth_range_slope_prior_sigma_deg_per_km. None: the
  // constant model, built exactly as before these terms existed.
  std::array<bool, kNumAzimuthTerms> azimuth_terms{};
  // --azimuth_model=auto: start from the constant model and add, radar by
  // radar, the terms its residual diagnostics call for (batch.h).
  bool auto_azimuth_model = false;
  // Per radar, the terms that radar gets (set by the automatic choice; empty:
  // azimuth_terms for every radar).
  std::vector<std::array<bool, kNumAzimuthTerms>> radar_azimuth_terms;
  double azimuth_harmonic_prior_sigma_deg = 5.0;
  double azimuth_range_slope_prior_sigma_deg_per_km = 2.0;
  // The drone log's terms, used when the log carries one.
  TelemetryModel telemetry;

  bool Check(std::string* why) const;
  // The terms radar r estimates, in AzimuthTerm order.
  std::vector<int> AzimuthTermList(int r) const;
  const std::array<bool, kNumAzimuthTerms>& AzimuthTermsOf(int r) const;
  // True when some radar estimates a term.
  bool HasAzimuthTerms() const;
};

// Parses a list of azimuth terms: "constant", or a comma-separated list of
// "harmonic" (first bearing harmonic), "harmonic2" (first and second) and
// "range" (a slope in range); false with a reason otherwise.
bool ParseAzimuthModel(const std::string& text,
                       std::array<bool, kNumAzimuthTerms>* terms,
                       std::string* why);
// --azimuth_model: "auto" or such a list, into `model`.
bool ParseAzimuthModelOption(const std::string& text, BatchModel* model,
                             std::string* why);
// The inverse: "constant" or the list.
std::string AzimuthModelName(const std::array<bool, kNumAzimuthTerms>& terms);

// The mean clock offset is held at zero this tightly (only differences are
// observable; see MeanClockOffsetError).
inline constexpr double kMeanClockOffsetSigmaS = 1e-4;

// The trajectory's knot times. Knots are uniform within a segment,
// t = segment start + j dt; a gap longer than BatchModel::segment_gap_s in
// which no radar sees the drone ends a segment, so knots exist only where
// there is data and the motion prior never bridges such a gap. Knot indices
// run over all segments in time order.
struct KnotGrid {
  struct Segment {
    double start_s = 0.0;
    int first_knot = 0;
    int count = 0;  // >= 2
    int measurements = 0;
  };
  double interval_s = 1.0;
  int count = 0;  // knots in all segments
  std::vector<Segment> segments;

  // The grid for `times_s` (sorted): one segment per stretch without a gap
  // longer than gap_s, each with at least 2 knots covering its stamps. Fails
  // (with a reason) when the times are empty or the grid would exceed
  // limits::kMaxKnots.
  static bool ForTimes(const std::vector<double>& times_s, double interval_s,
                       double gap_s, KnotGrid* grid, std::string* why);

  double Time(int k) const;
  // Index a of the knot pair (a, a + 1) of one segment bracketing t: the
  // segment that starts last at or before t (the first if none), a clamped
  // into it.
  int Bracket(double time_s) const;
  // Index of the segment holding knot k.
  int SegmentOf(int k) const;
  // True when knot k is the last of its segment.
  bool EndsSegment(int k) const;
};

// The knot grid of the batch estimator for `log` and `model` (the same rule
// for the estimate and for the bound).
bool BatchGrid(const FlightLog& log, const BatchModel& model, KnotGrid* grid,
               std::string* why);

// Mean and largest of the network's antenna heights (ENU up).
double MeanAntennaHeight(const Network& network);
double MaxAntennaHeight(const Network& network);

// The prior mean (and initial value) of an unknown drone height for `network`.
double HeightPriorMean(const Network& network, const BatchModel& model);

// All unknowns in one contiguous vector. Memory layout:
// clang-format off
//   [knot 0 | knot 1 | ... | knot K-1]  K blocks of D = knot_dim doubles
//                                       (D = 2: east, north; D = 3: + up)
//   [height]                            1 double: drone ENU up (when D = 2)
//   [azimuth bias 0 .. n-1]             n blocks of 1 (rad)
//   [range bias 0 .. n-1]               n blocks of 1 (m)
//   [time offset 0 .. n-1]              n blocks of 1 (s)
//   [azimuth terms 0 .. n-1]            n x kNumAzimuthTerms blocks of 1
//                                       (rad, rad/m; core/azimuth_model.h)
// clang-format on
class BatchParameters {
 public:
  BatchParameters() = default;
  BatchParameters(int num_knots, int knot_dim, int num_radars);

  int num_knots() const { return num_knots_; }
  int knot_dim() const { return knot_dim_; }
  int num_radars() const { return num_radars_; }

  double* knot(int k) { return values_.data() + k * knot_dim_; }
  const double* knot(int k) const { return values_.data() + k * knot_dim_; }
  double* height() { return values_.data() + HeightOffset(); }
  const double* height() const { return values_.data() + HeightOffset(); }
  double* azimuth_bias(int r) {
    return values_.data() + HeightOffset() + 1 + r;
  }
  const double* azimuth_bias(int r) const {
    return values_.data() + HeightOffset() + 1 + r;
  }
  double* range_bias(int r) { return azimuth_bias(r) + num_radars_; }
  const double* range_bias(int r) const {
    return azimuth_bias(r) + num_radars_;
  }
  double* time_offset(int r) { return azimuth_bias(r) + 2 * num_radars_; }
  const double* time_offset(int r) const {
    return azimuth_bias(r) + 2 * num_radars_;
  }

  double* azimuth_term(int r, int term) {
    return azimuth_bias(0) + 3 * num_radars_ + r * kNumAzimuthTerms + term;
  }
  const double* azimuth_term(int r, int term) const {
    return azimuth_bias(0) + 3 * num_radars_ + r * kNumAzimuthTerms + term;
  }
  // The drone log's unknowns (estimators/telemetry.cc): [0] clock offset (s,
  // NaN until the clock search set it), [1..3] position offset east, north,
  // up (m), [4] the number of fixes in the problem.
  double* telemetry() { return telemetry_; }
  const double* telemetry() const { return telemetry_; }

  // True when `block` is one of the knots.
  bool IsKnot(const double* block) const {
    return num_knots_ > 0 && block >= knot(0) && block <= knot(num_knots_ - 1);
  }

  // Drone position (ENU) at knot k; for 2D knots the up coordinate is the
  // height.
  Eigen::Vector3d KnotPosition(int k) const;

 private:
  int HeightOffset() const { return num_knots_ * knot_dim_; }

  int num_knots_ = 0;
  int knot_dim_ = 2;
  int num_radars_ = 0;
  std::vector<double> values_;
  double telemetry_[5] = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0,
                          0.0, 0.0};
};

// Residual block ids of a built problem, for evaluation and bookkeeping.
struct BatchBlocks {
  // Aligned with the log's rows.
  std::vector<ceres::ResidualBlockId> measurements;
  std::vector<ceres::ResidualBlockId> priors;  // motion and nuisance priors
  // Parameter blocks that are estimated (not held constant), in layout order.
  std::vector<double*> variable_parameters;
};

// Adds every residual of `log` (measurements, motion prior, nuisance priors) to
// `problem`, over the blocks of `parameters`. `losses[r]` (may be null) is
// applied to radar r's measurement blocks (an empty `losses`: none); the
// problem must not own them. Radars without
// measurements keep their blocks out of the problem. `sigmas`, `grid` and
// `parameters` must outlive `problem`. The measurement residuals read
// `sigmas` at every evaluation: an entry changed in place (the vector not
// resized) rewhitens them without a rebuild.
void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid,
                       const std::vector<ceres::LossFunction*>& losses,
                       BatchParameters* parameters, ceres::Problem* problem,
                       BatchBlocks* blocks);

// The drone log's fixes as measurements of the knots, its clock offset and
// position offset (estimators/telemetry.cc); nothing without a log.
void AddTelemetry(const FlightLog& log, const TelemetryModel& model,
                  const KnotGrid& grid, BatchParameters* parameters,
                  ceres::Problem* problem, BatchBlocks* blocks);

// Problem options for BuildBatchProblem: the problem owns the cost functions
// but not the loss functions.
ceres::Problem::Options BatchProblemOptions();

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BATCH_PROBLEM_H_
