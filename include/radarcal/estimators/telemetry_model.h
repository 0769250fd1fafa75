// What the batch problem estimates from a drone log (BatchModel::telemetry).
#ifndef RADARCAL_ESTIMATORS_TELEMETRY_MODEL_H_
#define RADARCAL_ESTIMATORS_TELEMETRY_MODEL_H_

#include <string>

namespace radarcal {

struct TelemetryModel {
  // Per-axis sigma of a fix whose log gives none (m): where the log has
  // too few fixes to estimate it, or estimate_sigma is off.
  double default_sigma_m = 3.0;
  // The sigma of fixes without one, estimated from the log itself: the
  // robust scatter of its second differences, horizontal and vertical apart
  // (EstimateFixSigma, estimators/telemetry.h).
  bool estimate_sigma = true;
  // The log's clock offset (stamped = true + offset): estimated from this
  // first guess's neighbourhood (a search of +- max_clock_offset_s on the
  // radars' ranges finds it), else held at the search's value.
  bool estimate_clock_offset = true;
  double max_clock_offset_s = 60.0;
  double clock_search_step_s = 0.25;
  // A constant offset of the log's positions (antenna lever arm, datum);
  // horizontal only with 2D radars (the up offset is the height's).
  bool estimate_position_offset = false;
  double position_offset_prior_sigma_m = 10.0;
  // Fixes further than this many sigmas from the trajectory after the clock
  // search are left out; when most are, the log is not used (another flight).
  double gate_sigmas = 5.0;

  bool Check(std::string* why) const {
    if (!(default_sigma_m > 0.0) || !(max_clock_offset_s >= 0.0) ||
        !(clock_search_step_s > 0.0) ||
        !(position_offset_prior_sigma_m > 0.0) || !(gate_sigmas > 0.0)) {
      *why = "telemetry: sigmas, step and gate must be > 0";
      return false;
    }
    return true;
  }
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_TELEMETRY_MODEL_H_
