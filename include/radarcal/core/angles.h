// Angle helpers. Angles are radians inside the code and wrapped to (-pi, pi]
// before they enter any residual, mean or statistic (README, "File formats").
#ifndef RADARCAL_CORE_ANGLES_H_
#define RADARCAL_CORE_ANGLES_H_

#include <vector>

namespace radarcal {

inline constexpr double kPi = 3.14159265358979323846;

// Degrees to radians and back.
inline constexpr double DegToRad(double angle_deg) {
  return angle_deg * kPi / 180.0;
}
inline constexpr double RadToDeg(double angle_rad) {
  return angle_rad * 180.0 / kPi;
}

// Wraps an angle to (-pi, pi].
double WrapToPi(double angle_rad);

// Wraps an angle to [0, 2 pi).
double WrapToTwoPi(double angle_rad);

// Mean direction of the angles: atan2 of the summed unit vectors, in (-pi, pi].
// Returns NaN when the list is empty or the resultant vanishes (no mean
// direction).
double CircularMean(const std::vector<double>& angles_rad);

// Circular median: the angles are unwrapped about a robust centre (the circular
// mean, then the median itself, twice) and their ordinary median is taken, in
// (-pi, pi]. Exact for samples spread over less than a half circle; NaN for an
// empty list.
double CircularMedian(const std::vector<double>& angles_rad);

}  // namespace radarcal

#endif  // RADARCAL_CORE_ANGLES_H_
