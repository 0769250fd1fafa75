// calibration.json and truth.json: writing, and validated reading.
#include "radarcal/io/calibration_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <utility>

#include "radarcal/core/angles.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/json.h"
#include "radarcal/io/schema.h"

namespace radarcal {
namespace {

using OrderedJson = nlohmann::ordered_json;

// One residual test (estimators/diagnostics.h); NaN numbers become null.
OrderedJson TestToJson(const DiagnosticTest& t) {
  OrderedJson j;
  j["tested"] = t.tested;
  j["failed"] = t.failed;
  if (!t.note.empty()) j["note"] = t.note;
  if (t.tested) {
    j["statistic"] = JsonNumberOrNull(t.statistic);
    j["distribution"] = t.distribution;
    j["dof"] = OrderedJson::array(
        {JsonNumberOrNull(t.dof1), JsonNumberOrNull(t.dof2)});
    j["p_value"] = JsonNumberOrNull(t.p_value);
    j["conditional_p_value"] = JsonNumberOrNull(t.conditional_p_value);
    j["given"] = t.given;
  }
  if (!std::isnan(t.effect)) {
    j["effect"] = JsonNumberOrNull(t.effect);
    j["effect_sigma"] = JsonNumberOrNull(t.effect_sigma);
  }
  j["unit"] = t.unit;
  if (!t.coefficients.empty()) {
    j["coefficients"] = OrderedJson::array();
    j["coefficient_sigmas"] = OrderedJson::array();
    for (size_t i = 0; i < t.coefficients.size(); ++i) {
      j["coefficients"].push_back(JsonNumberOrNull(t.coefficients[i]));
      j["coefficient_sigmas"].push_back(
          JsonNumberOrNull(t.coefficient_sigmas[i]));
    }
  }
  return j;
}

// A radar's residual diagnostics: per component (range, azimuth, elevation)
// the lag-1 autocorrelation and variance inflation, and every test by name.
OrderedJson DiagnosticsToJson(const RadarDiagnostics& d) {
  OrderedJson j;
  j["residuals"] = d.residuals;
  j["p_threshold"] = JsonNumberOrNull(d.p_threshold);
  j["autocorrelation"] = {
      {"range", JsonNumberOrNull(d.range_autocorrelation)},
      {"azimuth", JsonNumberOrNull(d.azimuth_autocorrelation)},
      {"elevation", JsonNumberOrNull(d.elevation_autocorrelation)}};
  j["variance_inflation"] = {
      {"range", JsonNumberOrNull(d.range_variance_inflation)},
      {"azimuth", JsonNumberOrNull(d.azimuth_variance_inflation)},
      {"elevation", JsonNumberOrNull(d.elevation_variance_inflation)}};
  j["tests"] = OrderedJson::object();
  for (const DiagnosticTest& t : d.tests) j["tests"][t.name] = TestToJson(t);
  return j;
}

// The azimuth error terms beyond the bias: "<term>_<unit>" and
// "<term>_sigma_<unit>" for each term in the model (core/azimuth_model.h).
std::string TermKey(int term, bool sigma) {
  return std::string(AzimuthTermName(term)) + (sigma ? "_sigma_" : "_") +
         AzimuthTermUnit(term);
}

// How the route spread the radar's measurements, and what its terms need.
OrderedJson RouteSpreadToJson(const RouteSpread& s) {
  OrderedJson j;
  j["separated"] = s.separated;
  j["bearing_span_deg"] = JsonNumberOrNull(RadToDeg(s.bearing_span_rad));
  j["needed_bearing_span_deg"] =
      JsonNumberOrNull(RadToDeg(s.needed_bearing_span_rad));
  j["range_mean_m"] = JsonNumberOrNull(s.range_mean_m);
  j["range_sd_m"] = JsonNumberOrNull(s.range_sd_m);
  j["needed_range_sd_m"] = JsonNumberOrNull(s.needed_range_sd_m);
  return j;
}

void ReadRouteSpread(const std::string& path, const nlohmann::json* json,
                     JsonFields* parent, RouteSpread* s) {
  if (json == nullptr) return;
  JsonFields f(path, parent->pointer() + "/route", *json);
  f.OnlyKeys({"separated", "bearing_span_deg", "needed_bearing_span_deg",
              "range_mean_m", "range_sd_m", "needed_range_sd_m"});
  f.OptionalBool("separated", &s->separated);
  double span_deg = kNaN, needed_span_deg = kNaN;
  f.OptionalNumberIn("bearing_span_deg", 0.0, 360.0, &span_deg);
  f.OptionalNumberIn("needed_bearing_span_deg", 0.0, 360.0, &needed_span_deg);
  s->bearing_span_rad = DegToRad(span_deg);
  s->needed_bearing_span_rad = DegToRad(needed_span_deg);
  f.OptionalNumberIn("range_mean_m", 0.0, 1e8, &s->range_mean_m);
  f.OptionalNumberIn("range_sd_m", 0.0, 1e8, &s->range_sd_m);
  f.OptionalNumberIn("needed_range_sd_m", 0.0, 1e9, &s->needed_range_sd_m);
  parent->Absorb(f);
}

OrderedJson AzimuthModelToJson(const RadarCalibration& r, bool usable) {
  OrderedJson j = OrderedJson::object();
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    if (std::isnan(r.azimuth_terms[k])) continue;
    const double scale = AzimuthTermUnitScale(k);
    j[TermKey(k, false)] =
        usable ? JsonNumberOrNull(r.azimuth_terms[k] * scale) : nullptr;
    j[TermKey(k, true)] =
        usable ? JsonNumberOrNull(r.azimuth_term_sigmas[k] * scale) : nullptr;
  }
  j["bias_sigma_inflation"] =
      usable ? JsonNumberOrNull(r.azimuth_term_inflation) : nullptr;
  if (usable) j["route"] = RouteSpreadToJson(r.route_spread);
  return j;
}

OrderedJson RadarToJson(const RadarCalibration& r, bool usable) {
  auto valid = [usable](double value) {
    return usable ? JsonNumberOrNull(value) : nullptr;
  };
  OrderedJson j;
  j["radar_id"] = r.id;
  j["azimuth_correction_deg"] = valid(RadToDeg(r.azimuth_correction_rad));
  j["azimuth_correction_sigma_deg"] =
      valid(RadToDeg(r.azimuth_correction_sigma_rad));
  j["detections"] = r.detections;
  j["detections_used"] = r.detections_used;
  j["outliers"] = r.outliers;
  if (!std::isnan(r.range_bias_m)) {
    j["range_bias_m"] = valid(r.range_bias_m);
    j["range_bias_sigma_m"] = valid(r.range_bias_sigma_m);
  }
  if (!std::isnan(r.time_offset_s)) {
    j["time_offset_s"] = valid(r.time_offset_s);
    j["time_offset_sigma_s"] = valid(r.time_offset_sigma_s);
  }
  if (!std::isnan(r.range_sigma_m))
    j["range_sigma_m"] = JsonNumberOrNull(r.range_sigma_m);
  if (!std::isnan(r.azimuth_sigma_rad)) {
    j["azimuth_sigma_deg"] = JsonNumberOrNull(RadToDeg(r.azimuth_sigma_rad));
  }
  if (!std::isnan(r.range_sigma_m) || !std::isnan(r.azimuth_sigma_rad)) {
    j["sigmas_estimated"] = r.sigmas_estimated;
  }
  if (!std::isnan(r.azimuth_correction_model_sigma_rad)) {
    j["azimuth_correction_model_sigma_deg"] =
        valid(RadToDeg(r.azimuth_correction_model_sigma_rad));
    j["azimuth_correction_sandwich_sigma_deg"] =
        valid(RadToDeg(r.azimuth_correction_sandwich_sigma_rad));
  }
  if (!std::isnan(r.clutter_share)) {
    j["clutter_share"] = JsonNumberOrNull(r.clutter_share);
    j["clutter_range_spread_m"] = JsonNumberOrNull(r.clutter_range_spread_m);
    j["clutter_azimuth_spread_deg"] =
        JsonNumberOrNull(RadToDeg(r.clutter_azimuth_spread_rad));
  }
  if (r.HasAzimuthTerms()) j["azimuth_model"] = AzimuthModelToJson(r, usable);
  if (usable && r.diagnostics.computed)
    j["diagnostics"] = DiagnosticsToJson(r.diagnostics);
  return j;
}

// The radars' positions as the estimators used them: ENU metres about the
// origin and, when the network has an origin, WGS-84 as well.
OrderedJson NetworkPositionsToJson(const Network& network) {
  OrderedJson j;
  std::optional<LocalFrame> frame;
  if (network.origin) {
    frame.emplace(*network.origin);
    j["origin"] = {{"lat_deg", network.origin->lat_deg},
                   {"lon_deg", network.origin->lon_deg},
                   {"height_m", network.origin->height_m}};
  } else {
    j["origin"] = nullptr;
  }
  j["radars"] = OrderedJson::array();
  for (const RadarSite& site : network.radars) {
    OrderedJson r;
    r["radar_id"] = site.id;
    r["east_m"] = site.position_enu_m.x();
    r["north_m"] = site.position_enu_m.y();
    r["up_m"] = site.position_enu_m.z();
    if (frame) {
      const GeodeticPoint p = frame->ToGeodetic(site.position_enu_m);
      r["lat_deg"] = p.lat_deg;
      r["lon_deg"] = p.lon_deg;
      r["height_m"] = p.height_m;
    }
    j["radars"].push_back(r);
  }
  return j;
}

OrderedJson CalibrationToJson(const Calibration& c) {
  const bool usable = c.IsUsable();
  OrderedJson j;
  j["estimator"] = c.estimator;
  j["status"] = CalibrationStatusName(c.status);
  if (!c.message.empty()) j["message"] = c.message;
  if (!c.azimuth_model.empty()) j["azimuth_model"] = c.azimuth_model;
  if (!c.height_model.empty()) j["height_model"] = c.height_model;
  if (!c.nuisance_model.empty()) j["nuisance_model"] = c.nuisance_model;
  if (!c.model_tests.empty()) {
    j["model_tests"] = OrderedJson::array();
    for (const ModelTest& t : c.model_tests) {
      j["model_tests"].push_back(
          {{"term", t.term},
           {"radar_id", t.radar},
           {"wald_statistic", JsonNumberOrNull(t.statistic)},
           {"p_value", JsonNumberOrNull(t.p_value)},
           {"bias_sigma_growth", JsonNumberOrNull(t.inflation)},
           {"height_sigma_growth", JsonNumberOrNull(t.height_inflation)},
           {"kept", t.kept},
           {"reason", t.reason}});
    }
  }
  j["radars"] = OrderedJson::array();
  for (const RadarCalibration& r : c.radars)
    j["radars"].push_back(RadarToJson(r, usable));
  OrderedJson solver;
  solver[c.iterations_key] = c.iterations;
  solver["solve_time_s"] = c.solve_time_s;
  solver["termination"] = c.termination;
  j["solver"] = solver;
  if (c.epochs_used >= 0) j["epochs_used"] = c.epochs_used;
  if (c.epochs_dropped >= 0) j["epochs_dropped"] = c.epochs_dropped;
  if (c.epochs_singular >= 0) j["epochs_singular"] = c.epochs_singular;
  if (c.knots >= 0) {
    j["knots"] = c.knots;
    j["knot_interval_s"] = JsonNumberOrNull(c.knot_interval_s);
    j["trajectory_time_s"] =
        "trajectory.csv has one row per knot; within each segment the knots "
        "lie at start_s + k * knot_interval_s (k = 0 .. knots - 1), and the "
        "drone's position between two knots is their linear interpolation";
  }
  if (!c.segments.empty()) {
    j["segments"] = OrderedJson::array();
    for (const TrajectorySegment& s : c.segments) {
      j["segments"].push_back({{"start_s", s.start_s},
                               {"end_s", s.end_s},
                               {"knots", s.knots},
                               {"measurements", s.measurements}});
    }
  }
  if (c.excluded > 0) j["measurements_excluded"] = c.excluded;
  if (!std::isnan(c.target_height_m)) {
    j["target_height_m"] = JsonNumberOrNull(c.target_height_m);
    if (!std::isnan(c.target_height_sigma_m)) {
      j["target_height_sigma_m"] = JsonNumberOrNull(c.target_height_sigma_m);
    }
  }
  if (c.telemetry_fixes > 0) {
    OrderedJson t;
    t["fixes"] = c.telemetry_fixes;
    t["clock_offset_s"] = JsonNumberOrNull(c.telemetry_clock_offset_s);
    t["clock_offset_sigma_s"] =
        JsonNumberOrNull(c.telemetry_clock_offset_sigma_s);
    if (std::isfinite(c.telemetry_offset_enu_m.x())) {
      t["offset_enu_m"] = {c.telemetry_offset_enu_m.x(),
                           c.telemetry_offset_enu_m.y(),
                           c.telemetry_offset_enu_m.z()};
    }
    if (std::isfinite(c.telemetry_fix_sigma_m.x())) {
      t["fix_sigma_h_m"] = c.telemetry_fix_sigma_m.x();
      t["fix_sigma_v_m"] = c.telemetry_fix_sigma_m.y();
      t["fix_sigma_source"] =
          c.telemetry_fix_sigma_estimated ? "estimated" : "default";
    }
    j["drone_log"] = t;
  }
  j["warnings"] = c.warnings;
  return j;
}

// The optional "azimuth_model" object of a radar result (AzimuthModelToJson):
// a term's coefficient and sigma, each within a plausible range.
void ReadAzimuthModel(const std::string& path, const std::string& pointer,
                      const nlohmann::json* json, JsonFields* parent,
                      RadarCalibration* r) {
  if (json == nullptr) return;
  JsonFields f(path, pointer + "/azimuth_model", *json);
  std::vector<std::string> keys = {"bias_sigma_inflation", "route"};
  for (int k = 0; k < kNumAzimuthTerms; ++k) {
    keys.push_back(TermKey(k, false));
    keys.push_back(TermKey(k, true));
  }
  for (auto it = json->begin(); it != json->end(); ++it) {
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end()) {
      f.Fail(nullptr, "unknown key \"" + Printable(it.key()) +
                          "\" (azimuth model terms: " + TermKey(0, false) +
                          " ... " + TermKey(kNumAzimuthTerms - 1, true) + ")");
      break;
    }
  }
  for (int k = 0; k < kNumAzimuthTerms && f.ok(); ++k) {
    const double scale = AzimuthTermUnitScale(k);
    double value = kNaN, sigma = kNaN;
    f.OptionalNumberIn(TermKey(k, false).c_str(), -90.0, 90.0, &value);
    f.OptionalNumberIn(TermKey(k, true).c_str(), 0.0, 90.0, &sigma);
    r->azimuth_terms[k] = value / scale;
    r->azimuth_term_sigmas[k] = sigma / scale;
  }
  if (f.ok())
    ReadRouteSpread(path, f.Object("route", false), &f, &r->route_spread);
  parent->Absorb(f);
}

