// Angle wrapping and circular statistics.
#include "radarcal/core/angles.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "radarcal/core/median.h"

namespace radarcal {

double WrapToPi(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * kPi);  // [-pi, pi]
  if (wrapped <= -kPi) wrapped += 2.0 * kPi;
  return wrapped;
}

double WrapToTwoPi(double angle_rad) {
  double wrapped = std::fmod(angle_rad, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  // fmod of a tiny negative number plus 2 pi rounds to exactly 2 pi.
  if (wrapped >= 2.0 * kPi) wrapped = 0.0;
  return wrapped;
}

double CircularMean(const std::vector<double>& angles_rad) {
  double sum_sin = 0.0, sum_cos = 0.0;
  for (double a : angles_rad) {
    sum_sin += std::sin(a);
    sum_cos += std::cos(a);
  }
  const double resultant = std::hypot(sum_sin, sum_cos);
  if (angles_rad.empty() ||
      resultant <= 1e-12 * static_cast<double>(angles_rad.size())) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return WrapToPi(std::atan2(sum_sin, sum_cos));
}

namespace {

// Median of the angles unwrapped into (centre - pi, centre + pi].
double MedianAbout(const std::vector<double>& angles_rad, double centre_rad) {
  std::vector<double> unwrapped;
  unwrapped.reserve(angles_rad.size());
  for (double a : angles_rad) {
    unwrapped.push_back(centre_rad + WrapToPi(a - centre_rad));
  }
  return Median(std::move(unwrapped));
}

}  // namespace

double CircularMedian(const std::vector<double>& angles_rad) {
  if (angles_rad.empty()) return std::numeric_limits<double>::quiet_NaN();
  double centre = CircularMean(angles_rad);
  if (std::isnan(centre)) centre = angles_rad.front();
  // Re-centring on the median removes the pull of outliers on the mean.
  for (int pass = 0; pass < 2; ++pass) centre = MedianAbout(angles_rad, centre);
  return WrapToPi(centre);
}

}  // namespace radarcal
