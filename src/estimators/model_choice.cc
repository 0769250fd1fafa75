// --model and the rules of the automatic range-bias and clock-offset choice
// (model_choice.h).
#include "radarcal/estimators/model_choice.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "radarcal/core/distributions.h"
#include "radarcal/core/number_text.h"
#include "radarcal/estimators/azimuth_model_choice.h"
#include "radarcal/estimators/diagnostics.h"

namespace radarcal {

bool BatchModel::EstimatesRangeBias(int r) const {
  return r < static_cast<int>(radar_range_bias.size()) ? radar_range_bias[r]
                                                       : estimate_range_bias;
}

bool BatchModel::EstimatesTimeOffset(int r) const {
  return r < static_cast<int>(radar_time_offset.size()) ? radar_time_offset[r]
                                                        : estimate_time_offset;
}

bool BatchModel::AnyRangeBias() const {
  if (radar_range_bias.empty()) return estimate_range_bias;
  for (bool on : radar_range_bias) {
    if (on) return true;
  }
  return false;
}

bool BatchModel::AnyTimeOffset() const {
  if (radar_time_offset.empty()) return estimate_time_offset;
  for (bool on : radar_time_offset) {
    if (on) return true;
  }
  return false;
}

namespace {

constexpr const char* kModelGrammar =
    "auto, constant, or a comma-separated list of auto, profile, harmonic, "
    "harmonic2, range, tilt, range_bias, clock_offset";

// The rule the azimuth choice uses too (azimuth_model_choice.h): a term that
// costs its bias more than kAutoTermInflationLimit must be overwhelmingly
// there. An unknown inflation (no fit without it) passes.
bool Separated(double inflation, double p, double p_threshold) {
  return std::isnan(inflation) || TermSeparated(inflation, p, p_threshold);
}

// The larger of two sigmas' growth; NaN when either is unknown.
double Growth(double with, double without) {
  if (!(std::isfinite(with) && std::isfinite(without) && without > 0.0))
    return kNaN;
  return with / without;
}

// One term's Wald test and separation into a ModelTest.
ModelTest TestTerm(const char* term, double estimate, double sigma,
                   double inflation, double p_threshold) {
  ModelTest t;
  t.term = term;
  t.statistic = std::pow(estimate / sigma, 2);
  t.p_value =
      std::isfinite(t.statistic) ? ChiSquareSurvival(t.statistic, 1) : kNaN;
  t.inflation = inflation;
  if (!Separated(inflation, t.p_value, p_threshold)) {
    t.reason =
        "not separated from the bias by the route (its sigma would "
        "grow " +
        FixedText(inflation, 6).substr(0, 4) +
        "x, Wald p = " + FixedText(t.p_value, 6) + ")";
  } else if (!(t.p_value < p_threshold)) {
    t.reason =
        "not supported once fitted (Wald p = " + FixedText(t.p_value, 6) + ")";
  }
  t.kept = t.reason.empty();
  return t;
}

}  // namespace

bool ChoosesHeightModel(const BatchModel& model) {
  return model.auto_height_model && !model.height_profile;
}

bool ChoosesAzimuthModel(const BatchModel& model) {
  return model.auto_azimuth_model && !model.HasAzimuthTerms();
}

bool ChoosesRangeBias(const BatchModel& model) {
  return model.auto_range_bias && !model.AnyRangeBias();
}

bool ChoosesTimeOffset(const BatchModel& model) {
  return model.auto_time_offset && !model.AnyTimeOffset();
}

bool ParseModelOption(const std::string& text, BatchModel* model,
                      std::string* why) {
  BatchModel parsed = *model;
  parsed.auto_height_model = parsed.height_profile = false;
  parsed.auto_azimuth_model = false;
  parsed.azimuth_terms.fill(false);
  parsed.radar_azimuth_terms.clear();
  parsed.estimate_range_bias = parsed.estimate_time_offset = false;
  parsed.auto_range_bias = parsed.auto_time_offset = false;
  parsed.radar_range_bias.clear();
  parsed.radar_time_offset.clear();
  bool automatic = false;
  bool azimuth = false;
  std::set<std::string> seen;
  const std::vector<std::string> items = CommaItems(text);
  for (const std::string& item : items) {
    std::array<bool, kNumAzimuthTerms> terms{};
    std::string unused;
    if (!seen.insert(item).second) {
      *why = "model: '" + item + "' is listed twice";
      return false;
    }
    if (item == "constant" && items.size() == 1) continue;
    if (item == "auto") {
      automatic = true;
    } else if (item == "profile") {
      parsed.height_profile = true;
    } else if (item == "range_bias") {
      parsed.estimate_range_bias = true;
    } else if (item == "clock_offset") {
      parsed.estimate_time_offset = true;
    } else if (item != "constant" && ParseAzimuthModel(item, &terms, &unused)) {
      for (int k = 0; k < kNumAzimuthTerms; ++k)
        parsed.azimuth_terms[k] = parsed.azimuth_terms[k] || terms[k];
      azimuth = true;
    } else {
      *why = "model: " +
             std::string(item == "constant" ? "constant stands alone"
                                            : "unknown term '" + item + "'") +
             " (" + kModelGrammar + ")";
      return false;
    }
  }
  if (automatic) {
    parsed.auto_height_model = !parsed.height_profile;
    parsed.auto_azimuth_model = !azimuth;
    parsed.auto_range_bias = !parsed.estimate_range_bias;
    parsed.auto_time_offset = !parsed.estimate_time_offset;
  }
  parsed.model = text;
  *model = parsed;
  return true;
}

std::string NuisanceModelName(const NuisanceTerms& terms) {
  if (terms.range_bias && terms.clock_offset) return "range_bias+clock_offset";
  if (terms.range_bias) return "range_bias";
  if (terms.clock_offset) return "clock_offset";
  return "constant";
}

BatchModel WithNuisanceTerms(const BatchModel& model,
                             const std::vector<NuisanceTerms>& terms) {
  BatchModel stated = model;
  stated.auto_range_bias = stated.auto_time_offset = false;
  stated.estimate_range_bias = stated.estimate_time_offset = false;
  stated.radar_range_bias.assign(terms.size(), false);
  stated.radar_time_offset.assign(terms.size(), false);
  bool all_range = !terms.empty(), all_clock = !terms.empty();
  for (size_t r = 0; r < terms.size(); ++r) {
    stated.radar_range_bias[r] = terms[r].range_bias;
    stated.radar_time_offset[r] = terms[r].clock_offset;
    all_range = all_range && terms[r].range_bias;
    all_clock = all_clock && terms[r].clock_offset;
  }
  // Clock offsets are relative: the radars without one are assumed to share
  // one clock. All radars but one with an offset is the same model as all of
  // them with their mean held, whose prior holds each offset near the mean
  // rather than near one radar's clock, which may itself be off; and when at
  // least half the clocks are off, the rest agreeing is the weaker
  // assumption (stress_clock_offset_large: a subset left 3.1x the bound, all
  // radars 1.02x), so every radar gets one.
  // Likewise range biases: with half the radars' ranges biased, the others
  // being exact is the weaker assumption (stress_range_bias: a subset left
  // 1.6x the bound, all radars 1.0x).
  int clocks = 0, ranges = 0;
  for (const NuisanceTerms& t : terms) {
    clocks += t.clock_offset ? 1 : 0;
    ranges += t.range_bias ? 1 : 0;
  }
  const int n = static_cast<int>(terms.size());
  if (n >= 3 && 2 * clocks >= n) all_clock = true;
  if (n >= 3 && 2 * ranges >= n) all_range = true;
  // Every radar: the global switch, built exactly as the explicit flag.
  if (all_range) {
    stated.radar_range_bias.clear();
    stated.estimate_range_bias = true;
  }
  if (all_clock) {
    stated.radar_time_offset.clear();
    stated.estimate_time_offset = true;
  }
  return stated;
}

std::vector<NuisanceTerms> NuisanceCalledFor(const Calibration& c) {
  std::vector<NuisanceTerms> chosen(c.radars.size());
  if (!c.IsUsable()) return chosen;
  for (size_t r = 0; r < c.radars.size(); ++r) {
    for (const DiagnosticTest& t : c.radars[r].diagnostics.tests) {
      if (!t.failed) continue;
      if (t.name == kTestRangeOffset) chosen[r].range_bias = true;
      if (t.name == kTestClockOffset) chosen[r].clock_offset = true;
    }
  }
  return chosen;
}

std::vector<NuisanceTerms> NuisanceFitted(const Calibration& c) {
  std::vector<NuisanceTerms> fitted(c.radars.size());
  for (size_t r = 0; r < c.radars.size(); ++r) {
    fitted[r].range_bias = std::isfinite(c.radars[r].range_bias_m);
    fitted[r].clock_offset = std::isfinite(c.radars[r].time_offset_s);
  }
  return fitted;
}

NuisanceTerms TestNuisanceTerms(const Calibration& without,
                                const Calibration& with, int r,
                                const NuisanceTerms& added, double p_threshold,
                                std::vector<ModelTest>* tests) {
  const RadarCalibration& rc = with.radars[r];
  double inflation = kNaN, height = kNaN;
  if (without.IsUsable()) {
    const RadarCalibration& before = without.radars[r];
    inflation = Growth(rc.azimuth_correction_model_sigma_rad,
                       before.azimuth_correction_model_sigma_rad);
    height = Growth(with.target_height_sigma_m, without.target_height_sigma_m);
  }
  auto test = [&](const char* term, double estimate, double sigma) {
    tests->push_back(TestTerm(term, estimate, sigma, inflation, p_threshold));
    tests->back().radar = rc.id;
    tests->back().height_inflation = height;
    return tests->back().kept;
  };
  NuisanceTerms kept;
  if (added.range_bias)
    kept.range_bias =
        test("range_bias", rc.range_bias_m, rc.range_bias_sigma_m);
  if (added.clock_offset) {
    kept.clock_offset =
        test("clock_offset", rc.time_offset_s, rc.time_offset_sigma_s);
  }
  return kept;
}

std::string DescribeNuisanceChoice(const Network& network,
                                   const std::vector<NuisanceTerms>& chosen) {
  std::string text = "auto:";
  bool any = false;
  for (size_t r = 0; r < chosen.size(); ++r) {
    if (chosen[r] == NuisanceTerms{}) continue;
    text += std::string(any ? ", " : " ") + network.radars[r].id + " " +
            NuisanceModelName(chosen[r]);
    any = true;
  }
  const bool every = any && std::find(chosen.begin(), chosen.end(),
                                      NuisanceTerms{}) == chosen.end();
  if (every) return text;
  return text + (any ? "; the others constant" : " constant for every radar");
}

}  // namespace radarcal
