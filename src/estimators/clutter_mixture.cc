// EM for each radar's inlier/clutter mixture (see the header).
#include "radarcal/estimators/clutter_mixture.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/noise.h"

namespace radarcal {
namespace {

// The share is kept in [kMinShare, kMaxShare]: a floor above 0 keeps a rare
// gross error from pulling a clean radar (it costs a Gaussian fit nothing:
// the crossover lies near 4.7 sigma), a ceiling keeps the inliers the
// majority.
constexpr double kMinShare = 1e-4;
constexpr double kMaxShare = 0.5;
constexpr double kInitialShare = 0.05;
// The clutter window is wider than the inliers' core (else the two
// components are not told apart) and within the radar's field of view.
constexpr double kMinSpreadSigmas = 3.0;
constexpr double kInitialSpreadSigmas = 10.0;
constexpr double kMaxRangeSpreadM = 1e5;
constexpr int kMaxIterations = 50;
constexpr double kTolerance = 1e-4;
constexpr int kMinMeasurements = 10;
// The floor of noise.cc: noise-free data still whiten.
constexpr double kMinAzimuthSigmaRad = 1e-4 * kPi / 180.0;

// One radar's residuals by channel; elevation empty for 2D radars.
struct RadarResiduals {
  std::vector<double> range_m, azimuth_rad, elevation_rad;
  size_t size() const { return range_m.size(); }
};

std::vector<RadarResiduals> ByRadar(const std::vector<ResidualRecord>& records,
                                    int num_radars) {
  std::vector<RadarResiduals> by_radar(num_radars);
  for (const ResidualRecord& r : records) {
    if (r.excluded || r.radar < 0 || r.radar >= num_radars) continue;
    RadarResiduals& x = by_radar[r.radar];
    x.range_m.push_back(r.range_residual_m);
    x.azimuth_rad.push_back(r.azimuth_residual_rad);
    if (!std::isnan(r.elevation_residual_rad))
      x.elevation_rad.push_back(r.elevation_residual_rad);
  }
  return by_radar;
}

// A spread from the clutter-weighted second moment of `values` (that of a
// uniform on [-A, A] is A^2 / 3), within [kMinSpreadSigmas sigma, cap].
double Spread(const std::vector<double>& values,
              const std::vector<double>& inlier, double centre, double sigma,
              double cap) {
  double sum_w = 0.0, sum_w2 = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    const double w = 1.0 - inlier[i], d = values[i] - centre;
    sum_w += w;
    sum_w2 += w * d * d;
  }
  const double spread =
      sum_w > 0.0 ? std::sqrt(3.0 * sum_w2 / sum_w) : kMinSpreadSigmas * sigma;
  return std::clamp(spread, kMinSpreadSigmas * sigma,
                    std::max(cap, kMinSpreadSigmas * sigma));
}

// One E step: each measurement's inlier probability.
void Expect(const RadarResiduals& x, const NoiseSigmas& sigma,
            const ClutterMixture& m, std::vector<double>* inlier) {
  const double mu = m.azimuth_offset_rad;
  const double log_ratio = std::log(m.clutter_share * m.ClutterLevel(sigma)) -
                           std::log1p(-m.clutter_share);
  const bool has_elevation = !x.elevation_rad.empty();
  for (size_t i = 0; i < x.size(); ++i) {
    const double wr = x.range_m[i] / sigma.range_m;
    const double wa = (x.azimuth_rad[i] - mu) / sigma.azimuth_rad;
    double s = wr * wr + wa * wa;
    if (has_elevation) {
      const double we = x.elevation_rad[i] / sigma.elevation_rad;
      s += we * we;
    }
    (*inlier)[i] = 1.0 / (1.0 + std::exp(log_ratio + 0.5 * s));
  }
}

// One M step; returns the relative change of the azimuth sigma.
double Maximize(const RadarResiduals& x, const std::vector<double>& inlier,
                NoiseSigmas* sigma, ClutterMixture* m) {
  double n_in = 0.0, sum_a = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    n_in += inlier[i];
    sum_a += inlier[i] * x.azimuth_rad[i];
  }
  const double mu = n_in > 0.0 ? sum_a / n_in : 0.0;
  double sum_a2 = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double d = x.azimuth_rad[i] - mu;
    sum_a2 += inlier[i] * d * d;
  }
  m->azimuth_offset_rad = mu;
  m->clutter_share = std::clamp(1.0 - n_in / static_cast<double>(x.size()),
                                kMinShare, kMaxShare);
  double change = 0.0;
  if (n_in > 0.0) {
    const double refined =
        std::max(kMinAzimuthSigmaRad, std::sqrt(sum_a2 / n_in));
    change = std::abs(refined / sigma->azimuth_rad - 1.0);
    sigma->azimuth_rad = refined;
  }
  m->range_spread_m =
      Spread(x.range_m, inlier, 0.0, sigma->range_m, kMaxRangeSpreadM);
  m->azimuth_spread_rad =
      Spread(x.azimuth_rad, inlier, mu, sigma->azimuth_rad, kPi);
  if (!x.elevation_rad.empty()) {
    m->elevation_spread_rad =
        Spread(x.elevation_rad, inlier, 0.0, sigma->elevation_rad, kPi / 2.0);
  }
  return change;
}

