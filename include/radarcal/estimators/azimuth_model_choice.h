// --azimuth_model=auto: which azimuth error terms each radar gets
// (CalibrateBatch drives it, batch.cc). The flight is fitted with the constant
// model; each radar whose residual diagnostics find a bearing harmonic or a
// range slope (a failed test, diagnostics.h) gets that term, a 3D radar whose
// elevation varies with bearing or azimuth with elevation (the signatures of
// an antenna that is not level) the tilt alone (the tilt's azimuth error also
// shows in the range-slope and harmonic tests), and the flight is fitted
// again. A
// radar keeps its terms when
//  - they are supported: sum (term / sigma)^2 against chi-square with one dof
//    per term at the diagnostics' p threshold (a Wald test, the terms taken
//    as uncorrelated), and
//  - the route separates them from its bias: its bias sigma is at most
//    kAutoTermInflationLimit times the sigma with the terms known, or up to
//    kTermInflationLimit times when the Wald test's p-value is below the
//    threshold squared (a term that costs the bias that much must be
//    overwhelmingly there);
// otherwise it goes back to the constant model, with a warning that says why,
// and the flight is fitted once more with the terms that stay. What was chosen
// is in Calibration::azimuth_model.
#ifndef RADARCAL_ESTIMATORS_AZIMUTH_MODEL_CHOICE_H_
#define RADARCAL_ESTIMATORS_AZIMUTH_MODEL_CHOICE_H_

#include <array>
#include <string>
#include <vector>

#include "radarcal/core/azimuth_model.h"
#include "radarcal/core/types.h"

namespace radarcal {

// A radar whose terms make its bias sigma grow by more than this over the
// sigma with the terms known is not separated from them by the route (a
// warning with an explicit model).
inline constexpr double kTermInflationLimit = 3.0;
// The automatic choice keeps a term beyond this only when it is overwhelmingly
// supported: a false alarm's term that is barely separated costs its radar
// more than a missed one (one such flight in 200 clean paper flights, Wald
// p = 3e-5, inflation 2.96: its bias 12 bounds off).
inline constexpr double kAutoTermInflationLimit = 1.5;

using AzimuthTermSet = std::array<bool, kNumAzimuthTerms>;

// The keep rule of a fitted term: its radar's bias sigma grows by at most
// kAutoTermInflationLimit, or kTermInflationLimit when its Wald p-value is
// below the threshold squared (false for a NaN inflation).
bool TermSeparated(double inflation, double p, double p_threshold);

// Per radar, the terms its failed diagnostics call for.
std::vector<AzimuthTermSet> TermsCalledFor(const Calibration& c);

// Why radar `rc`'s fitted terms are not kept ("" when they are, or it has
// none).
std::string TermRejection(const RadarCalibration& rc, double p_threshold);

// The spread a radar's terms need (RouteSpread::needed_*): the smallest arc
// of bearings spread evenly over it, and the smallest sd of slant ranges about
// the route's mean range, at which the terms make the bias sigma at most
// kAutoTermInflationLimit times the sigma with them known. An idealised
// figure: the track known, no priors, bearing and range terms taken apart.
void AddSpreadNeeded(const AzimuthTerms& terms, RouteSpread* spread);

// The bias sigma's growth by the bearing terms of `terms` for bearings spread
// evenly over an arc of `span_rad` (1 for a full circle; infinite for none).
double ArcInflation(const AzimuthTerms& terms, double span_rad);

// "bearings spread over at least 222 deg would separate it (they span 72
// deg)", and likewise for ranges: what the route of `rc` lacks (for a tilt
// alone, in words).
std::string SpreadNeededText(const RadarCalibration& rc);

// "auto: R1 harmonic, R3 range; the others constant" (or "auto: constant for
// every radar").
std::string DescribeChoice(const Network& network,
                           const std::vector<AzimuthTermSet>& chosen);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_AZIMUTH_MODEL_CHOICE_H_
