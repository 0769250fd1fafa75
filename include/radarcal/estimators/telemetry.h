// The drone's own GNSS log in the batch problem (calibrate --drone_log). Each
// fix j, stamped tau_j by the log's clock, measures the trajectory at true
// time t = tau_j - dt_log, linear between the knots around it:
//   r_j = (X(tau_j - dt_log) + o - p_j) / sigma_j          (3 residuals)
// with dt_log the log's clock offset and o an optional constant position
// offset (the GNSS antenna's lever arm or datum). The residual blocks join
// the batch problem's priors, so the solve, the sandwich uncertainty and the
// Cramer-Rao bound all see them. Before the solve a search over
// +- max_clock_offset_s finds dt_log from the radars' bias-free ranges alone
// (the share of ranges that the log's positions explain), which also tells a
// log of another flight (no offset explains them, or the radars' azimuths
// disagree with its bearings) or one that covers only part of the flight.
#ifndef RADARCAL_ESTIMATORS_TELEMETRY_H_
#define RADARCAL_ESTIMATORS_TELEMETRY_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_problem.h"

namespace radarcal {

// What the clock search found.
struct TelemetryCheck {
  bool usable = false;        // the log explains the radars' ranges
  double clock_offset_s = 0;  // its best clock offset (stamped - true)
  double range_share = 0.0;   // share of tested ranges within the gate there
  // Share of those whose azimuths agree with the log's bearings up to one
  // bias per radar (a log of another flight may fit one radar's ranges).
  double azimuth_share = 0.0;
  double coverage = 0.0;  // share of the radars' time span the log covers
  std::vector<std::string> warnings;
};

TelemetryCheck CheckTelemetry(const FlightLog& log,
                              const TelemetryModel& model);

// Whether a flight that fewer than 2 radars see can be calibrated: with a
// drone log that CheckTelemetry finds usable, one radar's bias is observable
// on its own (its azimuths against the log's positions). Else false, and
// `why` says so.
bool OneRadarWithDroneLog(const FlightLog& log, const TelemetryModel& model,
                          std::string* why);

// The log's positions at the knots of `grid` (true time + the searched clock
// offset), NaN where the log has none; empty without a usable log. Sets
// `clock_offset_s` to the search's offset when the log is usable.
std::vector<Eigen::Vector3d> KnotsFromDroneLog(const FlightLog& log,
                                               const TelemetryModel& model,
                                               const KnotGrid& grid,
                                               double* clock_offset_s);

// The log's position at its own stamped time, linear between fixes at most
// 5 s apart; false outside.
bool DroneLogPosition(const DroneTelemetry& log, double stamp_s,
                      Eigen::Vector3d* position);

// The per-axis sigma of the log's fixes, horizontal and vertical, from the
// log alone: for three consecutive fixes at most 5 s apart, the middle one
// minus the line through the outer two, e = p1 - (a p0 + b p2), a + b = 1,
// has variance sigma^2 (1 + a^2 + b^2) when fix errors are independent,
// while the flight's own curvature adds only acc * dt^2 / 2 (centimetres at
// 5 Hz); RobustSigma of e / sqrt(1 + a^2 + b^2) over east and north (up)
// gives sigma_h (sigma_v), floored at kMinFixSigmaM. False (outputs
// untouched) with fewer than kMinFixTriples triples. Errors that drift
// slowly (a real receiver's multipath, ionosphere) do not show in second
// differences: give such a log's sigma in its columns or by
// --telemetry_sigma_m.
inline constexpr int kMinFixTriples = 20;
inline constexpr double kMinFixSigmaM = 0.01;
bool EstimateFixSigma(const DroneTelemetry& log, double* sigma_h_m,
                      double* sigma_v_m);

// One fix of the batch problem's telemetry terms at the log's unknowns `x`
// (BatchParameters::telemetry(), clock offset set): it measures knot a and
// a + 1, weighted 1 - weight_b and weight_b, with these per-axis sigmas.
struct TelemetryRow {
  const TelemetryFix* fix = nullptr;
  int knot_a = 0;
  double weight_b = 0.0;
  Eigen::Vector3d sigma_m = Eigen::Vector3d::Zero();
};
// The fixes inside the knots' segments (AddTelemetry's terms; the
// diagnostics' linearised fit holds them too).
std::vector<TelemetryRow> TelemetryRows(const DroneTelemetry& log,
                                        const KnotGrid& grid, const double* x);

// Cost of one fix on 2D knots: knot a, knot b (east, north), the height, the
// clock offset and the position offset east, north, up (1 each).
struct TelemetryError2d {
  TelemetryError2d(const TelemetryFix& fix, double knot_a_time_s,
                   double interval_s, const Eigen::Vector3d& sigma_m)
      : time_s_(fix.time_s),
        knot_a_time_s_(knot_a_time_s),
        interval_s_(interval_s),
        position_m_(fix.position_enu_m),
        sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* const knot_a, const T* const knot_b,
                  const T* const height, const T* const clock_offset,
                  const T* const offset_east, const T* const offset_north,
                  const T* const offset_up, T* residual) const {
    const T w = (time_s_ - clock_offset[0] - knot_a_time_s_) / interval_s_;
    const T model[3] = {
        knot_a[0] + w * (knot_b[0] - knot_a[0]) + offset_east[0],
        knot_a[1] + w * (knot_b[1] - knot_a[1]) + offset_north[0],
        height[0] + offset_up[0]};
    for (int i = 0; i < 3; ++i)
      residual[i] = (model[i] - position_m_[i]) / sigma_m_[i];
    return true;
  }

