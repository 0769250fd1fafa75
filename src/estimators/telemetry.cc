// The drone log's terms of the batch problem and its clock search
// (estimators/telemetry.h).
#include "radarcal/estimators/telemetry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "radarcal/core/number_text.h"
#include "radarcal/estimators/cost_functions.h"

namespace radarcal {

bool DroneLogPosition(const DroneTelemetry& log, double stamp_s,
                      Eigen::Vector3d* position) {
  const std::vector<TelemetryFix>& f = log.fixes;
  auto it = std::lower_bound(
      f.begin(), f.end(), stamp_s,
      [](const TelemetryFix& fix, double t) { return fix.time_s < t; });
  if (it == f.end() || it == f.begin()) return false;
  const TelemetryFix& b = *it;
  const TelemetryFix& a = *(it - 1);
  const double gap = b.time_s - a.time_s;
  if (gap > 5.0 || gap <= 0.0) return false;
  const double w = (stamp_s - a.time_s) / gap;
  *position = (1.0 - w) * a.position_enu_m + w * b.position_enu_m;
  return true;
}

namespace {

double FixSigma(const TelemetryFix& fix, int axis, double default_sigma_m) {
  const double s = fix.sigma_enu_m[axis];
  return std::isfinite(s) && s > 0.0 ? s : default_sigma_m;
}

// Ranges within the gate for clock offset `offset_s`, of the `tested` ones.
int RangesExplained(const FlightLog& log, const std::vector<int>& rows,
                    double offset_s, double gate_m, int* tested,
                    double* clipped_sum_sq = nullptr) {
  int inside = 0;
  *tested = 0;
  double sum = 0.0;
  for (int i : rows) {
    const Measurement& m = log.measurements[i];
    Eigen::Vector3d p;
    if (!DroneLogPosition(log.telemetry, m.time_s + offset_s, &p)) continue;
    ++*tested;
    const double predicted =
        (p - log.network.radars[m.radar].position_enu_m).norm();
    const double residual = std::abs(m.range_m - predicted);
    if (residual <= gate_m) ++inside;
    sum += std::min(residual, gate_m) * std::min(residual, gate_m);
  }
  if (clipped_sum_sq != nullptr) *clipped_sum_sq = sum;
  return inside;
}

std::string Format(double value, int precision) {
  return FixedText(value, precision);
}

}  // namespace

TelemetryCheck CheckTelemetry(const FlightLog& log,
                              const TelemetryModel& model) {
  TelemetryCheck check;
  if (log.telemetry.empty() || log.measurements.empty()) return check;
  // At most 2000 rows, evenly spread.
  std::vector<int> rows;
  const size_t n = log.measurements.size();
  const size_t stride = std::max<size_t>(1, n / 2000);
  for (size_t i = 0; i < n; i += stride) rows.push_back(static_cast<int>(i));
  const double gate_m = model.gate_sigmas * model.default_sigma_m;
  int best = -1, best_tested = 0;
  const int steps = static_cast<int>(
      std::floor(model.max_clock_offset_s / model.clock_search_step_s));
  for (int k = -steps; k <= steps; ++k) {
    const double offset = k * model.clock_search_step_s;
    int tested = 0;
    const int inside = RangesExplained(log, rows, offset, gate_m, &tested);
    // Ties go to the offset nearest zero.
    if (inside > best ||
        (inside == best && std::abs(offset) < std::abs(check.clock_offset_s))) {
      best = inside;
      best_tested = tested;
      check.clock_offset_s = offset;
    }
  }
  // Refined between the grid's neighbours by the clipped squared residuals.
  const double coarse = check.clock_offset_s;
  double best_sum = 1e300;
  for (int k = -10; k <= 10; ++k) {
    const double offset = coarse + 0.1 * k * model.clock_search_step_s;
    int tested = 0;
    double sum = 0.0;
    RangesExplained(log, rows, offset, gate_m, &tested, &sum);
    if (tested == best_tested && sum < best_sum) {
      best_sum = sum;
      check.clock_offset_s = offset;
    }
  }
  check.range_share = static_cast<double>(best) / rows.size();
  check.coverage = static_cast<double>(best_tested) / rows.size();
  check.usable = check.range_share >= 0.3;
  if (!check.usable) {
    check.warnings.push_back(
        "the drone log explains only " + Format(100 * check.range_share, 1) +
        "% of the radars' ranges at any clock offset within +-" +
        Format(model.max_clock_offset_s, 0) +
        " s: it is not used (a log of another flight, or another drone?)");
    return check;
  }
  if (std::abs(check.clock_offset_s) >= 1.0) {
    check.warnings.push_back("the drone log's clock is off by about " +
                             Format(check.clock_offset_s, 2) +
                             " s (stamped - radar time); estimated");
  }
  if (check.coverage < 0.8) {
    check.warnings.push_back(
        "the drone log covers only " + Format(100 * check.coverage, 1) +
        "% of the radars' detections (starts late or ends early)");
  }
  return check;
}

namespace {

// The log's unknowns as parameter blocks: estimated, or held constant.
void AddTelemetryBlocks(const TelemetryModel& model, int knot_dim, double* x,
                        ceres::Problem* problem, BatchBlocks* blocks) {
  for (int i = 0; i < 4; ++i) problem->AddParameterBlock(x + i, 1);
  if (model.estimate_clock_offset) {
    blocks->variable_parameters.push_back(x);
  } else {
    problem->SetParameterBlockConstant(x);
  }
  for (int i = 1; i < 4; ++i) {
    // With 2D knots the up offset is the height's: not separable.
    if (!model.estimate_position_offset || (i == 3 && knot_dim == 2)) {
      problem->SetParameterBlockConstant(x + i);
      continue;
    }
    blocks->priors.push_back(problem->AddResidualBlock(
        ScalarPriorError::Create(0.0, model.position_offset_prior_sigma_m),
        nullptr, x + i));
    blocks->variable_parameters.push_back(x + i);
  }
}

}  // namespace

void AddTelemetry(const FlightLog& log, const TelemetryModel& model,
                  const KnotGrid& grid, BatchParameters* parameters,
                  ceres::Problem* problem, BatchBlocks* blocks) {
  if (log.telemetry.empty() || grid.count < 2) return;
  double* x = parameters->telemetry();
  if (std::isnan(x[0])) {
    const TelemetryCheck check = CheckTelemetry(log, model);
    if (!check.usable) return;
    x[0] = check.clock_offset_s;
  }
  AddTelemetryBlocks(model, parameters->knot_dim(), x, problem, blocks);
  int used = 0;
  for (const TelemetryFix& fix : log.telemetry.fixes) {
    const double t = fix.time_s - x[0];
    const int a = grid.Bracket(t);
    const KnotGrid::Segment& s = grid.segments[grid.SegmentOf(a)];
    if (t < grid.Time(s.first_knot) ||
        t > grid.Time(s.first_knot + s.count - 1)) {
      continue;  // no knots there
    }
    const Eigen::Vector3d sigma(FixSigma(fix, 0, model.default_sigma_m),
                                FixSigma(fix, 1, model.default_sigma_m),
                                FixSigma(fix, 2, model.default_sigma_m));
    ceres::ResidualBlockId id;
    if (parameters->knot_dim() == 2) {
      id = problem->AddResidualBlock(
          TelemetryError2d::Create(fix, grid.Time(a), grid.interval_s, sigma),
          nullptr, parameters->knot(a), parameters->knot(a + 1),
          parameters->height(), x, x + 1, x + 2, x + 3);
    } else {
      id = problem->AddResidualBlock(
          TelemetryError3d::Create(fix, grid.Time(a), grid.interval_s, sigma),
          nullptr, parameters->knot(a), parameters->knot(a + 1), x, x + 1,
          x + 2, x + 3);
    }
    blocks->priors.push_back(id);
    ++used;
  }
  x[4] = used;
}

}  // namespace radarcal
