// A radar's azimuth error beyond its constant bias (the model issue's
// --azimuth_model terms): harmonics of the bearing and a slope in range,
//   measured azimuth = bearing + bias + e(bearing, slant range) + noise,
//   e = sum_k c_k f_k(bearing, slant),
// with the true bearing and slant range of the drone from the antenna. The
// simulator draws c_k, the batch estimator fits them, `apply` inverts the
// model for each measurement. Coefficients in SI units: rad (harmonics),
// rad/m (range slope).
#ifndef RADARCAL_CORE_AZIMUTH_MODEL_H_
#define RADARCAL_CORE_AZIMUTH_MODEL_H_

#include <array>
#include <cmath>
#include <string>

namespace radarcal {

enum AzimuthTerm {
  kHarmonic1Cos = 0,
  kHarmonic1Sin,
  kHarmonic2Cos,
  kHarmonic2Sin,
  kRangeSlope,
  kNumAzimuthTerms
};

// One coefficient per term; NaN: the term is not in the model.
using AzimuthTerms = std::array<double, kNumAzimuthTerms>;

// All terms absent.
AzimuthTerms NoAzimuthTerms();

// "harmonic1_cos", "harmonic1_sin", "harmonic2_cos", "harmonic2_sin",
// "range_slope".
const char* AzimuthTermName(int term);
// The unit a term is reported in ("deg", "deg_per_km") and the factor from
// its SI value to that unit.
const char* AzimuthTermUnit(int term);
double AzimuthTermUnitScale(int term);

// f_k(bearing, slant); T may be a ceres::Jet (cos and sin are found by ADL).
template <typename T>
T AzimuthTermBasis(int term, const T& bearing_rad, const T& slant_m) {
  using std::cos;
  using std::sin;
  switch (term) {
    case kHarmonic1Cos:
      return cos(bearing_rad);
    case kHarmonic1Sin:
      return sin(bearing_rad);
    case kHarmonic2Cos:
      return cos(2.0 * bearing_rad);
    case kHarmonic2Sin:
      return sin(2.0 * bearing_rad);
    default:
      return slant_m;
  }
}

// e(bearing, slant) of the terms present (NaN coefficients count as 0).
double AzimuthDistortion(const AzimuthTerms& terms, double bearing_rad,
                         double slant_m);

// The true bearing behind a measured azimuth: the solution of
// measured = bearing + bias + e(bearing, slant), by fixed-point iteration
// (it contracts while |de/dbearing| < 1, i.e. for any harmonic amplitudes
// below 1 rad); wrapped to (-pi, pi].
double TrueBearing(double measured_rad, double bias_rad,
                   const AzimuthTerms& terms, double slant_m);

}  // namespace radarcal

#endif  // RADARCAL_CORE_AZIMUTH_MODEL_H_
