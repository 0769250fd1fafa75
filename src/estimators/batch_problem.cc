// Construction of the batch problem: one parameter block per knot and per radar
// unknown, one residual block per measurement, motion prior over knot triples.
#include "radarcal/estimators/batch_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radarcal/core/limits.h"
#include "radarcal/estimators/cost_functions.h"

namespace radarcal {
bool BatchModel::Check(std::string* why) const {
  auto fail = [why](const std::string& reason) {
    *why = reason;
    return false;
  };
  if (!(knot_interval_s >= 0.01 && knot_interval_s <= 60.0)) {
    return fail("knot_interval_s must lie in [0.01, 60]");
  }
  if (!(segment_gap_s >= 2.0 * knot_interval_s && segment_gap_s <= 1e6)) {
    return fail("segment_gap_s must lie in [2 knot_interval_s, 1e6]");
  }
  if (!(accel_sigma_mps2 > 0.0 && accel_sigma_mps2 <= 1e3)) {
    return fail("accel_sigma_mps2 must lie in (0, 1000]");
  }
  if (!(std::isfinite(height_above_antennas_m) &&
        std::abs(height_above_antennas_m) <= limits::kMaxAbsHeightM)) {
    return fail("height_above_antennas_m must lie in [-20000, 20000]");
  }
  if (!(height_prior_sigma_m > 0.0 && height_prior_sigma_m <= 1e5)) {
    return fail("height_prior_sigma_m must lie in (0, 1e5]");
  }
  if (!(vertical_motion_sigma_mps2 > 0.0 &&
        vertical_motion_sigma_mps2 <= 1e3)) {
    return fail("vertical_motion_sigma_mps2 must lie in (0, 1000]");
  }
  // auto with a known height has nothing to choose: the height is held.
  if (height_profile && target_height_m) {
    return fail("height_model=" + HeightModelName(*this) +
                " estimates the drone height; it cannot be combined with "
                "target_height_m");
  }
  if (target_height_m &&
      !(std::abs(*target_height_m) <= limits::kMaxAbsHeightM)) {
    return fail("target_height_m must lie in [-20000, 20000]");
  }
  if (!(range_bias_prior_sigma_m > 0.0 && range_bias_prior_sigma_m <= 1e5))
    return fail("range_bias_prior_sigma_m must lie in (0, 1e5]");
  if (!(time_offset_prior_sigma_s > 0.0 && time_offset_prior_sigma_s <= 1e5)) {
    return fail("time_offset_prior_sigma_s must lie in (0, 1e5]");
  }
  if (!(azimuth_harmonic_prior_sigma_deg > 0.0 &&
        azimuth_harmonic_prior_sigma_deg <= 30.0)) {
    return fail("azimuth_harmonic_prior_sigma_deg must lie in (0, 30]");
  }
  if (!(azimuth_range_slope_prior_sigma_deg_per_km > 0.0 &&
        azimuth_range_slope_prior_sigma_deg_per_km <= 60.0)) {
    return fail(
        "azimuth_range_slope_prior_sigma_deg_per_km must lie in (0, 60]");
  }
  if (!(azimuth_tilt_prior_sigma_deg > 0.0 &&
        azimuth_tilt_prior_sigma_deg <= 30.0)) {
    return fail("azimuth_tilt_prior_sigma_deg must lie in (0, 30]");
  }
  if (!telemetry.Check(why)) return false;
  return true;
}

const std::array<bool, kNumAzimuthTerms>& BatchModel::AzimuthTermsOf(
    int r) const {
  return r < static_cast<int>(radar_azimuth_terms.size())
             ? radar_azimuth_terms[r]
             : azimuth_terms;
}

std::vector<int> BatchModel::AzimuthTermList(int r) const {
  std::vector<int> list;
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    if (AzimuthTermsOf(r)[k]) list.push_back(k);
  }
  return list;
}

