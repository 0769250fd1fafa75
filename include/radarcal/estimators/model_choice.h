// --model: the whole batch model in one option, and the rules of its automatic
// choice of each radar's range bias and clock offset (CalibrateBatch drives
// it, batch.cc).
//
// Grammar: --model=auto | constant | TERM[,TERM...], where a TERM is auto,
// profile (the drone height at every knot, 2D radars), an azimuth term
// (harmonic, harmonic2, range; BatchModel::azimuth_terms), range_bias or
// clock_offset (on every radar). A listed term is estimated; a component not
// named is held constant, or chosen automatically when the list holds auto:
// the height by --height_model=auto, the azimuth model by
// --azimuth_model=auto, and range bias and clock offset as follows. The flight
// is fitted without them; each radar whose residual test of that effect
// fails (range_offset, clock_offset; diagnostics.h) gets the term, and the
// flight is fitted again. A radar keeps the term when
//  - it is supported: (term / sigma)^2 against chi-square with one dof at the
//    diagnostics' p threshold (a Wald test), and
//  - the route separates it from the radar's azimuth bias: the bias's model
//    sigma grows by at most kAutoTermInflationLimit over the fit without the
//    term (kTermInflationLimit when the Wald p-value is below the threshold
//    squared; the azimuth choice's rule);
// otherwise it is dropped with a warning that says why, and the flight is
// fitted once more with the terms that stay. Each refit's tests may call for
// more (kMaxNuisanceFits refits at most, batch.cc); a term called for on at
// least half the radars (of 3 or more) goes on every radar
// (WithNuisanceTerms). The drone height's sigma growth
// is reported too: range biases on most radars of a 2D network trade against
// the height (stress_range_bias: 0.6 -> 14 m) while the biases' sigmas do not
// move (the bound 0.0452 -> 0.0454 deg), so it warns instead of dropping
// them; a height that changes is the height model's (--height_model=auto,
// fitted around this choice). When the fit without them fails in its solve,
// or its mixture calls nearly half a radar's detections clutter (a clock
// offset beyond the knot interval), every radar gets a clock offset, and the
// same rules decide which keep it.
#ifndef RADARCAL_ESTIMATORS_MODEL_CHOICE_H_
#define RADARCAL_ESTIMATORS_MODEL_CHOICE_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"

namespace radarcal {

// --model's text into `model`: sets its height, azimuth, range-bias and
// clock-offset components (and their automatic choices); false with a reason
// when the text is not in the grammar above.
bool ParseModelOption(const std::string& text, BatchModel* model,
                      std::string* why);

// Whether CalibrateBatch chooses each component: its auto flag, unless the
// component is stated (a term set on the struct by hand, as an explicit flag
// does, wins).
bool ChoosesHeightModel(const BatchModel& model);
bool ChoosesAzimuthModel(const BatchModel& model);
bool ChoosesRangeBias(const BatchModel& model);
bool ChoosesTimeOffset(const BatchModel& model);

// The range bias and clock offset of one radar.
struct NuisanceTerms {
  bool range_bias = false;
  bool clock_offset = false;
  bool operator==(const NuisanceTerms& o) const {
    return range_bias == o.range_bias && clock_offset == o.clock_offset;
  }
  bool operator!=(const NuisanceTerms& o) const { return !(*this == o); }
};

// "constant", "range_bias", "clock_offset" or "range_bias+clock_offset" (no
// comma: it is a runs.csv cell).
std::string NuisanceModelName(const NuisanceTerms& terms);

// `model` with exactly these terms per radar, and no automatic choice of them.
BatchModel WithNuisanceTerms(const BatchModel& model,
                             const std::vector<NuisanceTerms>& terms);

// Per radar, the terms its failed residual tests call for (none when `c` is
// not usable).
std::vector<NuisanceTerms> NuisanceCalledFor(const Calibration& c);

// The terms calibration `c` was fitted with (its range_bias_m and
// time_offset_s are finite exactly then).
std::vector<NuisanceTerms> NuisanceFitted(const Calibration& c);

// Tests the terms `with` added to radar r over `without` (the fit without
// them); appends one ModelTest per term to `tests` and returns the terms that
// are kept.
NuisanceTerms TestNuisanceTerms(const Calibration& without,
                                const Calibration& with, int r,
                                const NuisanceTerms& added, double p_threshold,
                                std::vector<ModelTest>* tests);

// "auto: R1 range_bias, R3 clock_offset; the others constant" (or "auto:
// constant for every radar").
std::string DescribeNuisanceChoice(const Network& network,
                                   const std::vector<NuisanceTerms>& chosen);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_MODEL_CHOICE_H_