bool ReadRadarResult(const std::string& path, const std::string& pointer,
                     const nlohmann::json& json, bool usable,
                     RadarCalibration* r, std::string* error) {
  JsonFields f(path, pointer, json);
  // "radar_id" since schema 2, "id" before.
  const bool old_id =
      json.is_object() && !json.contains("radar_id") && json.contains("id");
  f.Id(old_id ? "id" : "radar_id", &r->id);
  double correction_deg = kNaN, sigma_deg = kNaN;
  // An explicit null is a radar the estimator gave no correction (calibrate
  // writes it for a radar without measurements); a missing key is an error.
  const bool no_correction = json.is_object() &&
                             json.contains("azimuth_correction_deg") &&
                             json.at("azimuth_correction_deg").is_null();
  if (usable && !no_correction) {
    f.NumberIn("azimuth_correction_deg", -360.0, 360.0, &correction_deg);
  }
  f.OptionalNumberIn("azimuth_correction_sigma_deg", 0.0, 360.0, &sigma_deg);
  long long detections = 0, used = 0, outliers = 0;
  const char* used_key = json.is_object() && json.contains("measurements_used")
                             ? "measurements_used"  // schema 1
                             : "detections_used";
  f.OptionalInteger("detections", &detections);
  f.OptionalInteger(used_key, &used);
  f.OptionalInteger("outliers", &outliers);
  for (const auto& [key, count] :
       {std::pair<const char*, long long>{"detections", detections},
        {used_key, used},
        {"outliers", outliers}}) {
    if (f.ok() && (count < 0 || count > std::numeric_limits<int>::max())) {
      f.Fail(key, "must be a count in [0, 2147483647]");
    }
  }
  if (usable) f.OptionalNumberIn("range_bias_m", -1e5, 1e5, &r->range_bias_m);
  if (usable && f.ok() && f.Has("azimuth_model"))
    ReadAzimuthModel(path, pointer, f.Object("azimuth_model", true), &f, r);
  if (!f.ok()) {
    *error = f.error();
    return false;
  }
  r->azimuth_correction_rad = DegToRad(correction_deg);
  r->azimuth_correction_sigma_rad = DegToRad(sigma_deg);
  r->detections = static_cast<int>(detections);
  r->detections_used = static_cast<int>(used);
  r->outliers = static_cast<int>(outliers);
  return true;
}

}  // namespace

