// The paper's per-epoch Gauss-Newton and averaging (Section 2, Eqs. 5-25).
#include "radarcal/estimators/epoch_average.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/radar_series.h"

namespace radarcal {

bool EpochAverageOptions::Check(std::string* why) const {
  if (!(max_gap_s > 0.0)) {
    *why = "max_gap_s must be > 0";
    return false;
  }
  if (!(std::abs(assumed_elevation_deg) < 90.0)) {
    *why = "assumed_elevation_deg must lie in (-90, 90)";
    return false;
  }
  if (height_model == BaselineHeightModel::kKnownHeight &&
      !std::isfinite(target_height_m)) {
    *why = "the known_height model needs the drone height (--target_height_m)";
    return false;
  }
  if (!(warn_sigma_deg > 0.0)) {
    *why = "warn_sigma_deg must be > 0";
    return false;
  }
  if (!(convergence_m > 0.0) || max_iterations < 1) {
    *why = "convergence_m must be > 0 and max_iterations >= 1";
    return false;
  }
  return true;
}

namespace {

// Smallest eigenvalue of the sum of the range rows' outer products (unit
// line-of-sight vectors) below which an epoch's position is not determined:
// its weak direction would carry 1000x the range noise.
constexpr double kMinRangeGeometry = 1e-6;

// Eq. (5): D_m2D = D_m3D cos(E_m). Without a measured elevation, E_m is the
// assumed elevation, or (known-height switch) the elevation of a drone at the
// known height.
double HorizontalRange(double slant_m, double elevation_rad,
                       double antenna_up_m,
                       const EpochAverageOptions& options) {
  if (std::isnan(elevation_rad)) {
    if (options.height_model == BaselineHeightModel::kKnownHeight) {
      const double dz = options.target_height_m - antenna_up_m;
      elevation_rad = std::asin(std::clamp(dz / slant_m, -1.0, 1.0));
    } else {
      elevation_rad = DegToRad(options.assumed_elevation_deg);
    }
  }
  return slant_m * std::cos(elevation_rad);
}

// The LDLT's condition estimate refuses N = A^T A of Eq. (20) below this
// reciprocal condition.
constexpr double kMinReciprocalCondition = 1e-14;

}  // namespace

double NormalConditionBound(const std::vector<double>& ranges_m,
                            double range_min_eigenvalue) {
  // N = [R + G^T G, G^T; G, I] = P^T diag(R, I) P with P = [I, 0; G, I]: R
  // sums the range rows' outer products, G's row r is radar r's azimuth row
  // (|row| = 1 / d_r). So ||N^-1||_2 <= (1 + ||G||_F)^2 max(1 / lambda_R, 1),
  // ||N||_2 <= ||A||_F^2 = sum (2 + 1 / d_r^2), and the 1-norm condition of
  // the (n + 2) x (n + 2) matrix is at most n + 2 times the 2-norm one.
  double g2 = 0.0;
  for (double d : ranges_m) g2 += 1.0 / (d * d);
  const double n = static_cast<double>(ranges_m.size());
  const double inverse = std::pow(1.0 + std::sqrt(g2), 2) *
                         std::max(1.0 / range_min_eigenvalue, 1.0);
  return (n + 2.0) * (2.0 * n + g2) * inverse;
}

bool SolveEpoch(const std::vector<Eigen::Vector2d>& antennas,
                const std::vector<double>& horizontal_m,
                const std::vector<double>& azimuth_rad,
                const EpochAverageOptions& options, EpochSolution* solution) {
  const int n = static_cast<int>(antennas.size());
  const int i = options.approximation_radar;
  // Eq. (14), with sin for east and cos for north as in Eq. (1); the printed
  // Eq. (14) swaps them (a study switch).
  const double east = std::sin(azimuth_rad[i]),
               north = std::cos(azimuth_rad[i]);
  Eigen::Vector2d p0 =
      antennas[i] + horizontal_m[i] * (options.eq14_as_printed
                                           ? Eigen::Vector2d(north, east)
                                           : Eigen::Vector2d(east, north));
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, n + 2);
  Eigen::VectorXd d(2 * n);
  std::vector<double> ranges(n);  // d0 of each radar
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    for (int r = 0; r < n; ++r) {
      const double dx = p0.x() - antennas[r].x(), dy = p0.y() - antennas[r].y();
      const double d0 = std::hypot(dx, dy);  // Eq. (16)
      ranges[r] = d0;
      const double a0 = std::atan2(dx, dy);  // Eq. (17)
      // Eq. (18)-(19): rows [m_Dx, m_Dy, 0..] and [m_Ax, m_Ay, 0.. 1 ..0].
      a(2 * r, 0) = dx / d0;              // m_Dx
      a(2 * r, 1) = dy / d0;              // m_Dy
      a(2 * r + 1, 0) = dy / (d0 * d0);   // m_Ax
      a(2 * r + 1, 1) = -dx / (d0 * d0);  // m_Ay
      a(2 * r + 1, 2 + r) = 1.0;
      d(2 * r) = horizontal_m[r] - d0;               // D_m2D - D0
      d(2 * r + 1) = WrapToPi(azimuth_rad[r] - a0);  // A_m - A0, wrapped
    }
    // Each delta_i absorbs its own azimuth equation, so the position rests on
    // the ranges alone: their lines of sight must cross. With co-located
    // radars (or all sight lines parallel) A^T A is singular in exact
    // arithmetic, and rounding alone would pass the condition test below.
    Eigen::Matrix2d range_information = Eigen::Matrix2d::Zero();
    for (int r = 0; r < n; ++r) {
      const Eigen::Vector2d u = a.block<1, 2>(2 * r, 0).transpose();
      range_information += u * u.transpose();
    }
    const double range_min_eigenvalue =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(range_information,
                                                       Eigen::EigenvaluesOnly)
            .eigenvalues()(0);
    if (range_min_eigenvalue < kMinRangeGeometry) {
      solution->singular = true;
      return false;
    }
    // Eq. (20): X = (A^T A)^-1 A^T d. The condition estimate costs several
    // solves; it runs only where the bound leaves it a chance to refuse
    // (with a margin of 100 for rounding: the estimate's reciprocal is never
    // above the true condition, NormalConditionBound).
    const Eigen::MatrixXd normal = a.transpose() * a;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    const bool condition_safe =
        NormalConditionBound(ranges, range_min_eigenvalue) <=
        1e-2 / kMinReciprocalCondition;
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
        (!condition_safe && ldlt.rcond() < kMinReciprocalCondition)) {
      solution->singular = true;
      return false;
    }
    const Eigen::VectorXd x = ldlt.solve(a.transpose() * d);  // Eq. (21)
    p0 += x.head<2>();                                        // Eq. (22)
    solution->delta_rad.assign(x.data() + 2, x.data() + 2 + n);
    solution->position_en_m = p0;
    solution->iterations = iteration;
    if (std::abs(x(0)) <= options.convergence_m &&
        std::abs(x(1)) <= options.convergence_m) {
      return true;  // Eq. (22): the deltas of this last iteration are the
                    // epoch's
    }
  }
  return options.keep_capped_epochs;
}