// EM to convergence for one radar.
void FitRadar(const RadarResiduals& x, NoiseSigmas* sigma, ClutterMixture* m) {
  std::vector<double> inlier(x.size());
  for (m->iterations = 0; m->iterations < kMaxIterations; ++m->iterations) {
    const double share = m->clutter_share;
    Expect(x, *sigma, *m, &inlier);
    const double change = Maximize(x, inlier, sigma, m);
    if (change < kTolerance && std::abs(m->clutter_share - share) < kTolerance)
      break;
  }
}

// The starting mixture, and a starting azimuth sigma no wider than the
// residuals' shortest half says (a sigma estimated without a fit is inflated by
// clutter, and EM started too wide settles on a wide Gaussian that takes the
// clutter in).
ClutterMixture InitialMixture(const RadarResiduals& x, NoiseSigmas* sigma) {
  ClutterMixture m;
  double half_length = 0.0;
  ShortestHalf(x.azimuth_rad, &m.azimuth_offset_rad, &half_length);
  if (half_length > 0.0)
    sigma->azimuth_rad = std::min(sigma->azimuth_rad, half_length / 0.674);
  m.clutter_share = kInitialShare;
  m.range_spread_m = kInitialSpreadSigmas * sigma->range_m;
  m.azimuth_spread_rad =
      std::min(kPi, kInitialSpreadSigmas * sigma->azimuth_rad);
  if (!x.elevation_rad.empty())
    m.elevation_spread_rad = kInitialSpreadSigmas * sigma->elevation_rad;
  return m;
}

}  // namespace

double ClutterMixture::ClutterLevel(const NoiseSigmas& sigma) const {
  const double root_2pi = std::sqrt(2.0 * kPi);
  double level = root_2pi * sigma.range_m / (2.0 * range_spread_m) * root_2pi *
                 sigma.azimuth_rad / (2.0 * azimuth_spread_rad);
  if (!std::isnan(elevation_spread_rad))
    level *= root_2pi * sigma.elevation_rad / (2.0 * elevation_spread_rad);
  return level;
}

MixtureChange FitClutterMixtures(const std::vector<ResidualRecord>& residuals,
                                 std::vector<NoiseSigmas>* sigmas,
                                 std::vector<ClutterMixture>* mixtures) {
  const int n = static_cast<int>(sigmas->size());
  const std::vector<RadarResiduals> by_radar = ByRadar(residuals, n);
  const bool warm = static_cast<int>(mixtures->size()) == n;
  if (!warm) mixtures->assign(n, ClutterMixture());
  MixtureChange change;
  for (int r = 0; r < n; ++r) {
    const RadarResiduals& x = by_radar[r];
    if (x.size() < kMinMeasurements ||
        (!x.elevation_rad.empty() && x.elevation_rad.size() != x.size())) {
      (*mixtures)[r] = ClutterMixture();
      (*mixtures)[r].clutter_share = kMinShare;
      continue;
    }
    NoiseSigmas& sigma = (*sigmas)[r];
    const double before = sigma.azimuth_rad;
    ClutterMixture& m = (*mixtures)[r];
    if (!warm || std::isnan(m.azimuth_spread_rad))
      m = InitialMixture(x, &sigma);
    const double share_before = m.clutter_share;
    FitRadar(x, &sigma, &m);
    change.sigma =
        std::max(change.sigma, std::abs(sigma.azimuth_rad / before - 1.0));
    change.share =
        std::max(change.share, std::abs(m.clutter_share - share_before));
  }
  return change;
}

void SetMixtureLoss(const ClutterMixture& mixture, const NoiseSigmas& sigma,
                    MixtureLoss* loss) {
  if (std::isnan(mixture.azimuth_spread_rad)) {
    loss->Set(mixture.clutter_share, 1.0);
    return;
  }
  loss->Set(mixture.clutter_share, mixture.ClutterLevel(sigma));
}

}  // namespace radarcal
