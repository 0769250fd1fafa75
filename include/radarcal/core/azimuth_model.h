// A radar's azimuth error beyond its constant bias (the model issue's
// --azimuth_model terms): harmonics of the bearing, a slope in range and, for
// 3D radars, the tilt of an antenna that is not level,
//   measured azimuth   = az'(v) + bias + e(bearing, slant range) + noise,
//   measured elevation = el'(v) + noise,
//   e = sum_k c_k f_k(bearing, slant),
// with v the line of sight (ENU) from the antenna to the drone, its true
// bearing and slant range, and az', el' the azimuth and elevation of v in the
// antenna's frame: ENU turned by the tilt (TiltedLineOfSight; without tilt,
// the bearing and elevation of v). The simulator draws the terms, the batch
// estimator fits them, `apply` inverts the model for each measurement.
// Coefficients in SI units: rad (harmonics, tilt), rad/m (range slope).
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
  // The lean of the antenna's up axis, (tilt sin d, tilt cos d) for a tilt
  // angle `tilt` toward the azimuth d: its east and north components (rad).
  kTiltEast,
  kTiltNorth,
  kNumAzimuthTerms
};

// One coefficient per term; NaN: the term is not in the model.
using AzimuthTerms = std::array<double, kNumAzimuthTerms>;

// All terms absent.
AzimuthTerms NoAzimuthTerms();

// "harmonic1_cos", "harmonic1_sin", "harmonic2_cos", "harmonic2_sin",
// "range_slope", "tilt_east", "tilt_north".
const char* AzimuthTermName(int term);
// The unit a term is reported in ("deg", "deg_per_km") and the factor from
// its SI value to that unit.
const char* AzimuthTermUnit(int term);
double AzimuthTermUnitScale(int term);

// The tilt terms change the antenna frame; the others add c_k f_k.
inline bool IsTiltTerm(int term) {
  return term == kTiltEast || term == kTiltNorth;
}

// True when the tilt is in the model (either component not NaN).
bool HasTilt(const AzimuthTerms& terms);

// f_k(bearing, slant) of a term that is not a tilt term; T may be a
// ceres::Jet (cos and sin are found by ADL).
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

// The line of sight `v` (ENU) in the frame of an antenna whose up axis leans
// by the vector (tilt_east, tilt_north) (rad; its length is the tilt angle,
// its direction the azimuth it leans toward): ENU turned by the tilt about
// the horizontal axis k = (-cos d, sin d, 0) perpendicular to the lean, with
// no twist about up, so a = R^T v, by Rodrigues' formula with angle -tilt,
// i.e. the angle-axis vector w = (tilt_north, -tilt_east, 0). `inverse`
// gives R a instead (antenna frame to ENU). Exact at any tilt; at zero tilt
// the first-order form (a = v + w x v) keeps the derivatives of a
// ceres::Jet finite and exact (sqrt, cos and sin are found by ADL).
template <typename T>
void TiltedLineOfSight(const T& tilt_east, const T& tilt_north, const T v[3],
                       T a[3], bool inverse = false) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T sign(inverse ? -1.0 : 1.0);
  const T w[2] = {sign * tilt_north, -sign * tilt_east};  // w[2] = 0
  const T theta2 = w[0] * w[0] + w[1] * w[1];
  // w x v with w = (w0, w1, 0).
  const T cross[3] = {w[1] * v[2], -w[0] * v[2], w[0] * v[1] - w[1] * v[0]};
  if (!(theta2 > T(1e-20))) {
    for (int i = 0; i < 3; ++i) a[i] = v[i] + cross[i];
    return;
  }
  const T theta = sqrt(theta2);
  const T c = cos(theta), s = sin(theta) / theta;
  const T along = (w[0] * v[0] + w[1] * v[1]) * (T(1.0) - c) / theta2;
  a[0] = v[0] * c + cross[0] * s + w[0] * along;
  a[1] = v[1] * c + cross[1] * s + w[1] * along;
  a[2] = v[2] * c + cross[2] * s;
}

// Azimuth (clockwise from the antenna's north, atan2(a_e, a_n)) and
// elevation of `v` (ENU) as that antenna measures them.
template <typename T>
void TiltedAzimuthElevation(const T& tilt_east, const T& tilt_north,
                            const T v[3], T* azimuth_rad, T* elevation_rad) {
  using std::atan2;
  using std::sqrt;
  T a[3];
  TiltedLineOfSight(tilt_east, tilt_north, v, a);
  *azimuth_rad = atan2(a[0], a[1]);
  *elevation_rad = atan2(a[2], sqrt(a[0] * a[0] + a[1] * a[1]));
}

// e(bearing, slant) of the terms present (NaN coefficients count as 0; the
// tilt terms are not part of it).
double AzimuthDistortion(const AzimuthTerms& terms, double bearing_rad,
                         double slant_m);

// The true bearing behind a measured azimuth: the solution of
// measured = bearing + bias + e(bearing, slant), by fixed-point iteration
// (it contracts while |de/dbearing| < 1, i.e. for any harmonic amplitudes
// below 1 rad); wrapped to (-pi, pi].
double TrueBearing(double measured_rad, double bias_rad,
                   const AzimuthTerms& terms, double slant_m);

// The same for a measurement with elevation under a model with tilt: the true
// bearing and elevation behind it, found by inverting the rotation exactly
// (the fixed point runs over the bearing of e(bearing, slant) only, and ends
// after one step without harmonics). Without tilt in `terms`, or without a
// measured elevation (NaN), the bearing is TrueBearing's and the elevation the
// measured one.
void TrueBearingElevation(double measured_azimuth_rad,
                          double measured_elevation_rad, double bias_rad,
                          const AzimuthTerms& terms, double slant_m,
                          double* bearing_rad, double* elevation_rad);

}  // namespace radarcal

#endif  // RADARCAL_CORE_AZIMUTH_MODEL_H_