EpochAverageResult CalibrateEpochAverage(const FlightLog& log,
                                         const EpochAverageOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(log.network.radars.size());
  EpochAverageResult result;
  Calibration& c = result.calibration;
  c = FailedCalibration(log.network, "epoch_average", "");
  c.termination = "NO_EPOCHS";
  c.iterations_key = "gauss_newton_iterations";
  const std::vector<int> counts = log.CountPerRadar();
  for (int r = 0; r < n && r < static_cast<int>(counts.size()); ++r)
    c.radars[r].detections = counts[r];
  std::string why;
  if (!options.Check(&why)) {
    c.message = "invalid options: " + why;
    return result;
  }
  if (options.approximation_radar < 0 || options.approximation_radar >= n) {
    c.message = "approximation radar index out of range";
    return result;
  }
  const std::vector<RadarSeries> series = RadarSeries::FromLog(log);
  for (int r = 0; r < n; ++r) {
    if (series[r].size() < 2) {
      c.message =
          "radar " + log.network.radars[r].id +
          " has fewer than 2 measurements; the paper's method needs every "
          "radar at every epoch";
      return result;
    }
  }
  // Step 1: epochs at the slowest radar's scan times.
  int slowest = 0;
  for (int r = 1; r < n; ++r) {
    if (series[r].MedianInterval() > series[slowest].MedianInterval())
      slowest = r;
  }
  std::vector<Eigen::Vector2d> antennas(n);
  for (int r = 0; r < n; ++r)
    antennas[r] = log.network.radars[r].position_enu_m.head<2>();

  std::vector<std::set<int>> used(n);
  int dropped = 0, singular = 0, iterations = 0;
  std::vector<std::vector<double>> deltas(n);
  for (double epoch_time : series[slowest].time_s) {
    std::vector<double> horizontal(n), azimuth(n);
    std::vector<InterpolatedReading> readings(n);
    bool complete = true;
    for (int r = 0; r < n && complete; ++r) {
      complete = series[r].InterpolateAt(epoch_time, options.max_gap_s,
                                         &readings[r]);  // Eq. (25)
      if (!complete) break;
      horizontal[r] =
          HorizontalRange(readings[r].range_m, readings[r].elevation_rad,
                          log.network.radars[r].position_enu_m.z(), options);
      azimuth[r] = readings[r].azimuth_rad;
    }
    if (!complete) continue;
    EpochSolution solution;
    solution.time_s = epoch_time;
    if (!SolveEpoch(antennas, horizontal, azimuth, options, &solution)) {
      ++(solution.singular ? singular : dropped);
      continue;
    }
    iterations += solution.iterations;
    for (int r = 0; r < n; ++r) {
      deltas[r].push_back(solution.delta_rad[r]);
      used[r].insert(series[r].rows[readings[r].before]);
      used[r].insert(series[r].rows[readings[r].after]);
    }
    result.epochs.push_back(std::move(solution));
  }
  const int m = static_cast<int>(result.epochs.size());
  c.epochs_used = m;
  c.epochs_dropped = dropped;
  c.iterations = iterations;
  c.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  c.epochs_singular = singular;
  if (m == 0 && singular > 0) {
    c.message = "no common epoch could be solved: in all " +
                std::to_string(singular) +
                " the radars' lines of sight to the drone do not cross, so "
                "the ranges cannot place it (are the radars co-located or on "
                "one line with the drone?)";
    return result;
  }
  if (m == 0) {
    c.message = "no common epochs: no scan time of the slowest radar (" +
                log.network.radars[slowest].id +
                ") where every radar has readings " +
                "before and after within max_gap_s";
    return result;
  }
  for (int r = 0; r < n; ++r) {
    // Eq. (12) as a circular mean; Eq. (23): c = -delta.
    const double delta = CircularMean(deltas[r]);
    double spread2 = 0.0;
    for (double d : deltas[r]) spread2 += std::pow(WrapToPi(d - delta), 2);
    RadarCalibration& rc = c.radars[r];
    rc.azimuth_correction_rad = CorrectionFromBias(delta);
    // Standard error of the mean, treating epochs as independent.
    rc.azimuth_correction_sigma_rad =
        m > 1 ? std::sqrt(spread2 / (m - 1) / m) : kNaN;
    rc.detections_used = static_cast<int>(used[r].size());
  }
  c.status = CalibrationStatus::kConverged;
  c.termination = "CONVERGENCE";
  c.message = std::to_string(m) + " common epochs (radar " +
              log.network.radars[slowest].id + "'s scans), " +
              std::to_string(dropped) + " dropped at the iteration cap";
  if (singular > 0) {
    c.message += ", " + std::to_string(singular) + " left open by the geometry";
    c.warnings.push_back(
        std::to_string(singular) + " of " + std::to_string(m + singular) +
        " solvable epochs were left out: the radars' lines of sight to the "
        "drone did not cross there");
  }
  for (const RadarCalibration& rc : c.radars) {
    if (rc.azimuth_correction_sigma_rad > DegToRad(options.warn_sigma_deg)) {
      c.warnings.push_back(
          "radar " + rc.id + ": correction poorly determined (standard error " +
          FixedText(RadToDeg(rc.azimuth_correction_sigma_rad), 6) + " deg)");
    }
  }
  if (options.height_model == BaselineHeightModel::kKnownHeight) {
    c.target_height_m = options.target_height_m;
  }
  for (std::string& w : NorthDatumWarnings(log.network))
    c.warnings.push_back(std::move(w));
  return result;
}

