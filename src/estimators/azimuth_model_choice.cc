// The rules of the automatic azimuth model choice (azimuth_model_choice.h).
#include "radarcal/estimators/azimuth_model_choice.h"

#include <cmath>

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

}  // namespace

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
  const bool separated =
      inflation <= kAutoTermInflationLimit ||
      (inflation <= kTermInflationLimit && p < p_threshold * p_threshold);
  if (!separated) {
    const double grow = std::isfinite(inflation) ? inflation : 0.0;
    return "not separated from the bias by the route (its bias sigma would "
           "grow " +
           FixedText(grow, 6).substr(0, 4) + "x, Wald p = " + FixedText(p, 6) +
           ")";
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
