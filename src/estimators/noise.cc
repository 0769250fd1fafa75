// Fit-free noise estimation from each radar's local interpolation residuals.
#include "radarcal/estimators/noise.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/core/median.h"
#include "radarcal/estimators/radar_series.h"

namespace radarcal {
namespace {

// Neighbour triples spanning more than this are not locally straight enough.
constexpr double kMaxTripleSpanS = 5.0;
constexpr double kMinRangeSigmaM = 1e-3;
constexpr double kMinAngleSigmaRad = 1e-4 * kPi / 180.0;
// MixtureSigma's EM: starting clutter share, its floor, iteration cap.
constexpr double kMixtureStartShare = 0.3;
constexpr double kMixtureMinShare = 1e-6;
constexpr int kMixtureIterations = 30;
constexpr double kCleanTailShare = 1e-3;
constexpr double kCleanScaleRatio = 0.8;

// Normalised interpolation residuals of one series component.
std::vector<double> TripleResiduals(const RadarSeries& s,
                                    const std::vector<double>& x) {
  std::vector<double> e;
  for (int i = 1; i + 1 < s.size(); ++i) {
    const double span = s.time_s[i + 1] - s.time_s[i - 1];
    if (span > kMaxTripleSpanS || !std::isfinite(x[i - 1] + x[i] + x[i + 1]))
      continue;
    const double w = (s.time_s[i] - s.time_s[i - 1]) / span;
    const double predicted = (1.0 - w) * x[i - 1] + w * x[i + 1];
    e.push_back((x[i] - predicted) /
                std::sqrt(1.0 + (1.0 - w) * (1.0 - w) + w * w));
  }
  return e;
}

}  // namespace

double RobustSigma(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::vector<double> absolute(values.size());
  std::transform(values.begin(), values.end(), absolute.begin(),
                 [](double v) { return std::abs(v); });
  const double mad_sigma = 1.4826 * Median(std::move(absolute));
  if (mad_sigma == 0.0) return 0.0;
  double sum2 = 0.0;
  int count = 0;
  for (double v : values) {
    if (std::abs(v) <= 3.0 * mad_sigma) {
      sum2 += v * v;
      ++count;
    }
  }
  // A normal truncated at +-3 sigma has standard deviation 0.98658 sigma.
  return std::sqrt(sum2 / count) / 0.98658;
}

void ShortestHalf(std::vector<double> values, double* centre,
                  double* half_length) {
  std::sort(values.begin(), values.end());
  const size_t h = values.size() / 2;
  size_t best = 0;
  for (size_t i = 0; i + h < values.size(); ++i) {
    if (values[i + h] - values[i] < values[best + h] - values[best]) best = i;
  }
  *centre = 0.5 * (values[best] + values[best + h]);
  *half_length = 0.5 * (values[best + h] - values[best]);
}

double MixtureSigma(const std::vector<double>& values) {
  const double start = RobustSigma(values);
  if (!(start > 0.0)) return start;
  // The shortest half of the values bounds the sigma whatever the other half
  // does; EM starts from it.
  double centre, half_length;
  ShortestHalf(values, &centre, &half_length);
  double sigma =
      half_length > 0.0 ? std::min(start, half_length / 0.674) : start;
  // Clean values (the two scales agree, and beyond 4 sigma lies no more than a
  // normal puts there, ~6e-5, with a margin): RobustSigma is right and EM
  // would only confirm it.
  size_t beyond = 0;
  for (double v : values) beyond += std::abs(v) > 4.0 * start;
  if (sigma > kCleanScaleRatio * start &&
      beyond <= kCleanTailShare * values.size()) {
    return start;
  }
  double window = 0.0;  // half-width of the uniform component
  for (double v : values) window = std::max(window, std::abs(v));
  double share = kMixtureStartShare;
  const double log_uniform = -std::log(2.0 * window);
  for (int iteration = 0; iteration < kMixtureIterations; ++iteration) {
    const double log_inlier =
        std::log1p(-share) - std::log(sigma) - 0.5 * std::log(2.0 * kPi);
    const double log_clutter = std::log(share) + log_uniform;
    double n_in = 0.0, sum2 = 0.0;
    for (double v : values) {
      const double z = v / sigma;
      const double gamma =
          1.0 / (1.0 + std::exp(log_clutter - log_inlier + 0.5 * z * z));
      n_in += gamma;
      sum2 += gamma * v * v;
    }
    if (!(n_in > 0.0) || !(sum2 > 0.0)) break;
    const double next = std::sqrt(sum2 / n_in);
    share = std::clamp(1.0 - n_in / values.size(), kMixtureMinShare, 0.9);
    const bool settled = std::abs(next / sigma - 1.0) < 1e-4;
    sigma = next;
    if (settled) break;
  }
  return sigma;
}

std::vector<NoiseSigmas> NoiseSigmasFor(
    const FlightLog& log, const std::vector<RadarSeries>& series) {
  std::vector<NoiseSigmas> sigmas(log.network.radars.size());
  for (size_t r = 0; r < sigmas.size(); ++r) {
    const RadarSite& radar = log.network.radars[r];
    const RadarSeries& s = series[r];
    NoiseSigmas& n = sigmas[r];
    auto estimate = [&](const std::vector<double>& x, double fallback,
                        double floor) {
      const double sigma = MixtureSigma(TripleResiduals(s, x));
      return std::isfinite(sigma) ? std::max(sigma, floor) : fallback;
    };
    n.estimated =
        std::isnan(radar.range_sigma_m) || std::isnan(radar.azimuth_sigma_rad);
    n.range_m = std::isnan(radar.range_sigma_m)
                    ? estimate(s.range_m, 1.0, kMinRangeSigmaM)
                    : radar.range_sigma_m;
    n.azimuth_rad =
        std::isnan(radar.azimuth_sigma_rad)
            ? estimate(s.azimuth_rad, DegToRad(1.0), kMinAngleSigmaRad)
            : radar.azimuth_sigma_rad;
    n.elevation_rad =
        std::isnan(radar.elevation_sigma_rad)
            ? estimate(s.elevation_rad, DegToRad(1.0), kMinAngleSigmaRad)
            : radar.elevation_sigma_rad;
  }
  return sigmas;
}

}  // namespace radarcal
