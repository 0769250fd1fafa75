// Compass-free initialisation: multilateration per knot, then circular medians.
#include "radarcal/estimators/initialization.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/core/median.h"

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
    Eigen::Matrix<double, Eigen::Dynamic, 2> a(n - 1, 2);
    Eigen::VectorXd b(n - 1);
    const Eigen::Vector2d q0 = antennas[0].head<2>();
    for (size_t i = 1; i < n; ++i) {
      const Eigen::Vector2d qi = antennas[i].head<2>();
      a.row(i - 1) = 2.0 * (qi - q0).transpose();
      b(i - 1) = qi.squaredNorm() - q0.squaredNorm() -
                 horizontal[i] * horizontal[i] + horizontal[0] * horizontal[0];
    }
    const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 2>> svd(
        a, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::Vector2d s = svd.singularValues();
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

namespace {

// What the radars read at one knot (interpolated to its time), and the drone
// height there: measured by the 3D radars' elevations, else the assumed one.
struct KnotReadings {
  std::vector<int> radars;
  std::vector<InterpolatedReading> readings;
  double height_m = 0.0;
  bool height_measured = false;
};

// Step 1: the readings at every knot.
std::vector<KnotReadings> ReadingsAtKnots(
    const FlightLog& log, const std::vector<RadarSeries>& series,
    const KnotGrid& grid, double height_m) {
  const std::vector<RadarSite>& radars = log.network.radars;
  std::vector<KnotReadings> at(grid.count);
  for (int k = 0; k < grid.count; ++k) {
    double height_sum = 0.0;
    int height_count = 0;
    for (size_t r = 0; r < radars.size(); ++r) {
      InterpolatedReading reading;
      if (!series[r].InterpolateAt(grid.Time(k), kMaxGapS, &reading)) continue;
      at[k].radars.push_back(static_cast<int>(r));
      at[k].readings.push_back(reading);
      if (std::isfinite(reading.elevation_rad)) {
        height_sum += radars[r].position_enu_m.z() +
                      reading.range_m * std::sin(reading.elevation_rad);
        ++height_count;
      }
    }
    at[k].height_measured = height_count > 0;
    at[k].height_m = height_count > 0 ? height_sum / height_count : height_m;
  }
  return at;
}

// Step 2: range-only fixes of every knot that two or more radars see. With 4+
// radars a fix that fails the residual test is retried without each radar in
// turn (one cluttered range); fixes that still fail are dropped.
std::vector<std::vector<MultilaterationFix>> RangeFixes(
    const std::vector<RadarSite>& radars, const std::vector<KnotReadings>& at) {
  std::vector<std::vector<MultilaterationFix>> candidates(at.size());
  for (size_t k = 0; k < at.size(); ++k) {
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
      return Multilaterate(antennas, slants, kr.height_m);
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
  return candidates;
}

// The bias radar `r` would have if the drone were at `p`: its reading minus
// the geometric azimuth.
double ImpliedBias(const RadarSite& radar, const InterpolatedReading& reading,
                   const Eigen::Vector2d& p) {
  const Eigen::Vector3d& q = radar.position_enu_m;
  return WrapToPi(reading.azimuth_rad -
                  std::atan2(p.x() - q.x(), p.y() - q.y()));
}

// Step 3: keeps one candidate of every knot with two (ResolveMirrorImages).
void KeepTrueImages(const std::vector<RadarSite>& radars,
                    const std::vector<KnotReadings>& at,
                    std::vector<std::vector<MultilaterationFix>>* candidates) {
  std::vector<std::vector<std::vector<double>>> implied(at.size());
  std::vector<std::vector<int>> knot_radars(at.size());
  for (size_t k = 0; k < at.size(); ++k) {
    knot_radars[k] = at[k].radars;
    for (const MultilaterationFix& fix : (*candidates)[k]) {
      std::vector<double> biases;
      for (size_t i = 0; i < at[k].radars.size(); ++i) {
        biases.push_back(ImpliedBias(radars[at[k].radars[i]], at[k].readings[i],
                                     fix.position_en_m));
      }
      implied[k].push_back(std::move(biases));
    }
  }
  const std::vector<int> chosen = ResolveMirrorImages(
      knot_radars, implied, static_cast<int>(radars.size()));
  for (size_t k = 0; k < at.size(); ++k) {
    if ((*candidates)[k].size() == 2)
      (*candidates)[k] = {(*candidates)[k][chosen[k]]};
  }
}

// Step 4: the fixed knots, and each radar's bias as the circular median of
// its implied biases there.
bool AssignFixesAndBiases(
    const std::vector<RadarSite>& radars, const std::vector<KnotReadings>& at,
    const std::vector<std::vector<MultilaterationFix>>& candidates,
    InitialGuess* guess, std::vector<bool>* fixed, std::string* error) {
  std::vector<std::vector<double>> implied(radars.size());
  for (size_t k = 0; k < at.size(); ++k) {
    if (candidates[k].size() != 1) continue;
    (*fixed)[k] = true;
    ++guess->fixed_knots;
    const Eigen::Vector2d& p = candidates[k][0].position_en_m;
    guess->knots[k] = Eigen::Vector3d(p.x(), p.y(), at[k].height_m);
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      const int r = at[k].radars[i];
      implied[r].push_back(ImpliedBias(radars[r], at[k].readings[i], p));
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
  for (size_t r = 0; r < radars.size(); ++r) {
    if (implied[r].empty()) continue;
    guess->azimuth_bias_rad[r] = CircularMedian(implied[r]);
    guess->bias_observed[r] = true;
  }
  return true;
}

// Step 5: knots without a fix, from the bias-corrected polar positions of the
// radars that see the drone there.
void PlaceByPolarReadings(const std::vector<RadarSite>& radars,
                          const std::vector<KnotReadings>& at,
                          InitialGuess* guess, std::vector<bool>* fixed) {
  for (size_t k = 0; k < at.size(); ++k) {
    if ((*fixed)[k]) continue;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int count = 0;
    for (size_t i = 0; i < at[k].radars.size(); ++i) {
      const int r = at[k].radars[i];
      if (!guess->bias_observed[r]) continue;
      const Eigen::Vector3d& q = radars[r].position_enu_m;
      const double azimuth =
          at[k].readings[i].azimuth_rad - guess->azimuth_bias_rad[r];
      const double d =
          Horizontal(at[k].readings[i].range_m, at[k].height_m - q.z());
      sum += q.head<2>() +
             d * Eigen::Vector2d(std::sin(azimuth), std::cos(azimuth));
      ++count;
    }
    if (count == 0) continue;
    guess->knots[k] =
        Eigen::Vector3d(sum.x() / count, sum.y() / count, at[k].height_m);
    (*fixed)[k] = true;
  }
}

// Step 6: the rest, linear between the nearest placed knots of the same
// segment and held at the segment's ends; a segment without any placed knot
// takes the nearest placed knot of the flight.
void FillTheRest(const KnotGrid& grid, const std::vector<bool>& placed,
                 std::vector<Eigen::Vector3d>* knots) {
  std::vector<bool> filled = placed;
  for (const KnotGrid::Segment& segment : grid.segments) {
    const int begin = segment.first_knot, end = begin + segment.count;
    int previous = -1;
    for (int k = begin; k < end; ++k) {
      if (!placed[k]) continue;
      for (int j = previous < 0 ? begin : previous + 1; j < k; ++j) {
        const double w =
            previous < 0 ? 1.0
                         : static_cast<double>(j - previous) / (k - previous);
        (*knots)[j] = previous < 0
                          ? (*knots)[k]
                          : (1.0 - w) * (*knots)[previous] + w * (*knots)[k];
      }
      previous = k;
    }
    if (previous < 0) continue;
    for (int j = previous + 1; j < end; ++j) (*knots)[j] = (*knots)[previous];
    std::fill(filled.begin() + begin, filled.begin() + end, true);
  }
  const auto first = std::find(filled.begin(), filled.end(), true);
  if (first == filled.end()) return;
  int nearest = static_cast<int>(first - filled.begin());
  for (int k = 0; k < grid.count; ++k) {
    if (filled[k]) {
      nearest = k;
    } else {
      (*knots)[k] = (*knots)[nearest];
    }
  }
}

}  // namespace

std::vector<int> ResolveMirrorImages(
    const std::vector<std::vector<int>>& knot_radars,
    const std::vector<std::vector<std::vector<double>>>& implied_bias_rad,
    int num_radars) {
  const size_t knots = knot_radars.size();
  // References from the unambiguous fixes.
  std::vector<std::vector<double>> unambiguous(num_radars);
  std::vector<std::vector<double>> ambiguous(num_radars);
  for (size_t k = 0; k < knots; ++k) {
    const size_t count = implied_bias_rad[k].size();
    for (size_t i = 0; i < knot_radars[k].size(); ++i) {
      const int r = knot_radars[k][i];
      for (size_t c = 0; c < count; ++c) {
        (count == 1 ? unambiguous : ambiguous)[r].push_back(
            implied_bias_rad[k][c][i]);
      }
    }
  }
  std::vector<double> reference(num_radars, kNaN);
  for (int r = 0; r < num_radars; ++r) {
    if (unambiguous[r].size() >= 3) {
      reference[r] = CircularMedian(unambiguous[r]);
      continue;
    }
    // None: the densest implied bias among both candidates, the most within 2
    // degrees (subsampled): the true images agree across the flight, mirror
    // images scatter. The candidates come in pairs, so the stride is odd to
    // sample both members of the pairs.
    const std::vector<double>& a = ambiguous[r];
    const size_t stride = std::max<size_t>(1, a.size() / 400) | 1;
    int best_count = -1;
    for (size_t i = 0; i < a.size(); i += stride) {
      int count = 0;
      for (size_t j = 0; j < a.size(); j += stride)
        count += std::abs(WrapToPi(a[j] - a[i])) < DegToRad(2.0);
      if (count > best_count) {
        best_count = count;
        reference[r] = a[i];
      }
    }
  }
  // Each ambiguous knot keeps the candidate nearer the references.
  std::vector<int> chosen(knots, implied_bias_rad.empty() ? -1 : 0);
  for (size_t k = 0; k < knots; ++k) {
    if (implied_bias_rad[k].empty()) chosen[k] = -1;
    if (implied_bias_rad[k].size() != 2) continue;
    double misfit[2] = {0.0, 0.0};
    for (int c = 0; c < 2; ++c) {
      for (size_t i = 0; i < knot_radars[k].size(); ++i) {
        const double ref = reference[knot_radars[k][i]];
        if (!std::isnan(ref))
          misfit[c] += std::abs(WrapToPi(implied_bias_rad[k][c][i] - ref));
      }
    }
    chosen[k] = misfit[0] <= misfit[1] ? 0 : 1;
  }
  return chosen;
}

namespace {

// Step 3b: knots the ranges left unfixed, at their known positions.
void UseKnownKnots(const std::vector<Eigen::Vector3d>& known,
                   std::vector<KnotReadings>* at,
                   std::vector<std::vector<MultilaterationFix>>* candidates) {
  for (size_t k = 0; k < known.size() && k < at->size(); ++k) {
    if (!(*candidates)[k].empty() || !known[k].allFinite()) continue;
    (*candidates)[k] = {MultilaterationFix{known[k].head<2>(), 0.0}};
    if (!(*at)[k].height_measured) (*at)[k].height_m = known[k].z();
  }
}

}  // namespace

bool InitializeBatch(const FlightLog& log,
                     const std::vector<RadarSeries>& series,
                     const KnotGrid& grid, double height_m, InitialGuess* guess,
                     std::string* error,
                     const std::vector<Eigen::Vector3d>& known_knots) {
  const std::vector<RadarSite>& radars = log.network.radars;
  *guess = InitialGuess();
  guess->knots.assign(grid.count, Eigen::Vector3d::Zero());
  guess->azimuth_bias_rad.assign(radars.size(), 0.0);
  guess->bias_observed.assign(radars.size(), false);

  std::vector<KnotReadings> at = ReadingsAtKnots(log, series, grid, height_m);
  std::vector<double> measured_heights;
  for (const KnotReadings& kr : at) {
    if (kr.height_measured) measured_heights.push_back(kr.height_m);
  }
  guess->height_m =
      measured_heights.empty() ? height_m : Median(measured_heights);
  std::vector<std::vector<MultilaterationFix>> candidates =
      RangeFixes(radars, at);
  KeepTrueImages(radars, at, &candidates);
  UseKnownKnots(known_knots, &at, &candidates);
  std::vector<bool> fixed(grid.count, false);
  if (!AssignFixesAndBiases(radars, at, candidates, guess, &fixed, error))
    return false;
  PlaceByPolarReadings(radars, at, guess, &fixed);
  FillTheRest(grid, fixed, &guess->knots);
  return true;
}

}  // namespace radarcal
