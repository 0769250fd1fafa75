// The drone log's terms of the batch problem and its clock search
// (estimators/telemetry.h).
#include "radarcal/estimators/telemetry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/cost_functions.h"
#include "radarcal/estimators/noise.h"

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

bool EstimateFixSigma(const DroneTelemetry& log, double* sigma_h_m,
                      double* sigma_v_m) {
  const std::vector<TelemetryFix>& f = log.fixes;
  std::vector<double> horizontal, vertical;
  for (size_t i = 1; i + 1 < f.size(); ++i) {
    const double t0 = f[i - 1].time_s, t1 = f[i].time_s, t2 = f[i + 1].time_s;
    if (!(t0 < t1 && t1 < t2) || t2 - t0 > 5.0) continue;
    const double a = (t2 - t1) / (t2 - t0), b = 1.0 - a;
    const Eigen::Vector3d e =
        (f[i].position_enu_m -
         (a * f[i - 1].position_enu_m + b * f[i + 1].position_enu_m)) /
        std::sqrt(1.0 + a * a + b * b);
    horizontal.push_back(e.x());
    horizontal.push_back(e.y());
    vertical.push_back(e.z());
  }
  if (static_cast<int>(vertical.size()) < kMinFixTriples) return false;
  *sigma_h_m = std::max(RobustSigma(std::move(horizontal)), kMinFixSigmaM);
  *sigma_v_m = std::max(RobustSigma(std::move(vertical)), kMinFixSigmaM);
  return true;
}

namespace {

bool HasSigma(const TelemetryFix& fix, int axis) {
  const double s = fix.sigma_enu_m[axis];
  return std::isfinite(s) && s > 0.0;
}

// The sigma of the fixes that state none, horizontal and vertical, into
// x[5], x[6] (NaN when every fix states its own), and x[7] = 1 when it was
// estimated from the log rather than the default.
void MissingFixSigma(const DroneTelemetry& log, const TelemetryModel& model,
                     double* x) {
  x[5] = x[6] = std::numeric_limits<double>::quiet_NaN();
  x[7] = 0.0;
  const bool any_missing =
      std::any_of(log.fixes.begin(), log.fixes.end(), [](const auto& fix) {
        return !HasSigma(fix, 0) || !HasSigma(fix, 1) || !HasSigma(fix, 2);
      });
  if (!any_missing) return;
  x[5] = x[6] = model.default_sigma_m;
  if (model.estimate_sigma && EstimateFixSigma(log, x + 5, x + 6)) x[7] = 1.0;
}

double FixSigma(const TelemetryFix& fix, int axis, const double* x) {
  return HasSigma(fix, axis) ? fix.sigma_enu_m[axis] : x[axis == 2 ? 6 : 5];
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

// Azimuth residuals of a log of this flight lie within a few azimuth sigmas
// (1-3 deg) of the radar's bias, plus what the gate's position error makes of
// them at the drone's distance.
constexpr double kAzimuthGateRad = DegToRad(5.0);
// A log is not used when it explains fewer of the radars' ranges than
// kMinRangeShare, or of the ranges at times it covers than
// kMinCoveredRangeShare (a log of this flight explains nearly all of these,
// clutter aside), or when fewer of the explained rows' azimuths agree with it
// than kMinAzimuthShare.
constexpr double kMinRangeShare = 0.3;
constexpr double kMinCoveredRangeShare = 0.5;
constexpr double kMinAzimuthShare = 0.5;

// Of the rows the log explains at `offset_s` (range within the gate), the
// share whose azimuths agree with the log's bearings up to one constant per
// radar, its bias (the circular median of its implied biases). A log of
// another flight can explain one radar's ranges for a while; its bearings
// then scatter about the radar's.
double AzimuthShare(const FlightLog& log, const std::vector<int>& rows,
                    double offset_s, double gate_m) {
  const size_t n = log.network.radars.size();
  std::vector<std::vector<double>> implied(n), slack(n);
  for (int i : rows) {
    const Measurement& m = log.measurements[i];
    const Eigen::Vector3d& q = log.network.radars[m.radar].position_enu_m;
    Eigen::Vector3d p;
    if (!DroneLogPosition(log.telemetry, m.time_s + offset_s, &p) ||
        std::abs(m.range_m - (p - q).norm()) > gate_m) {
      continue;
    }
    const Eigen::Vector2d d = (p - q).head<2>();
    if (d.norm() <= gate_m) continue;  // no bearing to speak of
    implied[m.radar].push_back(
        WrapToPi(m.azimuth_rad - std::atan2(d.x(), d.y())));
    slack[m.radar].push_back(kAzimuthGateRad + std::atan(gate_m / d.norm()));
  }
  int inside = 0, total = 0;
  for (size_t r = 0; r < n; ++r) {
    if (implied[r].empty()) continue;
    const double bias = CircularMedian(implied[r]);
    for (size_t j = 0; j < implied[r].size(); ++j, ++total)
      inside += std::abs(WrapToPi(implied[r][j] - bias)) <= slack[r][j];
  }
  return total > 0 ? static_cast<double>(inside) / total : 0.0;
}

std::string Format(double value, int precision) {
  return FixedText(value, precision);
}

// Whether the log is used, and the warnings: a log of another flight
// explains few ranges, or few of those it covers (it matched one radar's for
// a while), or its bearings disagree with the azimuths.
void JudgeTelemetry(const TelemetryModel& model, TelemetryCheck* check) {
  const double covered_share =
      check->coverage > 0.0 ? check->range_share / check->coverage : 0.0;
  check->usable = check->range_share >= kMinRangeShare &&
                  covered_share >= kMinCoveredRangeShare &&
                  check->azimuth_share >= kMinAzimuthShare;
  if (!check->usable) {
    check->warnings.push_back(
        "the drone log explains only " + Format(100 * check->range_share, 1) +
        "% of the radars' ranges (" + Format(100 * covered_share, 1) +
        "% of those it covers, " + Format(100 * check->azimuth_share, 1) +
        "% of their azimuths up to a constant bias) at any clock offset "
        "within +-" +
        Format(model.max_clock_offset_s, 0) +
        " s: it is not used (a log of another flight, or another drone?)");
    return;
  }
  if (std::abs(check->clock_offset_s) >= 1.0) {
    check->warnings.push_back("the drone log's clock is off by about " +
                              Format(check->clock_offset_s, 2) +
                              " s (stamped - radar time); estimated");
  }
  if (check->coverage < 0.8) {
    check->warnings.push_back(
        "the drone log covers only " + Format(100 * check->coverage, 1) +
        "% of the radars' detections (starts late or ends early)");
  }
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
  check.azimuth_share = AzimuthShare(log, rows, check.clock_offset_s, gate_m);
  JudgeTelemetry(model, &check);
  return check;
}

bool OneRadarWithDroneLog(const FlightLog& log, const TelemetryModel& model,
                          std::string* why) {
  if (log.telemetry.empty()) {
    *why =
        "fewer than 2 radars have measurements (one radar alone needs the "
        "drone's own log, --drone_log)";
    return false;
  }
  const TelemetryCheck check = CheckTelemetry(log, model);
  if (check.usable) return true;
  *why =
      "fewer than 2 radars have measurements, and the drone log that "
      "would place the drone for one radar is not usable" +
      (check.warnings.empty() ? std::string() : ": " + check.warnings[0]);
  return false;
}

std::vector<Eigen::Vector3d> KnotsFromDroneLog(const FlightLog& log,
                                               const TelemetryModel& model,
                                               const KnotGrid& grid,
                                               double* clock_offset_s) {
  if (log.telemetry.empty()) return {};
  const TelemetryCheck check = CheckTelemetry(log, model);
  if (!check.usable) return {};
  *clock_offset_s = check.clock_offset_s;
  std::vector<Eigen::Vector3d> knots(
      grid.count,
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  for (int k = 0; k < grid.count; ++k) {
    DroneLogPosition(log.telemetry, grid.Time(k) + check.clock_offset_s,
                     &knots[k]);
  }
  return knots;
}

namespace {

// The log's unknowns as parameter blocks: estimated, or held constant.
void AddTelemetryBlocks(const TelemetryModel& model, int knot_dim, double* x,
                        TermSink* problem, BatchBlocks* blocks) {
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
        nullptr, {x + i}));
    blocks->variable_parameters.push_back(x + i);
  }
}

}  // namespace

