// Construction of the batch problem: one parameter block per knot and per radar
// unknown, one residual block per measurement, motion prior over knot triples.
#include "radarcal/estimators/batch_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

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
  if (!(knot_interval_s > 0.0 && knot_interval_s <= 60.0)) {
    return fail("knot_interval_s must lie in (0, 60]");
  }
  if (!(accel_sigma_mps2 > 0.0)) return fail("accel_sigma_mps2 must be > 0");
  if (target_height_m && !std::isfinite(*target_height_m)) {
    return fail("target_height_m must be finite");
  }
  if (!(range_bias_prior_sigma_m > 0.0))
    return fail("range_bias_prior_sigma_m must be > 0");
  if (!(time_offset_prior_sigma_s > 0.0)) {
    return fail("time_offset_prior_sigma_s must be > 0");
  }
  return true;
}

KnotGrid KnotGrid::Covering(double first_s, double last_s, double interval_s) {
  KnotGrid grid;
  grid.start_s = first_s;
  grid.interval_s = interval_s;
  grid.count = std::max(
      2, 1 + static_cast<int>(std::ceil((last_s - first_s) / interval_s)));
  return grid;
}

int KnotGrid::Bracket(double time_s) const {
  const int a = static_cast<int>(std::floor((time_s - start_s) / interval_s));
  return std::clamp(a, 0, count - 2);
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