bool BatchModel::HasAzimuthTerms() const {
  auto any = [](const std::array<bool, kNumAzimuthTerms>& terms) {
    return std::find(terms.begin(), terms.end(), true) != terms.end();
  };
  if (radar_azimuth_terms.empty()) return any(azimuth_terms);
  return std::any_of(radar_azimuth_terms.begin(), radar_azimuth_terms.end(),
                     any);
}

bool ParseAzimuthModelOption(const std::string& text, BatchModel* model,
                             std::string* why) {
  model->auto_azimuth_model = text == "auto";
  if (model->auto_azimuth_model) {
    model->azimuth_terms.fill(false);
    return true;
  }
  return ParseAzimuthModel(text, &model->azimuth_terms, why);
}

std::vector<std::string> CommaItems(const std::string& text) {
  std::vector<std::string> items;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    items.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return items;
}

bool ParseAzimuthModel(const std::string& text,
                       std::array<bool, kNumAzimuthTerms>* terms,
                       std::string* why) {
  terms->fill(false);
  if (text == "constant") return true;
  for (const std::string& part : CommaItems(text)) {
    if (part == "harmonic" || part == "harmonic2") {
      (*terms)[kHarmonic1Cos] = (*terms)[kHarmonic1Sin] = true;
      if (part == "harmonic2")
        (*terms)[kHarmonic2Cos] = (*terms)[kHarmonic2Sin] = true;
    } else if (part == "range") {
      (*terms)[kRangeSlope] = true;
    } else if (part == "tilt") {
      (*terms)[kTiltEast] = (*terms)[kTiltNorth] = true;
    } else {
      *why = "azimuth_model: unknown term '" + part +
             "' (constant, or a comma-separated list of harmonic, harmonic2, "
             "range, tilt)";
      return false;
    }
  }
  return true;
}

std::string AzimuthModelName(const std::array<bool, kNumAzimuthTerms>& terms) {
  std::string name;
  auto add = [&name](const char* part) {
    name += (name.empty() ? "" : ",") + std::string(part);
  };
  if (terms[kHarmonic2Cos]) {
    add("harmonic2");
  } else if (terms[kHarmonic1Cos]) {
    add("harmonic");
  }
  if (terms[kRangeSlope]) add("range");
  if (terms[kTiltEast]) add("tilt");
  return name.empty() ? "constant" : name;
}

BatchModel TiltOnlyWithElevations(const FlightLog& log, const BatchModel& model,
                                  std::vector<std::string>* left_out) {
  left_out->clear();
  const int n = static_cast<int>(log.network.radars.size());
  std::vector<bool> elevations(n, false);
  for (const Measurement& m : log.measurements) {
    if (m.HasElevation()) elevations[m.radar] = true;
  }
  BatchModel adjusted = model;
  std::vector<std::array<bool, kNumAzimuthTerms>> terms;
  for (int r = 0; r < n; ++r) {
    terms.push_back(model.AzimuthTermsOf(r));
    if (!terms[r][kTiltEast] || elevations[r]) continue;
    terms[r][kTiltEast] = terms[r][kTiltNorth] = false;
    left_out->push_back(log.network.radars[r].id);
  }
  if (!left_out->empty()) adjusted.radar_azimuth_terms = terms;
  return adjusted;
}

bool ParseHeightModelOption(const std::string& text, BatchModel* model,
                            std::string* why) {
  if (text != "constant" && text != "profile" && text != "auto") {
    *why =
        "height_model: must be constant, profile or auto, got '" + text + "'";
    return false;
  }
  model->height_profile = text == "profile";
  model->auto_height_model = text == "auto";
  return true;
}

std::string HeightModelName(const BatchModel& model) {
  if (model.auto_height_model) return "auto";
  return model.height_profile ? "profile" : "constant";
}

