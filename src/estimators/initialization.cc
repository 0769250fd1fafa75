// Compass-free initialisation: multilateration per knot, then circular medians.
#include "radarcal/estimators/initialization.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"

namespace radarcal {
namespace {

// Readings of one radar at a knot farther apart than this are not interpolated.
constexpr double kMaxGapS = 4.0;
// A fix whose RMS range residual exceeds this is discarded (clutter, clock
// offsets).
constexpr double kMaxFixResidualM = 30.0;
constexpr int kGaussNewtonIterations = 10;

// Gauss-Newton on sum_i (|p - q_i| - slant_i)^2 over the horizontal position p.
MultilaterationFix Refine(const std::vector<Eigen::Vector3d>& antennas,
                          const std::vector<double>& slant_m, double height_m,
                          Eigen::Vector2d p) {
  const size_t n = antennas.size();
  for (int iteration = 0; iteration < kGaussNewtonIterations; ++iteration) {
    Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d d(p.x() - antennas[i].x(), p.y() - antennas[i].y(),
                              height_m - antennas[i].z());
      const double range = std::max(d.norm(), 1e-6);
      const Eigen::Vector2d j = d.head<2>() / range;
      normal += j * j.transpose();
      rhs += j * (slant_m[i] - range);
    }
    if (std::abs(normal.determinant()) < 1e-12) break;
    const Eigen::Vector2d step = normal.ldlt().solve(rhs);
    p += step;
    if (step.norm() < 1e-9) break;
  }
  double sum2 = 0.0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d(p.x() - antennas[i].x(), p.y() - antennas[i].y(),
                            height_m - antennas[i].z());
    sum2 += std::pow(d.norm() - slant_m[i], 2);
  }
  return {p, std::sqrt(sum2 / n)};
}

double Horizontal(double slant_m, double dz_m) {
  return std::sqrt(std::max(slant_m * slant_m - dz_m * dz_m, 0.0));
}

// Per knot: which radars read what, interpolated to the knot time.
struct KnotReadings {
  std::vector<int> radars;
  std::vector<InterpolatedReading> readings;
};

}  // namespace

std::vector<MultilaterationFix> Multilaterate(
    const std::vector<Eigen::Vector3d>& antennas,
    const std::vector<double>& slant_m, double height_m) {
  const size_t n = antennas.size();
  std::vector<MultilaterationFix> fixes;
  if (n < 2) return fixes;
  std::vector<double> horizontal(n);
  for (size_t i = 0; i < n; ++i) {
    horizontal[i] = Horizontal(slant_m[i], height_m - antennas[i].z());
  }
  if (n >= 3) {
    // Differences of |p - q_i|^2 = d_i^2 against radar 0 are linear in p.
    Eigen::MatrixXd a(n - 1, 2);
    Eigen::VectorXd b(n - 1);
    const Eigen::Vector2d q0 = antennas[0].head<2>();
    for (size_t i = 1; i < n; ++i) {
      const Eigen::Vector2d qi = antennas[i].head<2>();
      a.row(i - 1) = 2.0 * (qi - q0).transpose();
      b(i - 1) = qi.squaredNorm() - q0.squaredNorm() -
                 horizontal[i] * horizontal[i] + horizontal[0] * horizontal[0];
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(
        a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    if (s(1) > 1e-6 * s(0)) {
      fixes.push_back(Refine(antennas, slant_m, height_m, svd.solve(b)));
      return fixes;
    }
  }
  // Two radars, or all on one line: intersect the circles of the two farthest
  // apart.
  size_t i0 = 0, i1 = 1;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if ((antennas[i] - antennas[j]).head<2>().norm() >
          (antennas[i0] - antennas[i1]).head<2>().norm()) {
        i0 = i;
        i1 = j;
      }
    }
  }
  const Eigen::Vector2d q0 = antennas[i0].head<2>(),
                        q1 = antennas[i1].head<2>();
  const double base = (q1 - q0).norm();
  if (base < 1e-6) return fixes;
  const Eigen::Vector2d u = (q1 - q0) / base, v(-u.y(), u.x());
  const double along = (horizontal[i0] * horizontal[i0] -
                        horizontal[i1] * horizontal[i1] + base * base) /
                       (2.0 * base);
  const double across =
      std::sqrt(std::max(horizontal[i0] * horizontal[i0] - along * along, 0.0));
  for (double side : {1.0, -1.0}) {
    fixes.push_back(Refine(antennas, slant_m, height_m,
                           q0 + along * u + side * across * v));
  }
  return fixes;
}