std::string CalibrationsToJson(const Network& network,
                               const std::vector<Calibration>& results) {
  OrderedJson json;
  json["schema_version"] = kSchemaVersion;
  json["network"] = NetworkPositionsToJson(network);
  json["results"] = OrderedJson::array();
  for (const Calibration& c : results)
    json["results"].push_back(CalibrationToJson(c));
  return json.dump(2) + "\n";
}

bool WriteCalibrations(const std::string& path, const Network& network,
                       const std::vector<Calibration>& results,
                       std::string* error) {
  return WriteFileAtomically(path, CalibrationsToJson(network, results), error);
}

namespace {

bool CalibrationsFromJson(const std::string& path, const nlohmann::json& json,
                          std::vector<Calibration>* results,
                          std::string* error) {
  JsonFields root(path, "", json);
  const nlohmann::json* list = root.Array("results", true);
  if (!root.ok()) {
    *error = root.error();
    return false;
  }
  results->clear();
  for (size_t i = 0; i < list->size(); ++i) {
    const std::string pointer = "/results/" + std::to_string(i);
    JsonFields f(path, pointer, (*list)[i]);
    Calibration c;
    std::string status;
    f.String("estimator", &c.estimator);
    f.String("status", &status);
    if (f.ok() && status != "converged" && status != "failed") {
      f.Fail("status", "must be \"converged\" or \"failed\", got \"" +
                           Printable(status) + "\"");
    }
    f.OptionalString("message", &c.message);
    f.OptionalString("azimuth_model", &c.azimuth_model);
    f.OptionalString("height_model", &c.height_model);
    f.OptionalString("nuisance_model", &c.nuisance_model);
    const nlohmann::json* radars = f.Array("radars", true);
    if (!f.ok()) {
      *error = f.error();
      return false;
    }
    c.status = status == "converged" ? CalibrationStatus::kConverged
                                     : CalibrationStatus::kFailed;
    std::set<std::string> ids;
    for (size_t k = 0; k < radars->size(); ++k) {
      RadarCalibration r;
      const std::string radar_pointer =
          pointer + "/radars/" + std::to_string(k);
      if (!ReadRadarResult(path, radar_pointer, (*radars)[k], c.IsUsable(), &r,
                           error)) {
        return false;
      }
      if (!ids.insert(r.id).second) {
        const bool old_id = !(*radars)[k].contains("radar_id");
        *error = JsonError(path, radar_pointer + (old_id ? "/id" : "/radar_id"),
                           "duplicate radar id '" + r.id + "'");
        return false;
      }
      c.radars.push_back(r);
    }
    results->push_back(std::move(c));
  }
  return true;
}

}  // namespace

