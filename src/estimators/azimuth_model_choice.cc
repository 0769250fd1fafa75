// The rules of the automatic azimuth model choice (azimuth_model_choice.h).
#include "radarcal/estimators/azimuth_model_choice.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "radarcal/core/angles.h"
#include "radarcal/core/distributions.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/diagnostics.h"

namespace radarcal {
namespace {

bool Any(const AzimuthTermSet& terms) {
  for (bool on : terms) {
    if (on) return true;
  }
  return false;
}

// The harmonics of the bearing among `terms`. (A tilt's lean also shows in
// the elevations, which separate it without bearings all around: it gets no
// idealised arc.)
std::vector<int> BearingTerms(const AzimuthTerms& terms) {
  std::vector<int> list;
  for (int k : {kHarmonic1Cos, kHarmonic1Sin, kHarmonic2Cos, kHarmonic2Sin}) {
    if (!std::isnan(terms[k])) list.push_back(k);
  }
  return list;
}

std::string Degrees(double angle_rad) {
  return FixedText(RadToDeg(angle_rad), 0);
}

}  // namespace

double ArcInflation(const AzimuthTerms& terms, double span_rad) {
  const std::vector<int> list = BearingTerms(terms);
  const int n = static_cast<int>(list.size()) + 1;
  constexpr int kSamples = 360;
  Eigen::MatrixXd moments = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd x(n);
  for (int i = 0; i < kSamples; ++i) {
    const double bearing = span_rad * ((i + 0.5) / kSamples - 0.5);
    x(0) = 1.0;
    for (int j = 1; j < n; ++j)
      x(j) = AzimuthTermBasis(list[j - 1], bearing, 0.0);
    moments += x * x.transpose();
  }
  moments /= kSamples;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(moments);
  const Eigen::VectorXd e0 = Eigen::VectorXd::Unit(n, 0);
  const double variance = e0.dot(ldlt.solve(e0));
  if (ldlt.info() != Eigen::Success || !(variance > 0.0) ||
      ldlt.rcond() < 1e-12)
    return std::numeric_limits<double>::infinity();
  return std::sqrt(variance);
}

// Bisection on the arc (the growth falls as the arc widens, to 1 at a full
// circle); for a slope in range the growth is sqrt(1 + mean^2 / sd^2).
void AddSpreadNeeded(const AzimuthTerms& terms, RouteSpread* spread) {
  const double limit = kAutoTermInflationLimit;
  if (!BearingTerms(terms).empty()) {
    double narrow = 0.0, wide = 2.0 * kPi;
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (narrow + wide);
      (ArcInflation(terms, mid) > limit ? narrow : wide) = mid;
    }
    spread->needed_bearing_span_rad = wide;
  }
  if (!std::isnan(terms[kRangeSlope])) {
    spread->needed_range_sd_m =
        spread->range_mean_m / std::sqrt(limit * limit - 1.0);
  }
}

std::string SpreadNeededText(const RadarCalibration& rc) {
  const RouteSpread& s = rc.route_spread;
  std::string text;
  if (!std::isnan(s.needed_bearing_span_rad)) {
    text += "bearings spread over at least " +
            Degrees(s.needed_bearing_span_rad) + " deg around it (its span " +
            Degrees(s.bearing_span_rad) + " deg; a route that circles it)";
  }
  if (!std::isnan(s.needed_range_sd_m)) {
    text += std::string(text.empty() ? "" : " and ") +
            "ranges with an sd of at least " +
            FixedText(s.needed_range_sd_m, 0) + " m (theirs " +
            FixedText(s.range_sd_m, 0) + " m about " +
            FixedText(s.range_mean_m, 0) + " m; fly toward and away from it)";
  }
  if (text.empty()) {
    return "a tilt is separated by bearings spread around the radar at "
           "elevations that change (circle it at more than one height)";
  }
  return text + " would separate the terms to " +
         FixedText(kAutoTermInflationLimit, 1) + "x";
}

std::vector<AzimuthTermSet> TermsCalledFor(const Calibration& c) {
  std::vector<AzimuthTermSet> chosen(c.radars.size(), AzimuthTermSet{});
  if (!c.IsUsable()) return chosen;
  for (size_t r = 0; r < c.radars.size(); ++r) {
    AzimuthTermSet& terms = chosen[r];
    for (const DiagnosticTest& t : c.radars[r].diagnostics.tests) {
      if (!t.failed) continue;
      if (t.name == kTestBearingHarmonic1 || t.name == kTestBearingHarmonic2)
        terms[kHarmonic1Cos] = terms[kHarmonic1Sin] = true;
      if (t.name == kTestBearingHarmonic2)
        terms[kHarmonic2Cos] = terms[kHarmonic2Sin] = true;
      if (t.name == kTestAzimuthRangeSlope) terms[kRangeSlope] = true;
      // Both apply to 3D radars only.
      if (t.name == kTestElevationHarmonic1 || t.name == kTestAzimuthElevation)
        terms[kTiltEast] = terms[kTiltNorth] = true;
    }
    // The tilt's azimuth error tilt tan(E) sin(b - d) is in none of the
    // azimuth tests' regressors exactly: with tan(E) ~ height / range it
    // shows as a range slope or a harmonic too. A radar that calls for the
    // tilt gets the tilt alone; what it leaves is in that fit's diagnostics.
    if (terms[kTiltEast]) {
      terms.fill(false);
      terms[kTiltEast] = terms[kTiltNorth] = true;
    }
  }
  return chosen;
}

bool TermSeparated(double inflation, double p, double p_threshold) {
  return inflation <= kAutoTermInflationLimit ||
         (inflation <= kTermInflationLimit && p < p_threshold * p_threshold);
}

std::string TermRejection(const RadarCalibration& rc, double p_threshold) {
  double statistic = 0.0;
  int dof = 0;
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    if (std::isnan(rc.azimuth_terms[k])) continue;
    statistic += std::pow(rc.azimuth_terms[k] / rc.azimuth_term_sigmas[k], 2);
    ++dof;
  }
  if (dof == 0) return "";
  const double p = ChiSquareSurvival(statistic, dof);
  const double inflation = rc.azimuth_term_inflation;
  if (!TermSeparated(inflation, p, p_threshold)) {
    const double grow = std::isfinite(inflation) ? inflation : 0.0;
    return "not separated from the bias by the route (its bias sigma would "
           "grow " +
           FixedText(grow, 6).substr(0, 4) + "x, Wald p = " + FixedText(p, 6) +
           "; " + SpreadNeededText(rc) + ")";
  }
  if (!(p < p_threshold))
    return "not supported once fitted (Wald p = " + FixedText(p, 6) + ")";
  return "";
}

std::string DescribeChoice(const Network& network,
                           const std::vector<AzimuthTermSet>& chosen) {
  std::string text = "auto:";
  bool any = false;
  for (size_t r = 0; r < chosen.size(); ++r) {
    if (!Any(chosen[r])) continue;
    text += std::string(any ? ", " : " ") + network.radars[r].id + " " +
            AzimuthModelName(chosen[r]);
    any = true;
  }
  return text + (any ? "; the others constant" : " constant for every radar");
}

}  // namespace radarcal
