// What the batch estimator estimates and holds fixed (BatchModel), the noise
// sigmas it whitens with and its trajectory knot grid: the public side of the
// batch problem (batch_problem.h builds the Ceres problem from them; not
// installed).
#ifndef RADARCAL_ESTIMATORS_BATCH_MODEL_H_
#define RADARCAL_ESTIMATORS_BATCH_MODEL_H_

#include <array>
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
  // --model as given (model_choice.h): it set the height, azimuth, range-bias
  // and clock-offset fields below, which explicit per-component flags may
  // then override. The default, auto, chooses every component.
  std::string model = "auto";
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
  // --height_model=profile: the drone height of 2D radars is estimated at
  // every knot (the knots are then 3D, as with 3D radars) under a vertical
  // motion prior of sigma vertical_motion_sigma_mps2; the prior above then
  // holds each segment's mean height (each knot's prior sigma is
  // height_prior_sigma_m times the root of its segment's knot count). No
  // effect when radars measure elevation. False: one constant height.
  bool height_profile = false;
  // --height_model=auto: the constant height, or the profile when the constant
  // fit's height-change diagnostic fails (batch.h).
  bool auto_height_model = true;
  double vertical_motion_sigma_mps2 = 0.1;
  bool estimate_range_bias = false;
  double range_bias_prior_sigma_m = 10.0;
  bool estimate_time_offset = false;
  double time_offset_prior_sigma_s = 1.0;
  // --model=auto's range bias and clock offset (model_choice.h): start
  // without them and add them per radar where the residual tests call for
  // them and a refit supports them. An explicit --estimate_range_bias or
  // --estimate_time_offset clears its flag.
  bool auto_range_bias = true;
  bool auto_time_offset = true;
  // Per radar, whether it estimates a range bias / clock offset (set by the
  // automatic choice; empty: estimate_range_bias / estimate_time_offset for
  // every radar). Clock offsets are held to a zero mean only when every radar
  // with data estimates one; otherwise those held at 0 s are the reference.
  std::vector<bool> radar_range_bias;
  std::vector<bool> radar_time_offset;
  // Use the hand-written Jacobian for 2D knots (same model as the autodiff
  // functor).
  bool analytic_derivatives = true;
  // Azimuth error terms estimated beyond each radar's constant bias
  // (core/azimuth_model.h), each with a zero-mean Gaussian prior: the
  // harmonic coefficients with sigma azimuth_harmonic_prior_sigma_deg, the
  // range slope with azimuth_range_slope_prior_sigma_deg_per_km, each
  // component of the tilt (3D radars only, TiltOnlyWithElevations) with
  // azimuth_tilt_prior_sigma_deg. None: the
  // constant model, built exactly as before these terms existed.
  std::array<bool, kNumAzimuthTerms> azimuth_terms{};
  // --azimuth_model=auto: start from the constant model and add, radar by
  // radar, the terms its residual diagnostics call for (batch.h).
  bool auto_azimuth_model = true;
  // Per radar, the terms that radar gets (set by the automatic choice; empty:
  // azimuth_terms for every radar).
  std::vector<std::array<bool, kNumAzimuthTerms>> radar_azimuth_terms;
  double azimuth_harmonic_prior_sigma_deg = 5.0;
  double azimuth_range_slope_prior_sigma_deg_per_km = 2.0;
  double azimuth_tilt_prior_sigma_deg = 3.0;
  // The drone log's terms, used when the log carries one.
  TelemetryModel telemetry;

  bool Check(std::string* why) const;
  // The terms radar r estimates, in AzimuthTerm order.
  std::vector<int> AzimuthTermList(int r) const;
  const std::array<bool, kNumAzimuthTerms>& AzimuthTermsOf(int r) const;
  // True when some radar estimates a term.
  bool HasAzimuthTerms() const;
  // Whether radar r estimates a range bias / a clock offset
  // (model_choice.cc).
  bool EstimatesRangeBias(int r) const;
  bool EstimatesTimeOffset(int r) const;
  // True when some radar does.
  bool AnyRangeBias() const;
  bool AnyTimeOffset() const;
};

// The items of a comma-separated option value ("" items included).
std::vector<std::string> CommaItems(const std::string& text);

// Parses a list of azimuth terms: "constant", or a comma-separated list of
// "harmonic" (first bearing harmonic), "harmonic2" (first and second),
// "range" (a slope in range) and "tilt" (the antenna's levelling error, 3D
// radars); false with a reason otherwise.
bool ParseAzimuthModel(const std::string& text,
                       std::array<bool, kNumAzimuthTerms>* terms,
                       std::string* why);
// --azimuth_model: "auto" or such a list, into `model`.
bool ParseAzimuthModelOption(const std::string& text, BatchModel* model,
                             std::string* why);
// The inverse: "constant" or the list.
std::string AzimuthModelName(const std::array<bool, kNumAzimuthTerms>& terms);

// `model` with the tilt left out for every radar of `log` without an
// elevation (a 2D radar: the tilt's signature is in the elevations, and its
// azimuth lever tan(E) needs them); their ids in `left_out`.
BatchModel TiltOnlyWithElevations(const FlightLog& log, const BatchModel& model,
                                  std::vector<std::string>* left_out);

// --height_model: "constant", "profile" or "auto", into `model`.
bool ParseHeightModelOption(const std::string& text, BatchModel* model,
                            std::string* why);
// The inverse.
std::string HeightModelName(const BatchModel& model);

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

// Mean of the network's antenna heights (ENU up).
double MeanAntennaHeight(const Network& network);

// The lowest height (ENU up) an unknown drone height of 2D radars may take:
// the lowest of the radars' floors, a radar's floor being its stated ground
// (RadarSite::ground_up_m) or, where network.json states none, 1 m above its
// antenna. 2D ranges see (h - antenna up)^2 only, so one antenna cannot tell
// above from below; radars at different heights can, and the bound keeps the
// drone out of the ground's mirror image. Antennas all at one height and no
// ground stated: above them, as before ground heights existed.
double DroneHeightLowerBound(const Network& network);

// True when the drone height of `log`'s 2D radars is a per-knot profile
// (BatchModel::height_profile, and no radar measures elevation).
bool HeightProfileFor(const FlightLog& log, const BatchModel& model);
// The knots' dimension: 3 with elevations or a height profile, else 2.
int KnotDim(const FlightLog& log, const BatchModel& model);

// The prior mean (and initial value) of an unknown drone height for `network`.
double HeightPriorMean(const Network& network, const BatchModel& model);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_BATCH_MODEL_H_