namespace {

// The paper's model of a slant range for a horizontal one: the inverse of
// HorizontalRange at the same elevation rule.
double SlantRange(double horizontal_m, double measured_slant_m,
                  double elevation_rad, double antenna_up_m,
                  const EpochAverageOptions& options) {
  if (std::isnan(elevation_rad) &&
      options.height_model == BaselineHeightModel::kKnownHeight) {
    const double dz = options.target_height_m - antenna_up_m;
    return std::hypot(horizontal_m, dz);
  }
  // Same elevation as the conversion of the measured range used.
  const double horizontal =
      HorizontalRange(measured_slant_m, elevation_rad, antenna_up_m, options);
  return horizontal_m * measured_slant_m / horizontal;
}

}  // namespace

std::vector<ResidualRecord> EpochAverageResiduals(
    const FlightLog& log, const EpochAverageOptions& options,
    const EpochAverageResult& result) {
  std::vector<ResidualRecord> residuals(log.measurements.size());
  const std::vector<EpochSolution>& epochs = result.epochs;
  const Calibration& c = result.calibration;
  for (size_t i = 0; i < log.measurements.size(); ++i) {
    const Measurement& m = log.measurements[i];
    ResidualRecord& r = residuals[i];
    r.time_s = m.time_s;
    r.radar = m.radar;
    r.range_residual_m = r.azimuth_residual_rad = kNaN;
    r.robust_weight = 0.0;
    r.excluded = true;
    // The drone between the two solved epochs around the detection, if they
    // are within max_gap_s of each other (Eq. 25's rule, turned around).
    const auto after = std::lower_bound(
        epochs.begin(), epochs.end(), m.time_s,
        [](const EpochSolution& e, double t) { return e.time_s < t; });
    if (!c.IsUsable() || after == epochs.end() || after == epochs.begin())
      continue;
    const EpochSolution& a = *(after - 1);
    const EpochSolution& b = *after;
    if (b.time_s - a.time_s > options.max_gap_s) continue;
    const double w = (m.time_s - a.time_s) / (b.time_s - a.time_s);
    const Eigen::Vector2d drone =
        (1.0 - w) * a.position_en_m + w * b.position_en_m;
    const RadarSite& site = log.network.radars[m.radar];
    const Eigen::Vector2d d = drone - site.position_enu_m.head<2>();
    const double bias =
        BiasFromCorrection(c.radars[m.radar].azimuth_correction_rad);
    r.azimuth_residual_rad =
        WrapToPi(m.azimuth_rad - (std::atan2(d.x(), d.y()) + bias));
    r.range_residual_m =
        m.range_m - SlantRange(d.norm(), m.range_m, m.elevation_rad,
                               site.position_enu_m.z(), options);
    r.range_whitened = r.range_residual_m / site.range_sigma_m;
    r.azimuth_whitened = r.azimuth_residual_rad / site.azimuth_sigma_rad;
    r.robust_weight = 1.0;
    r.excluded = false;
  }
  return residuals;
}

}  // namespace radarcal
