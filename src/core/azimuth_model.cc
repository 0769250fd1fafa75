#include "radarcal/core/azimuth_model.h"

#include <limits>

#include "radarcal/core/angles.h"

namespace radarcal {

AzimuthTerms NoAzimuthTerms() {
  AzimuthTerms terms;
  terms.fill(std::numeric_limits<double>::quiet_NaN());
  return terms;
}

const char* AzimuthTermName(int term) {
  static const char* const kNames[kNumAzimuthTerms] = {
      "harmonic1_cos", "harmonic1_sin", "harmonic2_cos", "harmonic2_sin",
      "range_slope",   "tilt_east",     "tilt_north"};
  return kNames[term];
}

const char* AzimuthTermUnit(int term) {
  return term == kRangeSlope ? "deg_per_km" : "deg";
}

double AzimuthTermUnitScale(int term) {
  return term == kRangeSlope ? RadToDeg(1.0) * 1000.0 : RadToDeg(1.0);
}

bool HasTilt(const AzimuthTerms& terms) {
  return !std::isnan(terms[kTiltEast]) || !std::isnan(terms[kTiltNorth]);
}

double AzimuthDistortion(const AzimuthTerms& terms, double bearing_rad,
                         double slant_m) {
  double e = 0.0;
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    if (!std::isnan(terms[k]) && !IsTiltTerm(k))
      e += terms[k] * AzimuthTermBasis(k, bearing_rad, slant_m);
  }
  return e;
}

double TrueBearing(double measured_rad, double bias_rad,
                   const AzimuthTerms& terms, double slant_m) {
  const double constant = measured_rad - bias_rad;
  double bearing = constant;
  // The error of each step shrinks by |de/dbearing| (a few mrad): 50 steps
  // reach double precision for any realistic model.
  for (int i = 0; i < 50; ++i) {
    const double next = constant - AzimuthDistortion(terms, bearing, slant_m);
    if (std::abs(next - bearing) < 1e-15) {
      bearing = next;
      break;
    }
    bearing = next;
  }
  return WrapToPi(bearing);
}

void TrueBearingElevation(double measured_azimuth_rad,
                          double measured_elevation_rad, double bias_rad,
                          const AzimuthTerms& terms, double slant_m,
                          double* bearing_rad, double* elevation_rad) {
  *elevation_rad = measured_elevation_rad;
  if (!HasTilt(terms) || std::isnan(measured_elevation_rad)) {
    *bearing_rad = TrueBearing(measured_azimuth_rad, bias_rad, terms, slant_m);
    return;
  }
  const double east = std::isnan(terms[kTiltEast]) ? 0.0 : terms[kTiltEast];
  const double north = std::isnan(terms[kTiltNorth]) ? 0.0 : terms[kTiltNorth];
  const double ce = std::cos(measured_elevation_rad);
  const double constant = measured_azimuth_rad - bias_rad;
  double bearing = constant, elevation = measured_elevation_rad;
  // The antenna's azimuth depends on the true bearing through e only: the
  // error of each step shrinks by |de/dbearing| as in TrueBearing.
  for (int i = 0; i < 50; ++i) {
    const double antenna_azimuth =
        constant - AzimuthDistortion(terms, bearing, slant_m);
    const double a[3] = {ce * std::sin(antenna_azimuth),
                         ce * std::cos(antenna_azimuth),
                         std::sin(measured_elevation_rad)};
    double v[3];
    TiltedLineOfSight(east, north, a, v, /*inverse=*/true);
    const double next = std::atan2(v[0], v[1]);
    elevation = std::atan2(v[2], std::hypot(v[0], v[1]));
    const bool settled = std::abs(WrapToPi(next - bearing)) < 1e-15;
    bearing = next;
    if (settled) break;
  }
  *bearing_rad = WrapToPi(bearing);
  *elevation_rad = elevation;
}

}  // namespace radarcal