bool InitializeBatch(const FlightLog& log,
                     const std::vector<RadarSeries>& series,
                     const KnotGrid& grid, double height_m, InitialGuess* guess,
                     std::string* error) {
  const std::vector<RadarSite>& radars = log.network.radars;
  const int num_radars = static_cast<int>(radars.size());
  *guess = InitialGuess();
  guess->knots.assign(grid.count, Eigen::Vector3d::Zero());
  guess->azimuth_bias_rad.assign(num_radars, 0.0);
  guess->bias_observed.assign(num_radars, false);

  // 1. Readings per knot, and the drone height there (3D radars: from
  // elevation).
  std::vector<KnotReadings> at(grid.count);
  std::vector<double> knot_height(grid.count, height_m);
  std::vector<double> heights_seen;
  for (int k = 0; k < grid.count; ++k) {
    double height_sum = 0.0;
    int height_count = 0;
    for (int r = 0; r < num_radars; ++r) {
      InterpolatedReading reading;
      if (!series[r].InterpolateAt(grid.Time(k), kMaxGapS, &reading)) continue;
      at[k].radars.push_back(r);
      at[k].readings.push_back(reading);
      if (std::isfinite(reading.elevation_rad)) {
        height_sum += radars[r].position_enu_m.z() +
                      reading.range_m * std::sin(reading.elevation_rad);
        ++height_count;
      }
    }
    if (height_count > 0) {
      knot_height[k] = height_sum / height_count;
      heights_seen.push_back(knot_height[k]);
    }
  }
  guess->height_m = height_m;
  if (!heights_seen.empty()) {
    std::nth_element(heights_seen.begin(),
                     heights_seen.begin() + heights_seen.size() / 2,
                     heights_seen.end());
    guess->height_m = heights_seen[heights_seen.size() / 2];
  }

  // 2. Range-only fixes; with 4+ radars a fix that fails the residual test is
  // retried
  //    without each radar in turn (one cluttered range).
  std::vector<std::vector<MultilaterationFix>> candidates(grid.count);
  for (int k = 0; k < grid.count; ++k) {
    const KnotReadings& kr = at[k];
    if (kr.radars.size() < 2) continue;
    auto solve = [&](int skip) {
      std::vector<Eigen::Vector3d> antennas;
      std::vector<double> slants;
      for (size_t i = 0; i < kr.radars.size(); ++i) {
        if (static_cast<int>(i) == skip) continue;
        antennas.push_back(radars[kr.radars[i]].position_enu_m);
        slants.push_back(kr.readings[i].range_m);
      }
      return Multilaterate(antennas, slants, knot_height[k]);
    };
    auto good = [](const std::vector<MultilaterationFix>& fixes) {
      return !fixes.empty() && fixes.front().rms_residual_m <= kMaxFixResidualM;
    };
    std::vector<MultilaterationFix> fixes = solve(-1);
    if (!good(fixes) && kr.radars.size() >= 4) {
      for (size_t skip = 0; skip < kr.radars.size() && !good(fixes); ++skip) {
        fixes = solve(static_cast<int>(skip));
      }
    }
    fixes.erase(std::remove_if(fixes.begin(), fixes.end(),
                               [](const MultilaterationFix& f) {
                                 return f.rms_residual_m > kMaxFixResidualM;
                               }),
                fixes.end());
    candidates[k] = fixes;
  }

  // Implied bias of radar r if the drone were at p: measured - geometric
  // azimuth.
  auto implied_bias = [&](int k, size_t i, const Eigen::Vector2d& p) {
    const Eigen::Vector3d& q = radars[at[k].radars[i]].position_enu_m;
    return WrapToPi(at[k].readings[i].azimuth_rad -
                    std::atan2(p.x() - q.x(), p.y() - q.y()));
  };

  // 3. Biases from unambiguous fixes; where there are none (a 2-radar network),
  // the
  //    true candidate is the one whose implied biases agree across the flight:
  //    take each radar's densest implied bias (mirror images scatter) as the
  //    reference.
  std::vector<std::vector<double>> implied(num_radars);
  for (int k = 0; k < grid.count; ++k) {
    if (candidates[k].size() != 1) continue;
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      implied[at[k].radars[i]].push_back(
          implied_bias(k, i, candidates[k][0].position_en_m));
    }
  }
  std::vector<double> reference(num_radars, kNaN);
  for (int r = 0; r < num_radars; ++r) {
    if (implied[r].size() >= 3) reference[r] = CircularMedian(implied[r]);
  }
  std::vector<std::vector<double>> ambiguous(num_radars);
  for (int k = 0; k < grid.count; ++k) {
    if (candidates[k].size() != 2) continue;
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      for (const MultilaterationFix& fix : candidates[k]) {
        ambiguous[at[k].radars[i]].push_back(
            implied_bias(k, i, fix.position_en_m));
      }
    }
  }
  for (int r = 0; r < num_radars; ++r) {
    if (!std::isnan(reference[r]) || ambiguous[r].empty()) continue;
    // The densest direction: most implied biases within 2 degrees (subsampled).
    const std::vector<double>& a = ambiguous[r];
    const size_t stride = std::max<size_t>(1, a.size() / 400);
    int best_count = -1;
    for (size_t i = 0; i < a.size(); i += stride) {
      int count = 0;
      for (size_t j = 0; j < a.size(); j += stride) {
        count += std::abs(WrapToPi(a[j] - a[i])) < DegToRad(2.0);
      }
      if (count > best_count) {
        best_count = count;
        reference[r] = a[i];
      }
    }
  }
  // Resolve each ambiguous knot to the candidate nearer the references.
  for (int k = 0; k < grid.count; ++k) {
    if (candidates[k].size() != 2) continue;
    double misfit[2] = {0.0, 0.0};
    for (int c = 0; c < 2; ++c) {
      for (size_t i = 0; i < at[k].radars.size(); ++i) {
        const double ref = reference[at[k].radars[i]];
        if (std::isnan(ref)) continue;
        misfit[c] += std::abs(
            WrapToPi(implied_bias(k, i, candidates[k][c].position_en_m) - ref));
      }
    }
    candidates[k].erase(candidates[k].begin() +
                        (misfit[0] <= misfit[1] ? 1 : 0));
  }
  for (int r = 0; r < num_radars; ++r) implied[r].clear();
  std::vector<bool> fixed(grid.count, false);
  for (int k = 0; k < grid.count; ++k) {
    if (candidates[k].size() != 1) continue;
    fixed[k] = true;
    ++guess->fixed_knots;
    const Eigen::Vector2d& p = candidates[k][0].position_en_m;
    guess->knots[k] = Eigen::Vector3d(p.x(), p.y(), knot_height[k]);
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      implied[at[k].radars[i]].push_back(implied_bias(k, i, p));
    }
  }
  if (guess->fixed_knots == 0) {
    const bool overlap = std::any_of(at.begin(), at.end(), [](const auto& k) {
      return k.radars.size() >= 2;
    });
    *error = overlap
                 ? "the radars that see the drone together never fix it by "
                   "their ranges: their lines of sight do not cross (are they "
                   "co-located?), or no ranges agree within 30 m"
                 : "no epoch where two or more radars see the drone together: "
                   "the biases cannot be separated from the drone position";
    return false;
  }
  for (int r = 0; r < num_radars; ++r) {
    if (implied[r].empty()) continue;
    guess->azimuth_bias_rad[r] = CircularMedian(implied[r]);
    guess->bias_observed[r] = true;
  }

  // 4. Knots without a fix: bias-corrected polar positions of the radars that
  // see the
  //    drone there, else linear interpolation between the nearest fixes.
  for (int k = 0; k < grid.count; ++k) {
    if (fixed[k]) continue;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      const int r = at[k].radars[i];
      if (!guess->bias_observed[r]) continue;
      const Eigen::Vector3d& q = radars[r].position_enu_m;
      const double azimuth =
          at[k].readings[i].azimuth_rad - guess->azimuth_bias_rad[r];
      const double d =
          Horizontal(at[k].readings[i].range_m, knot_height[k] - q.z());
      sum += q.head<2>() +
             d * Eigen::Vector2d(std::sin(azimuth), std::cos(azimuth));
      ++count;
    }
    if (count > 0) {
      guess->knots[k] =
          Eigen::Vector3d(sum.x() / count, sum.y() / count, knot_height[k]);
      fixed[k] = true;
    }
  }
  // The rest: linear between the nearest placed knots of the same segment,
  // held at the segment's ends (a segment without any: the overall nearest).
  std::vector<bool> filled = fixed;
  for (const KnotGrid::Segment& segment : grid.segments) {
    const int begin = segment.first_knot, end = begin + segment.count;
    int previous = -1;
    for (int k = begin; k < end; ++k) {
      if (!fixed[k]) continue;
      if (previous < 0) {
        for (int j = begin; j < k; ++j) guess->knots[j] = guess->knots[k];
      } else {
        for (int j = previous + 1; j < k; ++j) {
          const double w = static_cast<double>(j - previous) / (k - previous);
          guess->knots[j] =
              (1.0 - w) * guess->knots[previous] + w * guess->knots[k];
        }
      }
      previous = k;
    }
    if (previous < 0) continue;
    for (int j = previous + 1; j < end; ++j)
      guess->knots[j] = guess->knots[previous];
    std::fill(filled.begin() + begin, filled.begin() + end, true);
  }
  int last_filled = -1;
  for (int k = 0; k < grid.count; ++k) {
    if (filled[k]) {
      last_filled = k;
    } else if (last_filled >= 0) {
      guess->knots[k] = guess->knots[last_filled];
    }
  }
  for (int k = grid.count - 1; k >= 0; --k) {
    if (filled[k]) {
      last_filled = k;
    } else if (!filled[k] && last_filled > k) {
      guess->knots[k] = guess->knots[last_filled];
    }
  }
  return true;
}

}  // namespace radarcal
