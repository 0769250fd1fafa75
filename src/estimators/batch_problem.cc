// Construction of the batch problem: one parameter block per knot and per radar
// unknown, one residual block per measurement, motion prior over knot triples.
#include "radarcal/estimators/batch_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radarcal/core/limits.h"
#include "radarcal/estimators/cost_functions.h"

namespace radarcal {
namespace {

// The mean clock offset is held at zero this tightly (only differences are
// observable; see MeanClockOffsetError).
constexpr double kMeanClockOffsetSigmaS = 1e-4;

}  // namespace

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
  if (target_height_m &&
      !(std::abs(*target_height_m) <= limits::kMaxAbsHeightM)) {
    return fail("target_height_m must lie in [-20000, 20000]");
  }
  if (!(range_bias_prior_sigma_m > 0.0 && range_bias_prior_sigma_m <= 1e5))
    return fail("range_bias_prior_sigma_m must lie in (0, 1e5]");
  if (!(time_offset_prior_sigma_s > 0.0 && time_offset_prior_sigma_s <= 1e5)) {
    return fail("time_offset_prior_sigma_s must lie in (0, 1e5]");
  }
  return true;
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

double MaxAntennaHeight(const Network& network) {
  double highest = -std::numeric_limits<double>::infinity();
  for (const RadarSite& radar : network.radars)
    highest = std::max(highest, radar.position_enu_m.z());
  return highest;
}

double HeightPriorMean(const Network& network, const BatchModel& model) {
  return MeanAntennaHeight(network) + model.height_above_antennas_m;
}

BatchParameters::BatchParameters(int num_knots, int knot_dim, int num_radars)
    : num_knots_(num_knots),
      knot_dim_(knot_dim),
      num_radars_(num_radars),
      values_(num_knots * knot_dim + 1 + 3 * num_radars, 0.0) {}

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

void BuildBatchProblem(const FlightLog& log, const BatchModel& model,
                       const std::vector<NoiseSigmas>& sigmas,
                       const KnotGrid& grid, ceres::LossFunction* loss,
                       BatchParameters* parameters, ceres::Problem* problem,
                       BatchBlocks* blocks) {
  const int dim = parameters->knot_dim();
  const int num_radars = parameters->num_radars();
  *blocks = BatchBlocks();
  for (int k = 0; k < grid.count; ++k)
    problem->AddParameterBlock(parameters->knot(k), dim);

  // Radar-level blocks exist only for radars that measured something.
  const std::vector<int> counts = log.CountPerRadar();
  for (int r = 0; r < num_radars; ++r) {
    if (counts[r] == 0) continue;
    problem->AddParameterBlock(parameters->azimuth_bias(r), 1);
    problem->AddParameterBlock(parameters->range_bias(r), 1);
    problem->AddParameterBlock(parameters->time_offset(r), 1);
    if (!model.estimate_range_bias)
      problem->SetParameterBlockConstant(parameters->range_bias(r));
    if (!model.estimate_time_offset) {
      problem->SetParameterBlockConstant(parameters->time_offset(r));
    }
  }
  if (dim == 2) {
    problem->AddParameterBlock(parameters->height(), 1);
    if (model.target_height_m) {
      problem->SetParameterBlockConstant(parameters->height());
    } else {
      // 2D ranges see (h - antenna up)^2 only: above and below an antenna look
      // alike. The drone is taken to fly above every antenna (give
      // --target_height_m if not).
      problem->SetParameterLowerBound(parameters->height(), 0,
                                      MaxAntennaHeight(log.network) + 1.0);
    }
  }

  blocks->measurements.reserve(log.measurements.size());
  for (const Measurement& m : log.measurements) {
    const RadarSite& radar = log.network.radars[m.radar];
    const NoiseSigmas& sigma = sigmas[m.radar];
    const int a = grid.Bracket(m.time_s);
    const MeasurementSample sample{
        radar.position_enu_m, m.time_s,      grid.Time(a),
        grid.interval_s,      m.range_m,     m.azimuth_rad,
        m.elevation_rad,      sigma.range_m, sigma.azimuth_rad,
        sigma.elevation_rad};
    ceres::ResidualBlockId id;
    if (dim == 2) {
      ceres::CostFunction* cost = model.analytic_derivatives
                                      ? new RangeAzimuthAnalyticCost(sample)
                                      : RangeAzimuthError::Create(sample);
      id = problem->AddResidualBlock(
          cost, loss, parameters->knot(a), parameters->knot(a + 1),
          parameters->height(), parameters->azimuth_bias(m.radar),
          parameters->range_bias(m.radar), parameters->time_offset(m.radar));
    } else {
      id = problem->AddResidualBlock(
          RangeAzimuthElevationError::Create(sample), loss, parameters->knot(a),
          parameters->knot(a + 1), parameters->azimuth_bias(m.radar),
          parameters->range_bias(m.radar), parameters->time_offset(m.radar));
    }
    blocks->measurements.push_back(id);
  }

  for (int k = 1; k + 1 < grid.count; ++k) {
    // The prior acts within a segment only: it never bridges a gap.
    if (grid.EndsSegment(k - 1) || grid.EndsSegment(k)) continue;
    ceres::CostFunction* prior =
        dim == 2 ? MotionPriorError<2>::Create(grid.interval_s,
                                               model.accel_sigma_mps2)
                 : MotionPriorError<3>::Create(grid.interval_s,
                                               model.accel_sigma_mps2);
    blocks->priors.push_back(problem->AddResidualBlock(
        prior, nullptr, parameters->knot(k - 1), parameters->knot(k),
        parameters->knot(k + 1)));
  }
  if (dim == 2 && !model.target_height_m) {
    blocks->priors.push_back(problem->AddResidualBlock(
        ScalarPriorError::Create(HeightPriorMean(log.network, model),
                                 model.height_prior_sigma_m),
        nullptr, parameters->height()));
  }
  if (model.estimate_time_offset) {
    std::vector<double*> offsets;
    for (int r = 0; r < num_radars; ++r) {
      if (counts[r] > 0) offsets.push_back(parameters->time_offset(r));
    }
    blocks->priors.push_back(problem->AddResidualBlock(
        new MeanClockOffsetError(static_cast<int>(offsets.size()),
                                 kMeanClockOffsetSigmaS),
        nullptr, offsets));
  }
  for (int r = 0; r < num_radars; ++r) {
    if (counts[r] == 0) continue;
    if (model.estimate_range_bias) {
      blocks->priors.push_back(problem->AddResidualBlock(
          ScalarPriorError::Create(0.0, model.range_bias_prior_sigma_m),
          nullptr, parameters->range_bias(r)));
    }
    if (model.estimate_time_offset) {
      blocks->priors.push_back(problem->AddResidualBlock(
          ScalarPriorError::Create(0.0, model.time_offset_prior_sigma_s),
          nullptr, parameters->time_offset(r)));
    }
  }

  for (int k = 0; k < grid.count; ++k)
    blocks->variable_parameters.push_back(parameters->knot(k));
  if (dim == 2 && !model.target_height_m) {
    blocks->variable_parameters.push_back(parameters->height());
  }
  for (int r = 0; r < num_radars; ++r) {
    if (counts[r] > 0)
      blocks->variable_parameters.push_back(parameters->azimuth_bias(r));
  }
  for (int r = 0; r < num_radars; ++r) {
    if (counts[r] > 0 && model.estimate_range_bias) {
      blocks->variable_parameters.push_back(parameters->range_bias(r));
    }
  }
  for (int r = 0; r < num_radars; ++r) {
    if (counts[r] > 0 && model.estimate_time_offset) {
      blocks->variable_parameters.push_back(parameters->time_offset(r));
    }
  }
}

}  // namespace radarcal