bool KnotGrid::ForTimes(const std::vector<double>& times_s, double interval_s,
                        double gap_s, KnotGrid* grid, std::string* why) {
  *grid = KnotGrid();
  grid->interval_s = interval_s;
  if (times_s.empty()) {
    *why = "no measurements";
    return false;
  }
  size_t first = 0;
  for (size_t i = 1; i <= times_s.size(); ++i) {
    if (i < times_s.size() && times_s[i] - times_s[i - 1] <= gap_s) continue;
    // Knots needed for [times_s[first], times_s[i - 1]]; the ratio is checked
    // before it becomes an integer.
    const double intervals =
        std::ceil((times_s[i - 1] - times_s[first]) / interval_s);
    if (!(intervals + 1.0 + grid->count <= limits::kMaxKnots)) {
      *why = "the measurements would need more than " +
             std::to_string(limits::kMaxKnots) + " trajectory knots";
      *grid = KnotGrid();
      return false;
    }
    Segment segment;
    segment.start_s = times_s[first];
    segment.first_knot = grid->count;
    segment.count = std::max(2, 1 + static_cast<int>(intervals));
    segment.measurements = static_cast<int>(i - first);
    grid->count += segment.count;
    grid->segments.push_back(segment);
    first = i;
  }
  return true;
}

int KnotGrid::SegmentOf(int k) const {
  const auto it = std::upper_bound(
      segments.begin(), segments.end(), k,
      [](int knot, const Segment& s) { return knot < s.first_knot; });
  return static_cast<int>(it - segments.begin()) - 1;
}

double KnotGrid::Time(int k) const {
  const Segment& s = segments[SegmentOf(k)];
  return s.start_s + (k - s.first_knot) * interval_s;
}

bool KnotGrid::EndsSegment(int k) const {
  const Segment& s = segments[SegmentOf(k)];
  return k == s.first_knot + s.count - 1;
}

int KnotGrid::Bracket(double time_s) const {
  auto it = std::upper_bound(
      segments.begin(), segments.end(), time_s,
      [](double t, const Segment& s) { return t < s.start_s; });
  const Segment& s = it == segments.begin() ? segments.front() : *(it - 1);
  // Clamp in double first: far outside the segment the quotient need not fit
  // an int.
  const double a = std::floor((time_s - s.start_s) / interval_s);
  const double clamped = std::clamp(a, 0.0, static_cast<double>(s.count - 2));
  return s.first_knot + static_cast<int>(clamped);
}

bool BatchGrid(const FlightLog& log, const BatchModel& model, KnotGrid* grid,
               std::string* why) {
  std::vector<double> times;
  times.reserve(log.measurements.size());
  for (const Measurement& m : log.measurements) times.push_back(m.time_s);
  return KnotGrid::ForTimes(times, model.knot_interval_s, model.segment_gap_s,
                            grid, why);
}

double MeanAntennaHeight(const Network& network) {
  double sum = 0.0;
  for (const RadarSite& radar : network.radars) sum += radar.position_enu_m.z();
  return network.radars.empty() ? 0.0 : sum / network.radars.size();
}

double DroneHeightLowerBound(const Network& network) {
  double lowest = std::numeric_limits<double>::infinity();
  for (const RadarSite& radar : network.radars) {
    lowest = std::min(lowest, std::isnan(radar.ground_up_m)
                                  ? radar.position_enu_m.z() + 1.0
                                  : radar.ground_up_m);
  }
  return lowest;
}

bool HeightProfileFor(const FlightLog& log, const BatchModel& model) {
  return model.height_profile && !log.HasElevation();
}

int KnotDim(const FlightLog& log, const BatchModel& model) {
  return log.HasElevation() || HeightProfileFor(log, model) ? 3 : 2;
}

double HeightPriorMean(const Network& network, const BatchModel& model) {
  return MeanAntennaHeight(network) + model.height_above_antennas_m;
}

BatchParameters::BatchParameters(int num_knots, int knot_dim, int num_radars)
    : num_knots_(num_knots),
      knot_dim_(knot_dim),
      num_radars_(num_radars),
      values_(num_knots * knot_dim + 1 + (3 + kNumAzimuthTerms) * num_radars,
              0.0) {}