  static ceres::CostFunction* Create(const TelemetryFix& fix,
                                     double knot_a_time_s, double interval_s,
                                     const Eigen::Vector3d& sigma_m) {
    return new ceres::AutoDiffCostFunction<TelemetryError2d, 3, 2, 2, 1, 1, 1,
                                           1, 1>(
        new TelemetryError2d(fix, knot_a_time_s, interval_s, sigma_m));
  }

  const double time_s_, knot_a_time_s_, interval_s_;
  const Eigen::Vector3d position_m_, sigma_m_;
};

// The same on 3D knots: knot a, knot b (east, north, up), clock offset,
// position offset east, north, up.
struct TelemetryError3d {
  TelemetryError3d(const TelemetryFix& fix, double knot_a_time_s,
                   double interval_s, const Eigen::Vector3d& sigma_m)
      : time_s_(fix.time_s),
        knot_a_time_s_(knot_a_time_s),
        interval_s_(interval_s),
        position_m_(fix.position_enu_m),
        sigma_m_(sigma_m) {}

  template <typename T>
  bool operator()(const T* const knot_a, const T* const knot_b,
                  const T* const clock_offset, const T* const offset_east,
                  const T* const offset_north, const T* const offset_up,
                  T* residual) const {
    const T w = (time_s_ - clock_offset[0] - knot_a_time_s_) / interval_s_;
    const T* offsets[3] = {offset_east, offset_north, offset_up};
    for (int i = 0; i < 3; ++i) {
      residual[i] = (knot_a[i] + w * (knot_b[i] - knot_a[i]) + offsets[i][0] -
                     position_m_[i]) /
                    sigma_m_[i];
    }
    return true;
  }

  static ceres::CostFunction* Create(const TelemetryFix& fix,
                                     double knot_a_time_s, double interval_s,
                                     const Eigen::Vector3d& sigma_m) {
    return new ceres::AutoDiffCostFunction<TelemetryError3d, 3, 3, 3, 1, 1, 1,
                                           1>(
        new TelemetryError3d(fix, knot_a_time_s, interval_s, sigma_m));
  }

  const double time_s_, knot_a_time_s_, interval_s_;
  const Eigen::Vector3d position_m_, sigma_m_;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_TELEMETRY_H_