bool ReadCalibrations(const std::string& path,
                      std::vector<Calibration>* results, std::string* error) {
  nlohmann::json json;
  return ReadJsonFile(path, &json, error) &&
         CalibrationsFromJson(path, json, results, error);
}

bool ParseCalibrations(std::string text, const std::string& name,
                       std::vector<Calibration>* results, std::string* error) {
  nlohmann::json json;
  return ParseJsonText(std::move(text), name, &json, error) &&
         CalibrationsFromJson(name, json, results, error);
}

std::string TruthToJson(const SimulationTruth& truth) {
  OrderedJson json;
  json["schema_version"] = kSchemaVersion;
  json["problem"] = truth.problem;
  json["seed"] = truth.seed;
  json["target_height_m"] = truth.target_height_m;
  json["flight_duration_s"] = truth.flight_duration_s;
  if (std::isfinite(truth.stated_sigma_scale)) {
    json["stated_sigma_scale"] = truth.stated_sigma_scale;
  }
  json["radars"] = OrderedJson::array();
  for (const RadarTruth& r : truth.radars) {
    OrderedJson j;
    j["radar_id"] = r.id;
    j["azimuth_bias_deg"] = RadToDeg(r.azimuth_bias_rad);
    j["expected_correction_deg"] =
        RadToDeg(CorrectionFromBias(r.azimuth_bias_rad));
    j["range_bias_m"] = r.range_bias_m;
    j["time_offset_s"] = r.time_offset_s;
    j["range_sigma_m"] = r.range_sigma_m;
    j["azimuth_sigma_deg"] = RadToDeg(r.azimuth_sigma_rad);
    if (!std::isnan(r.elevation_sigma_rad)) {
      j["elevation_sigma_deg"] = RadToDeg(r.elevation_sigma_rad);
    }
    j["scan_rate_hz"] = r.scan_rate_hz;
    j["scan_phase_s"] = r.scan_phase_s;
    // The model deviations appear only when on, so files of problems without
    // them keep their bytes.
    auto nonzero = [&j](const char* key, double value) {
      if (value != 0.0) j[key] = value;
    };
    nonzero("azimuth_noise_dof", r.azimuth_noise_dof);
    nonzero("range_noise_dof", r.range_noise_dof);
    nonzero("azimuth_harmonic1_cos_deg", RadToDeg(r.azimuth_harmonic1_cos_rad));
    nonzero("azimuth_harmonic1_sin_deg", RadToDeg(r.azimuth_harmonic1_sin_rad));
    nonzero("azimuth_harmonic2_cos_deg", RadToDeg(r.azimuth_harmonic2_cos_rad));
    nonzero("azimuth_harmonic2_sin_deg", RadToDeg(r.azimuth_harmonic2_sin_rad));
    nonzero("azimuth_range_slope_deg_per_km",
            RadToDeg(r.azimuth_range_slope_rad_per_m) * 1000.0);
    if (r.tilt_rad != 0.0) {
      j["tilt_deg"] = RadToDeg(r.tilt_rad);
      j["tilt_direction_deg"] = RadToDeg(r.tilt_direction_rad);
    }
    json["radars"].push_back(j);
  }
  return json.dump(2) + "\n";
}