std::vector<TelemetryRow> TelemetryRows(const DroneTelemetry& log,
                                        const KnotGrid& grid, const double* x) {
  std::vector<TelemetryRow> rows;
  if (grid.count < 2 || std::isnan(x[0])) return rows;
  for (const TelemetryFix& fix : log.fixes) {
    const double t = fix.time_s - x[0];
    const int a = grid.Bracket(t);
    const KnotGrid::Segment& s = grid.segments[grid.SegmentOf(a)];
    if (t < grid.Time(s.first_knot) ||
        t > grid.Time(s.first_knot + s.count - 1)) {
      continue;  // no knots there
    }
    TelemetryRow row;
    row.fix = &fix;
    row.knot_a = a;
    row.weight_b = (t - grid.Time(a)) / grid.interval_s;
    row.sigma_m = Eigen::Vector3d(FixSigma(fix, 0, x), FixSigma(fix, 1, x),
                                  FixSigma(fix, 2, x));
    rows.push_back(row);
  }
  return rows;
}

void AddTelemetry(const FlightLog& log, const TelemetryModel& model,
                  const KnotGrid& grid, BatchParameters* parameters,
                  TermSink* problem, BatchBlocks* blocks) {
  if (log.telemetry.empty() || grid.count < 2) return;
  double* x = parameters->telemetry();
  if (std::isnan(x[0])) {
    const TelemetryCheck check = CheckTelemetry(log, model);
    if (!check.usable) return;
    x[0] = check.clock_offset_s;
  }
  AddTelemetryBlocks(model, parameters->knot_dim(), x, problem, blocks);
  MissingFixSigma(log.telemetry, model, x);
  int used = 0;
  for (const TelemetryRow& row : TelemetryRows(log.telemetry, grid, x)) {
    const TelemetryFix& fix = *row.fix;
    const int a = row.knot_a;
    ceres::ResidualBlockId id;
    if (parameters->knot_dim() == 2) {
      id = problem->AddResidualBlock(
          TelemetryError2d::Create(fix, grid.Time(a), grid.interval_s,
                                   row.sigma_m),
          nullptr,
          {parameters->knot(a), parameters->knot(a + 1), parameters->height(),
           x, x + 1, x + 2, x + 3});
    } else {
      id = problem->AddResidualBlock(
          TelemetryError3d::Create(fix, grid.Time(a), grid.interval_s,
                                   row.sigma_m),
          nullptr,
          {parameters->knot(a), parameters->knot(a + 1), x, x + 1, x + 2,
           x + 3});
    }
    blocks->priors.push_back(id);
    ++used;
  }
  x[4] = used;
}

}  // namespace radarcal
