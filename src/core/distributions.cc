// Incomplete gamma and beta functions and the tail probabilities built on them.
#include "radarcal/core/distributions.h"

#include <cmath>
#include <limits>

namespace radarcal {
namespace {

constexpr double kEpsilon = 1e-15;
constexpr double kTiny = 1e-300;
constexpr int kMaxTerms = 100000;
constexpr double kNaNValue = std::numeric_limits<double>::quiet_NaN();

// One step of the modified Lentz method for a continued fraction
// b0 + a1 / (b1 + a2 / (b2 + ...)): updates c and d for the partial numerator
// `an` and denominator `bn` and returns the factor the value changes by.
double LentzStep(double an, double bn, double* c, double* d) {
  *d = bn + an * *d;
  if (std::abs(*d) < kTiny) *d = kTiny;
  *c = bn + an / *c;
  if (std::abs(*c) < kTiny) *c = kTiny;
  *d = 1.0 / *d;
  return *d * *c;
}

// P(a, x) by its power series; converges fast for x < a + 1.
double GammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < kMaxTerms; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * kEpsilon) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// Q(a, x) by its continued fraction; for x >= a + 1.
double GammaQContinuedFraction(double a, double x) {
  const double b0 = x + 1.0 - a;
  double c = 1.0 / kTiny, d = 1.0 / b0, h = d;
  for (int i = 1; i < kMaxTerms; ++i) {
    const double delta = LentzStep(-i * (i - a), b0 + 2.0 * i, &c, &d);
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

// The continued fraction of I_x(a, b); converges for
// x < (a + 1) / (a + b + 2).
double BetaContinuedFraction(double x, double a, double b) {
  // The leading 1 / (1 + d1 / (1 + ...)), d1 = -(a + b) x / (a + 1).
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m < kMaxTerms; ++m) {
    const int m2 = 2 * m;
    h *= LentzStep(m * (b - m) * x / ((a - 1.0 + m2) * (a + m2)), 1.0, &c, &d);
    const double delta = LentzStep(
        -(a + m) * (a + b + m) * x / ((a + m2) * (a + 1.0 + m2)), 1.0, &c, &d);
    h *= delta;
    if (std::abs(delta - 1.0) < kEpsilon) break;
  }
  return h;
}

}  // namespace

double RegularizedGammaP(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return kNaNValue;
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  return x < a + 1.0 ? GammaPSeries(a, x) : 1.0 - GammaQContinuedFraction(a, x);
}

double RegularizedGammaQ(double a, double x) {
  if (!(a > 0.0) || !(x >= 0.0)) return kNaNValue;
  if (x == 0.0) return 1.0;
  if (std::isinf(x)) return 0.0;
  return x < a + 1.0 ? 1.0 - GammaPSeries(a, x) : GammaQContinuedFraction(a, x);
}

double RegularizedBeta(double x, double a, double b) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) return kNaNValue;
  if (x == 0.0 || x == 1.0) return x;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
               a * std::log(x) + b * std::log1p(-x));
  // The fraction converges quickly on this side; the other by symmetry.
  if (x < (a + 1.0) / (a + b + 2.0))
    return front * BetaContinuedFraction(x, a, b) / a;
  return 1.0 - front * BetaContinuedFraction(1.0 - x, b, a) / b;
}

double ChiSquareSurvival(double x, double dof) {
  if (std::isnan(x) || !(dof > 0.0)) return kNaNValue;
  if (x <= 0.0) return 1.0;
  return RegularizedGammaQ(0.5 * dof, 0.5 * x);
}

double FSurvival(double x, double dof1, double dof2) {
  if (std::isnan(x) || !(dof1 > 0.0) || !(dof2 > 0.0)) return kNaNValue;
  if (x <= 0.0) return 1.0;
  // Beyond ~1e7 the beta function's log-gammas lose more digits than the
  // difference from the limit, chi-square(dof1) / dof1, is worth.
  if (dof2 > 1e7) return ChiSquareSurvival(x * dof1, dof1);
  // P(F > x) = I_{d2 / (d2 + d1 x)}(d2 / 2, d1 / 2).
  return RegularizedBeta(dof2 / (dof2 + dof1 * x), 0.5 * dof2, 0.5 * dof1);
}

double StudentTTwoSided(double t, double dof) {
  if (std::isnan(t) || !(dof > 0.0)) return kNaNValue;
  return RegularizedBeta(dof / (dof + t * t), 0.5 * dof, 0.5);
}

double NormalSurvival(double z) {
  if (std::isnan(z)) return kNaNValue;
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

}  // namespace radarcal
