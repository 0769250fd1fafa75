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
      "range_slope"};
  return kNames[term];
}

const char* AzimuthTermUnit(int term) {
  return term == kRangeSlope ? "deg_per_km" : "deg";
}

double AzimuthTermUnitScale(int term) {
  return term == kRangeSlope ? RadToDeg(1.0) * 1000.0 : RadToDeg(1.0);
}

double AzimuthDistortion(const AzimuthTerms& terms, double bearing_rad,
                         double slant_m) {
  double e = 0.0;
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    if (!std::isnan(terms[k]))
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

}  // namespace radarcal