bool WriteTruth(const std::string& path, const SimulationTruth& truth,
                std::string* error) {
  return WriteFileAtomically(path, TruthToJson(truth), error);
}

bool ReadTruth(const std::string& path, SimulationTruth* truth,
               std::string* error) {
  nlohmann::json json;
  if (!ReadJsonFile(path, &json, error)) return false;
  *truth = SimulationTruth();
  JsonFields f(path, "", json);
  f.OptionalString("problem", &truth->problem);
  long long seed = 0;
  f.OptionalInteger("seed", &seed);
  truth->seed = static_cast<unsigned long long>(seed);
  f.OptionalNumber("target_height_m", &truth->target_height_m);
  f.OptionalNumber("flight_duration_s", &truth->flight_duration_s);
  f.OptionalNumber("stated_sigma_scale", &truth->stated_sigma_scale);
  const nlohmann::json* radars = f.Array("radars", true);
  if (!f.ok()) {
    *error = f.error();
    return false;
  }
  for (size_t i = 0; i < radars->size(); ++i) {
    JsonFields r(path, "/radars/" + std::to_string(i), (*radars)[i]);
    RadarTruth t;
    double bias_deg = 0.0, azimuth_sigma_deg = 0.0, elevation_sigma_deg = kNaN;
    // "radar_id" since schema 2, "id" before.
    const bool old_id = (*radars)[i].is_object() &&
                        !(*radars)[i].contains("radar_id") &&
                        (*radars)[i].contains("id");
    r.Id(old_id ? "id" : "radar_id", &t.id);
    r.Number("azimuth_bias_deg", &bias_deg);
    r.OptionalNumber("range_bias_m", &t.range_bias_m);
    r.OptionalNumber("time_offset_s", &t.time_offset_s);
    r.OptionalNumber("range_sigma_m", &t.range_sigma_m);
    r.OptionalNumber("azimuth_sigma_deg", &azimuth_sigma_deg);
    r.OptionalNumber("elevation_sigma_deg", &elevation_sigma_deg);
    r.OptionalNumber("scan_rate_hz", &t.scan_rate_hz);
    r.OptionalNumber("scan_phase_s", &t.scan_phase_s);
    r.OptionalNumber("azimuth_noise_dof", &t.azimuth_noise_dof);
    r.OptionalNumber("range_noise_dof", &t.range_noise_dof);
    double harmonic_deg[4] = {0.0, 0.0, 0.0, 0.0};
    double slope_deg_per_km = 0.0, tilt_deg = 0.0, tilt_direction_deg = 0.0;
    r.OptionalNumber("azimuth_harmonic1_cos_deg", &harmonic_deg[0]);
    r.OptionalNumber("azimuth_harmonic1_sin_deg", &harmonic_deg[1]);
    r.OptionalNumber("azimuth_harmonic2_cos_deg", &harmonic_deg[2]);
    r.OptionalNumber("azimuth_harmonic2_sin_deg", &harmonic_deg[3]);
    r.OptionalNumber("azimuth_range_slope_deg_per_km", &slope_deg_per_km);
    r.OptionalNumber("tilt_deg", &tilt_deg);
    r.OptionalNumber("tilt_direction_deg", &tilt_direction_deg);
    if (!r.ok()) {
      *error = r.error();
      return false;
    }
    t.azimuth_harmonic1_cos_rad = DegToRad(harmonic_deg[0]);
    t.azimuth_harmonic1_sin_rad = DegToRad(harmonic_deg[1]);
    t.azimuth_harmonic2_cos_rad = DegToRad(harmonic_deg[2]);
    t.azimuth_harmonic2_sin_rad = DegToRad(harmonic_deg[3]);
    t.azimuth_range_slope_rad_per_m = DegToRad(slope_deg_per_km) / 1000.0;
    t.tilt_rad = DegToRad(tilt_deg);
    t.tilt_direction_rad = DegToRad(tilt_direction_deg);
    t.azimuth_bias_rad = DegToRad(bias_deg);
    t.azimuth_sigma_rad = DegToRad(azimuth_sigma_deg);
    t.elevation_sigma_rad = DegToRad(elevation_sigma_deg);
    truth->radars.push_back(t);
  }
  return true;
}

}  // namespace radarcal