Eigen::Vector3d BatchParameters::KnotPosition(int k) const {
  const double* p = knot(k);
  return Eigen::Vector3d(p[0], p[1], knot_dim_ == 3 ? p[2] : *height());
}

ceres::Problem::Options BatchProblemOptions() {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  // Built programmatically from validated data: skip Ceres's per-block checks.
  options.disable_all_safety_checks = true;
  return options;
}

namespace {

// What the parts of one build share.
struct BuildContext {
  const FlightLog& log;
  const BatchModel& model;
  const std::vector<NoiseSigmas>& sigmas;
  const KnotGrid& grid;
  BatchParameters* p;
  TermSink* problem;
  BatchBlocks* blocks;
  std::vector<int> counts;  // measurements per radar

  // Radar-level blocks exist only for radars that measured something.
  bool HasData(int r) const { return counts[r] > 0; }
  int num_radars() const { return p->num_radars(); }
};

// The trajectory: one block per knot; the motion prior over knot triples of
// one segment (it never bridges a gap); with a height profile over the
// horizontal axes only (AddHeightProfile adds the vertical one).
void AddTrajectory(BuildContext& b) {
  const int dim = b.p->knot_dim();
  const bool profile = HeightProfileFor(b.log, b.model);
  for (int k = 0; k < b.grid.count; ++k) {
    b.problem->AddParameterBlock(b.p->knot(k), dim);
    b.blocks->variable_parameters.push_back(b.p->knot(k));
  }
  const double dt = b.grid.interval_s, sigma = b.model.accel_sigma_mps2;
  for (int k = 1; k + 1 < b.grid.count; ++k) {
    if (b.grid.EndsSegment(k - 1) || b.grid.EndsSegment(k)) continue;
    ceres::CostFunction* prior =
        dim == 2  ? MotionPriorError<2>::Create(dt, sigma)
        : profile ? MotionPriorError<3, 0, 2>::Create(dt, sigma)
                  : MotionPriorError<3>::Create(dt, sigma);
    b.blocks->priors.push_back(b.problem->AddResidualBlock(
        prior, nullptr, {b.p->knot(k - 1), b.p->knot(k), b.p->knot(k + 1)}));
  }
}

// The drone height of 2D knots: known and constant, or estimated with a weak
// prior and held above DroneHeightLowerBound.
void AddHeight(BuildContext& b) {
  if (b.p->knot_dim() != 2) return;
  double* height = b.p->height();
  b.problem->AddParameterBlock(height, 1);
  if (b.model.target_height_m) {
    b.problem->SetParameterBlockConstant(height);
    return;
  }
  b.problem->SetParameterLowerBound(height, 0,
                                    DroneHeightLowerBound(b.log.network));
  b.blocks->priors.push_back(b.problem->AddResidualBlock(
      ScalarPriorError::Create(HeightPriorMean(b.log.network, b.model),
                               b.model.height_prior_sigma_m),
      nullptr, {height}));
  b.blocks->variable_parameters.push_back(height);
}

// --height_model=profile with 2D radars: the knots' up coordinate is the drone
// height at that knot. Each is held above DroneHeightLowerBound and gets the
// height prior, widened by the root of its segment's knot count (together
// they hold the segment's mean height as the constant model's prior holds its
// one height); the vertical motion prior (the horizontal one's form, its own
// sigma) ties neighbours.
void AddHeightProfile(BuildContext& b) {
  if (!HeightProfileFor(b.log, b.model)) return;
  const double bound = DroneHeightLowerBound(b.log.network);
  const double mean = HeightPriorMean(b.log.network, b.model);
  for (const KnotGrid::Segment& segment : b.grid.segments) {
    const double sigma = b.model.height_prior_sigma_m *
                         std::sqrt(static_cast<double>(segment.count));
    for (int k = segment.first_knot; k < segment.first_knot + segment.count;
         ++k) {
      b.problem->SetParameterLowerBound(b.p->knot(k), 2, bound);
      b.blocks->priors.push_back(b.problem->AddResidualBlock(
          KnotHeightPriorError::Create(mean, sigma), nullptr, {b.p->knot(k)}));
    }
  }
  for (int k = 1; k + 1 < b.grid.count; ++k) {
    if (b.grid.EndsSegment(k - 1) || b.grid.EndsSegment(k)) continue;
    b.blocks->priors.push_back(b.problem->AddResidualBlock(
        VerticalMotionPriorError::Create(b.grid.interval_s,
                                         b.model.vertical_motion_sigma_mps2),
        nullptr, {b.p->knot(k - 1), b.p->knot(k), b.p->knot(k + 1)}));
  }
}

// Each radar's constant azimuth bias, the quantity the calibration is for.
void AddAzimuthBiases(BuildContext& b) {
  for (int r = 0; r < b.num_radars(); ++r) {
    if (!b.HasData(r)) continue;
    b.problem->AddParameterBlock(b.p->azimuth_bias(r), 1);
    b.blocks->variable_parameters.push_back(b.p->azimuth_bias(r));
  }
}

// Each radar's azimuth error terms beyond its bias (BatchModel::azimuth_terms),
// each a scalar block with a zero-mean prior.
void AddAzimuthTerms(BuildContext& b) {
  for (int r = 0; r < b.num_radars(); ++r) {
    if (!b.HasData(r)) continue;
    for (int term : b.model.AzimuthTermList(r)) {
      double* x = b.p->azimuth_term(r, term);
      b.problem->AddParameterBlock(x, 1);
      const double sigma =
          (term == kRangeSlope
               ? b.model.azimuth_range_slope_prior_sigma_deg_per_km
           : IsTiltTerm(term) ? b.model.azimuth_tilt_prior_sigma_deg
                              : b.model.azimuth_harmonic_prior_sigma_deg) /
          AzimuthTermUnitScale(term);
      b.blocks->priors.push_back(b.problem->AddResidualBlock(
          ScalarPriorError::Create(0.0, sigma), nullptr, {x}));
      b.blocks->variable_parameters.push_back(x);
    }
  }
}

// One scalar nuisance per radar (a range bias, a clock offset): estimated with
// a zero-mean prior of `prior_sigma` where `estimate` says so, else held at
// zero. Returns the estimated blocks, which are also appended to the variable
// blocks; `all` tells whether every radar with data estimates one.
std::vector<double*> AddRadarScalars(BuildContext& b,
                                     double* (*block)(BatchParameters*, int),
                                     bool (BatchModel::*estimate)(int) const,
                                     double prior_sigma, bool* all = nullptr) {
  std::vector<double*> estimated;
  if (all != nullptr) *all = true;
  for (int r = 0; r < b.num_radars(); ++r) {
    if (!b.HasData(r)) continue;
    double* x = block(b.p, r);
    b.problem->AddParameterBlock(x, 1);
    if (!(b.model.*estimate)(r)) {
      if (all != nullptr) *all = false;
      b.problem->SetParameterBlockConstant(x);
      continue;
    }
    b.blocks->priors.push_back(b.problem->AddResidualBlock(
        ScalarPriorError::Create(0.0, prior_sigma), nullptr, {x}));
    estimated.push_back(x);
  }
  b.blocks->variable_parameters.insert(b.blocks->variable_parameters.end(),
                                       estimated.begin(), estimated.end());
  return estimated;
}

// Each radar's constant range bias.
void AddRangeBiases(BuildContext& b) {
  AddRadarScalars(
      b, [](BatchParameters* p, int r) { return p->range_bias(r); },
      &BatchModel::EstimatesRangeBias, b.model.range_bias_prior_sigma_m);
}

// Each radar's clock offset. Only differences are observable: when every
// radar estimates one their mean is held at zero, else the radars held at 0 s
// are the reference.
void AddClockOffsets(BuildContext& b) {
  bool all = true;
  const std::vector<double*> offsets = AddRadarScalars(
      b, [](BatchParameters* p, int r) { return p->time_offset(r); },
      &BatchModel::EstimatesTimeOffset, b.model.time_offset_prior_sigma_s,
      &all);
  if (offsets.empty() || !all) return;
  b.blocks->priors.push_back(b.problem->AddResidualBlock(
      new MeanClockOffsetError(static_cast<int>(offsets.size()),
                               kMeanClockOffsetSigmaS),
      nullptr, offsets));
}

// One residual block per measurement, at its own time between two knots.
void AddMeasurements(BuildContext& b,
                     const std::vector<ceres::LossFunction*>& losses) {
  BatchParameters& p = *b.p;
  std::vector<std::vector<int>> radar_terms;
  for (int r = 0; r < b.num_radars(); ++r)
    radar_terms.push_back(b.model.AzimuthTermList(r));
  b.blocks->measurements.reserve(b.log.measurements.size());
  for (const Measurement& m : b.log.measurements) {
    const RadarSite& radar = b.log.network.radars[m.radar];
    ceres::LossFunction* loss = losses.empty() ? nullptr : losses[m.radar];
    const int a = b.grid.Bracket(m.time_s);
    const MeasurementSample sample{
        radar.position_enu_m, m.time_s,          b.grid.Time(a),
        b.grid.interval_s,    m.range_m,         m.azimuth_rad,
        m.elevation_rad,      &b.sigmas[m.radar]};
    ceres::ResidualBlockId id;
    const std::vector<int>& terms = radar_terms[m.radar];
    if (!terms.empty()) {
      std::vector<double*> blocks = {p.knot(a), p.knot(a + 1)};
      if (p.knot_dim() == 2) blocks.push_back(p.height());
      blocks.insert(blocks.end(),
                    {p.azimuth_bias(m.radar), p.range_bias(m.radar),
                     p.time_offset(m.radar)});
      for (int term : terms) blocks.push_back(p.azimuth_term(m.radar, term));
      id = b.problem->AddResidualBlock(
          AzimuthModelError::Create(sample, p.knot_dim(), terms), loss, blocks);
    } else if (p.knot_dim() == 2) {
      ceres::CostFunction* cost = b.model.analytic_derivatives
                                      ? new RangeAzimuthAnalyticCost(sample)
                                      : RangeAzimuthError::Create(sample);
      id = b.problem->AddResidualBlock(
          cost, loss,
          {p.knot(a), p.knot(a + 1), p.height(), p.azimuth_bias(m.radar),
           p.range_bias(m.radar), p.time_offset(m.radar)});
    } else {
      id = b.problem->AddResidualBlock(
          RangeAzimuthElevationError::Create(sample), loss,
          {p.knot(a), p.knot(a + 1), p.azimuth_bias(m.radar),
           p.range_bias(m.radar), p.time_offset(m.radar)});
    }
    b.blocks->measurements.push_back(id);
  }
}

}  // namespace

void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid,
                       const std::vector<ceres::LossFunction*>& losses,
                       BatchParameters* parameters, TermSink* problem,
                       BatchBlocks* blocks) {
  *blocks = BatchBlocks();
  BuildContext b{log,        model,   sigmas, grid,
                 parameters, problem, blocks, log.CountPerRadar()};
  // Each term adds its blocks, priors and variable blocks; the variable
  // blocks come in this order: knots, height, biases, range biases, clock
  // offsets, azimuth terms (the order of the marginal information).
  AddTrajectory(b);
  AddHeight(b);
  AddHeightProfile(b);
  AddAzimuthBiases(b);
  AddRangeBiases(b);
  AddClockOffsets(b);
  AddAzimuthTerms(b);
  AddMeasurements(b, losses);
  AddTelemetry(log, model.telemetry, grid, parameters, problem, blocks);
}

void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid,
                       const std::vector<ceres::LossFunction*>& losses,
                       BatchParameters* parameters, ceres::Problem* problem,
                       BatchBlocks* blocks) {
  ProblemTerms terms(problem);
  BuildBatchProblem(log, model, sigmas, grid, losses, parameters, &terms,
                    blocks);
}

}  // namespace radarcal
