// Problem file parsing with validation of every distribution and fault.
#include "radarcal/sim/problem.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/json.h"
#include "radarcal/io/network_io.h"
#include "radarcal/sim/route.h"

namespace radarcal {

double Distribution::Draw(Rng* rng) const {
  // Every draw consumes exactly two uniforms whatever its kind, so two problems
  // that differ in one distribution still pair run by run on the same seed.
  const double u1 = rng->Uniform(), u2 = rng->Uniform();
  switch (kind) {
    case Kind::kFixed:
      return values[0];
    case Kind::kChoice:
      return values[std::min(static_cast<size_t>(u1 * values.size()),
                             values.size() - 1)];
    case Kind::kUniform:
      return values[0] + (values[1] - values[0]) * u1;
    case Kind::kNormal:  // Box-Muller; 1 - u1 lies in (0, 1]
      return values[0] + values[1] * std::sqrt(-2.0 * std::log(1.0 - u1)) *
                             std::cos(2.0 * 3.14159265358979323846 * u2);
  }
  return values[0];
}

double Distribution::Min() const {
  if (kind == Kind::kNormal) return values[0] - 5.0 * values[1];
  return *std::min_element(values.begin(), values.end());
}

double Distribution::Max() const {
  if (kind == Kind::kNormal) return values[0] + 5.0 * values[1];
  return *std::max_element(values.begin(), values.end());
}

std::string Distribution::Describe() const {
  ClassicOStringStream out;
  auto list = [&](const char* open, const char* close) {
    out << open;
    for (size_t i = 0; i < values.size(); ++i)
      out << (i ? ", " : "") << values[i];
    out << close;
  };
  switch (kind) {
    case Kind::kFixed:
      out << values[0];
      break;
    case Kind::kChoice:
      list("choice{", "}");
      break;
    case Kind::kUniform:
      list("uniform[", "]");
      break;
    case Kind::kNormal:
      list("normal(", ")");
      break;
  }
  return out.str();
}

namespace {

// Parses a distribution at `key` of `f` if present; checks its support lies in
// [min_value, max_value].
void ReadDistribution(const std::string& path, JsonFields* f,
                      const nlohmann::json& parent, const char* key,
                      double min_value, double max_value, Distribution* d) {
  if (!f->ok() || !f->Has(key)) return;
  const nlohmann::json& j = parent.at(key);
  if (j.is_number()) {
    double value = 0.0;
    f->OptionalNumber(key, &value);
    *d = Distribution::Fixed(value);
  } else if (j.is_object()) {
    JsonFields g(path, f->pointer() + "/" + key, j);
    Distribution parsed;
    int kinds = 0;
    if (g.Has("choice")) {
      parsed.kind = Distribution::Kind::kChoice;
      g.OptionalNumberList("choice", &parsed.values);
      ++kinds;
    }
    if (g.Has("uniform")) {
      parsed.kind = Distribution::Kind::kUniform;
      g.OptionalNumberList("uniform", &parsed.values);
      if (g.ok() &&
          (parsed.values.size() != 2 || parsed.values[0] > parsed.values[1])) {
        g.Fail("uniform", "must be [low, high] with low <= high");
      }
      ++kinds;
    }
    if (g.Has("normal")) {
      parsed.kind = Distribution::Kind::kNormal;
      g.OptionalNumberList("normal", &parsed.values);
      if (g.ok() && (parsed.values.size() != 2 || parsed.values[1] < 0.0)) {
        g.Fail("normal", "must be [mean, sigma] with sigma >= 0");
      }
      ++kinds;
    }
    g.OnlyKeys({"choice", "uniform", "normal"});
    if (g.ok() && kinds != 1) {
      g.Fail(nullptr,
             "give exactly one of \"choice\", \"uniform\", \"normal\"");
    }
    if (!g.ok()) return f->Absorb(g);
    *d = parsed;
  } else {
    return f->Fail(
        key, "must be a number or {\"choice\"|\"uniform\"|\"normal\": [...]}");
  }
  if (d->Min() < min_value || d->Max() > max_value) {
    ClassicOStringStream range;
    range << "values must lie in [" << min_value << ", " << max_value
          << "], got " << d->Describe();
    f->Fail(key, range.str());
  }
}

constexpr std::initializer_list<const char*> kSensorKeys = {
    "measures_elevation",
    "range_sigma_m",
    "azimuth_sigma_deg",
    "elevation_sigma_deg",
    "scan_rate_hz",
    "azimuth_bias_deg",
    "time_offset_s",
    "range_bias_m",
    "azimuth_noise_dof",
    "range_noise_dof",
    "azimuth_harmonic1_cos_deg",
    "azimuth_harmonic1_sin_deg",
    "azimuth_harmonic2_cos_deg",
    "azimuth_harmonic2_sin_deg",
    "azimuth_range_slope_deg_per_km",
    "tilt_deg",
    "tilt_direction_deg"};

// A Student-t degrees-of-freedom key: a plain number, 0 (Gaussian) or > 0.
void ReadDof(JsonFields* f, const char* key, double* dof) {
  f->OptionalNumber(key, dof);
  if (f->ok() && *dof < 0.0) {
    f->Fail(key, "must be >= 0 (0: Gaussian noise, > 0: Student-t dof)");
  }
}

void ReadSensor(const std::string& path, JsonFields* f, const nlohmann::json& j,
                SensorModel* s) {
  f->OptionalBool("measures_elevation", &s->measures_elevation);
  ReadDistribution(path, f, j, "range_sigma_m", 0.0, limits::kMaxRangeSigmaM,
                   &s->range_sigma_m);
  ReadDistribution(path, f, j, "azimuth_sigma_deg", 0.0,
                   limits::kMaxAngleSigmaDeg, &s->azimuth_sigma_deg);
  ReadDistribution(path, f, j, "elevation_sigma_deg", 0.0,
                   limits::kMaxAngleSigmaDeg, &s->elevation_sigma_deg);
  ReadDistribution(path, f, j, "scan_rate_hz", 1e-3, 1e3, &s->scan_rate_hz);
  if (f->ok() && s->scan_rate_hz.Min() <= 0.0)
    f->Fail("scan_rate_hz", "must be > 0");
  ReadDistribution(path, f, j, "azimuth_bias_deg", -360.0, 360.0,
                   &s->azimuth_bias_deg);
  ReadDistribution(path, f, j, "time_offset_s", -60.0, 60.0, &s->time_offset_s);
  ReadDistribution(path, f, j, "range_bias_m", -1e3, 1e3, &s->range_bias_m);
  ReadDof(f, "azimuth_noise_dof", &s->azimuth_noise_dof);
  ReadDof(f, "range_noise_dof", &s->range_noise_dof);
  ReadDistribution(path, f, j, "azimuth_harmonic1_cos_deg", -90.0, 90.0,
                   &s->azimuth_harmonic1_cos_deg);
  ReadDistribution(path, f, j, "azimuth_harmonic1_sin_deg", -90.0, 90.0,
                   &s->azimuth_harmonic1_sin_deg);
  ReadDistribution(path, f, j, "azimuth_harmonic2_cos_deg", -90.0, 90.0,
                   &s->azimuth_harmonic2_cos_deg);
  ReadDistribution(path, f, j, "azimuth_harmonic2_sin_deg", -90.0, 90.0,
                   &s->azimuth_harmonic2_sin_deg);
  ReadDistribution(path, f, j, "azimuth_range_slope_deg_per_km", -90.0, 90.0,
                   &s->azimuth_range_slope_deg_per_km);
  ReadDistribution(path, f, j, "tilt_deg", 0.0, 45.0, &s->tilt_deg);
  ReadDistribution(path, f, j, "tilt_direction_deg", -360.0, 360.0,
                   &s->tilt_direction_deg);
}

void ReadFaults(const std::string& path, JsonFields* f, const nlohmann::json& j,
                FaultModel* faults, SensorModel* sensor) {
  f->OnlyKeys({"detection_range_m", "min_radial_speed_mps",
               "detection_probability", "clutter", "time_offset_s",
               "range_bias_m", "stated_sigma_scale"});
  f->OptionalNumberIn("detection_range_m", 0.0, limits::kMaxRangeM,
                      &faults->detection_range_m);
  if (f->ok() && faults->detection_range_m < 0.0) {
    f->Fail("detection_range_m", "must be >= 0 (0: unlimited)");
  }
  f->OptionalNumberIn("min_radial_speed_mps", 0.0, limits::kMaxSpeedMps,
                      &faults->min_radial_speed_mps);
  if (f->ok() && faults->min_radial_speed_mps < 0.0) {
    f->Fail("min_radial_speed_mps", "must be >= 0 (0: off)");
  }
  f->OptionalNumber("detection_probability", &faults->detection_probability);
  if (f->ok() && !(faults->detection_probability > 0.0 &&
                   faults->detection_probability <= 1.0)) {
    f->Fail("detection_probability", "must lie in (0, 1]");
  }
  if (const nlohmann::json* clutter = f->Object("clutter", false)) {
    JsonFields c(path, f->pointer() + "/clutter", *clutter);
    c.OnlyKeys({"rate", "range_m", "azimuth_deg"});
    c.Number("rate", &faults->clutter_rate);
    c.OptionalNumberIn("range_m", 0.0, limits::kMaxRangeM,
                       &faults->clutter_range_m);
    c.OptionalNumber("azimuth_deg", &faults->clutter_azimuth_deg);
    if (c.ok() &&
        !(faults->clutter_rate >= 0.0 && faults->clutter_rate < 1.0)) {
      c.Fail("rate", "must lie in [0, 1)");
    }
    if (c.ok() &&
        (faults->clutter_range_m < 0.0 || faults->clutter_azimuth_deg < 0.0 ||
         faults->clutter_azimuth_deg > 180.0)) {
      c.Fail(nullptr, "range_m must be >= 0 and azimuth_deg in [0, 180]");
    }
    f->Absorb(c);
  }
  ReadDistribution(path, f, j, "time_offset_s", -60.0, 60.0,
                   &sensor->time_offset_s);
  ReadDistribution(path, f, j, "range_bias_m", -1e3, 1e3,
                   &sensor->range_bias_m);
  if (f->ok() && f->Has("stated_sigma_scale")) {
    double scale = 0.0;
    f->OptionalNumber("stated_sigma_scale", &scale);
    if (f->ok() && !(scale > 0.0 && scale <= 100.0)) {
      f->Fail("stated_sigma_scale", "must lie in (0, 100]");
    }
    if (f->ok()) faults->stated_sigma_scale = scale;
  }
}

void ReadRoute(JsonFields* f, Route* route) {
  f->OnlyKeys({"waypoints_enu_m", "speed_mps", "height_m", "heights_m",
               "turn_radius_m", "comment"});
  const nlohmann::json* points = f->Array("waypoints_enu_m", true);
  f->NumberIn("speed_mps", 0.0, limits::kMaxSpeedMps, &route->speed_mps);
  if (f->ok() && f->Has("height_m") && f->Has("heights_m")) {
    return f->Fail("heights_m",
                   "give either height_m (constant) or heights_m (one per "
                   "waypoint), not both");
  }
  if (f->ok() && !f->Has("height_m") && !f->Has("heights_m")) {
    return f->Fail("height_m",
                   "required: give height_m (constant) or heights_m (one per "
                   "waypoint)");
  }
  f->OptionalNumberIn("height_m", -limits::kMaxAbsHeightM,
                      limits::kMaxAbsHeightM, &route->height_m);
  if (f->ok() && f->Has("heights_m")) {
    const nlohmann::json* heights = f->Array("heights_m", false);
    if (f->ok()) f->OptionalNumberList("heights_m", &route->heights_m);
    if (f->ok() && points != nullptr && heights != nullptr &&
        heights->size() != points->size()) {
      return f->Fail(
          "heights_m",
          "needs one height per waypoint: " + std::to_string(heights->size()) +
              " heights for " + std::to_string(points->size()) + " waypoints");
    }
    for (double h : route->heights_m) {
      if (f->ok() && !(std::abs(h) <= limits::kMaxAbsHeightM)) {
        f->Fail("heights_m", "heights must lie in [-20000, 20000]");
      }
    }
  }
  f->OptionalNumberIn("turn_radius_m", 0.0, limits::kMaxHorizontalM,
                      &route->turn_radius_m);
  if (!f->ok()) return;
  if (points->size() < 2)
    return f->Fail("waypoints_enu_m", "needs at least 2 waypoints");
  for (size_t i = 0; i < points->size(); ++i) {
    const nlohmann::json& p = (*points)[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() ||
        !p[1].is_number()) {
      return f->Fail("waypoints_enu_m", "waypoint " + std::to_string(i) +
                                            " must be [east_m, north_m]");
    }
    const Eigen::Vector2d point(p[0].get<double>(), p[1].get<double>());
    if (!(point.lpNorm<Eigen::Infinity>() <= limits::kMaxHorizontalM)) {
      return f->Fail("waypoints_enu_m",
                     "waypoint " + std::to_string(i) +
                         ": east_m and north_m must lie in [-1e+06, 1e+06]");
    }
    route->waypoints_enu_m.push_back(point);
  }
  if (!(route->speed_mps > 0.0)) f->Fail("speed_mps", "must be > 0");
  if (f->ok() && route->turn_radius_m < 0.0)
    f->Fail("turn_radius_m", "must be >= 0");
  // The geometry (coincident waypoints, reversals, arcs that do not fit) is
  // an error of this file, so report it here with a pointer.
  FlightPath path;
  std::string why;
  if (f->ok() && !FlightPath::FromRoute(*route, &path, &why)) {
    if (why.rfind("route: ", 0) == 0) why.erase(0, 7);
    f->Fail("waypoints_enu_m", why);
  }
  if (f->ok() && path.duration_s() > limits::kMaxFlightS) {
    f->Fail(nullptr, "the flight would last " +
                         FixedText(path.duration_s(), 6) +
                         " s; a simulated flight lasts at most 7 days");
  }
  if (f->ok() && !route->heights_m.empty()) {
    route->height_m = path.mean_height_m();
  }
}

// [low, high] at `key` (a two-number list) into `range`, both in [min, max].
void ReadUniformRange(JsonFields* f, const char* key, double min_value,
                      double max_value, UniformRange* range) {
  if (!f->ok() || !f->Has(key)) return;
  std::vector<double> values;
  f->OptionalNumberList(key, &values);
  if (!f->ok()) return;
  if (values.size() != 2 || !(values[0] <= values[1]) ||
      values[0] < min_value || values[1] > max_value) {
    ClassicOStringStream why;
    why << "must be [low, high] with " << min_value
        << " <= low <= high <= " << max_value;
    return f->Fail(key, why.str());
  }
  *range = {values[0], values[1]};
}

// One entry of "scene/targets": a route flown `count` times or random legs.
void ReadSceneTarget(const std::string& path, JsonFields* t,
                     SceneTarget* target) {
  t->OnlyKeys({"label", "route", "start_s", "spacing_s", "count", "random",
               "track_pieces", "comment"});
  t->String("label", &target->label);
  long long count = 1;
  t->OptionalInteger("count", &count);
  if (t->ok() && !(count >= 1 && count <= 200))
    return t->Fail("count", "must lie in [1, 200]");
  target->count = static_cast<int>(count);
  t->OptionalNumberIn("start_s", 0.0, limits::kMaxFlightS, &target->start_s);
  t->OptionalNumberIn("spacing_s", 0.0, limits::kMaxFlightS,
                      &target->spacing_s);
  ReadUniformRange(t, "track_pieces", 1.0, 50.0, &target->track_pieces);
  if (t->ok() && t->Has("route") == t->Has("random"))
    return t->Fail(nullptr, "give exactly one of \"route\" and \"random\"");
  if (const nlohmann::json* route = t->Object("route", false)) {
    JsonFields r(path, t->pointer() + "/route", *route);
    ReadRouteFields(&r, &target->route);
    return t->Absorb(r);
  }
  const nlohmann::json* random = t->Object("random", false);
  if (random == nullptr) return;
  target->random = true;
  JsonFields r(path, t->pointer() + "/random", *random);
  r.OnlyKeys({"area_enu_m", "speed_mps", "height_m", "duration_s"});
  std::vector<double> area;
  r.OptionalNumberList("area_enu_m", &area);
  if (r.ok() &&
      (area.size() != 4 || !(area[0] <= area[2]) || !(area[1] <= area[3]) ||
       std::abs(area[0]) > limits::kMaxHorizontalM ||
       std::abs(area[1]) > limits::kMaxHorizontalM ||
       std::abs(area[2]) > limits::kMaxHorizontalM ||
       std::abs(area[3]) > limits::kMaxHorizontalM)) {
    r.Fail("area_enu_m", "must be [east_min, north_min, east_max, north_max]");
  }
  if (r.ok()) {
    target->area_min = {area[0], area[1]};
    target->area_max = {area[2], area[3]};
  }
  ReadUniformRange(&r, "speed_mps", 0.1, limits::kMaxSpeedMps,
                   &target->speed_mps);
  ReadUniformRange(&r, "height_m", -limits::kMaxAbsHeightM,
                   limits::kMaxAbsHeightM, &target->height_m);
  ReadUniformRange(&r, "duration_s", 1.0, limits::kMaxFlightS,
                   &target->duration_s);
  t->Absorb(r);
}

// The optional "scene" object (sim/scene.h).
bool ReadScene(const std::string& path, const nlohmann::json& json,
               Scene* scene, std::string* error) {
  JsonFields f(path, "/scene", json);
  f.OnlyKeys({"friend_track_pieces", "targets", "false_tracks", "comment"});
  scene->enabled = true;
  ReadUniformRange(&f, "friend_track_pieces", 1.0, 50.0,
                   &scene->friend_track_pieces);
  const nlohmann::json* targets = f.Array("targets", false);
  for (size_t i = 0; f.ok() && targets != nullptr && i < targets->size(); ++i) {
    JsonFields t(path, "/scene/targets/" + std::to_string(i), (*targets)[i]);
    SceneTarget target;
    if (!(*targets)[i].is_object()) {
      t.Fail(nullptr, "must be an object");
    } else {
      ReadSceneTarget(path, &t, &target);
    }
    f.Absorb(t);
    scene->targets.push_back(target);
  }
  if (const nlohmann::json* false_tracks = f.Object("false_tracks", false)) {
    JsonFields g(path, "/scene/false_tracks", *false_tracks);
    FalseTrackModel& m = scene->false_tracks;
    g.OnlyKeys({"rate_per_min", "duration_s", "speed_mps", "range_m"});
    g.NumberIn("rate_per_min", 0.0, 100.0, &m.rate_per_min);
    ReadUniformRange(&g, "duration_s", 1.0, 3600.0, &m.duration_s);
    ReadUniformRange(&g, "speed_mps", 0.0, limits::kMaxSpeedMps, &m.speed_mps);
    ReadUniformRange(&g, "range_m", 1.0, limits::kMaxRangeM, &m.range_m);
    f.Absorb(g);
  }
  if (!f.ok()) *error = f.error();
  return f.ok();
}

}  // namespace

void ReadRouteFields(JsonFields* f, Route* route) { ReadRoute(f, route); }

namespace {

// The optional "drone_log" object (sim/telemetry_sim.h).
bool ReadDroneLogModel(const std::string& path, const nlohmann::json& json,
                       TelemetrySimOptions* log, std::string* error) {
  JsonFields f(path, "/drone_log", json);
  f.OnlyKeys({"sigma_h_m", "sigma_v_m", "rate_hz", "clock_offset_s",
              "sigmas_in_log", "comment"});
  f.OptionalNumberIn("sigma_h_m", 0.0, 1000.0, &log->sigma_h_m);
  log->sigma_v_m = log->sigma_h_m;
  f.OptionalNumberIn("sigma_v_m", 0.0, 1000.0, &log->sigma_v_m);
  f.OptionalNumberIn("rate_hz", 0.01, 1000.0, &log->rate_hz);
  f.OptionalNumberIn("clock_offset_s", -3600.0, 3600.0, &log->clock_offset_s);
  f.OptionalBool("sigmas_in_log", &log->write_sigmas);
  if (!f.ok()) *error = f.error();
  return f.ok();
}

}  // namespace

namespace {

// A "sensor" object at `pointer`: its keys over the model `s` holds.
bool ReadSensorObject(const std::string& path, const std::string& pointer,
                      const nlohmann::json& json, SensorModel* s,
                      std::string* error) {
  JsonFields f(path, pointer, json);
  f.OnlyKeys(kSensorKeys);
  ReadSensor(path, &f, json, s);
  if (!f.ok()) *error = f.error();
  return f.ok();
}

// The optional geodetic origin.
bool ReadProblemOrigin(const std::string& path, const nlohmann::json& origin,
                       Problem* problem, std::string* error) {
  JsonFields o(path, "/origin", origin);
  GeodeticPoint point;
  o.OnlyKeys({"lat_deg", "lon_deg", "height_m"});
  ReadGeodeticFields(&o, &point);
  if (!o.ok()) {
    *error = o.error();
    return false;
  }
  problem->origin = point;
  return true;
}

// The sensor model shared by all radars (with the faults that change it) and
// the route.
bool ReadModelAndRoute(const std::string& path, const nlohmann::json* sensor,
                       const nlohmann::json* faults,
                       const nlohmann::json& route, SensorModel* base,
                       Problem* problem, std::string* error) {
  if (sensor != nullptr) {
    if (!ReadSensorObject(path, "/sensor", *sensor, base, error)) return false;
  }
  if (faults != nullptr) {
    JsonFields g(path, "/faults", *faults);
    ReadFaults(path, &g, *faults, &problem->faults, base);
    if (!g.ok()) {
      *error = g.error();
      return false;
    }
  }
  JsonFields r(path, "/route", route);
  ReadRoute(&r, &problem->route);
  if (!r.ok()) {
    *error = r.error();
    return false;
  }
  return true;
}

// Radar i: its position and its overrides of the base sensor model.
bool ReadProblemRadar(const std::string& path, size_t i,
                      const nlohmann::json& json, const SensorModel& base,
                      std::set<std::string>* ids, ProblemRadar* radar,
                      std::string* error) {
  const std::string pointer = "/radars/" + std::to_string(i);
  JsonFields r(path, pointer, json);
  radar->sensor = base;
  r.OnlyKeys(
      {"id", "east_m", "north_m", "up_m", "ground_up_m", "sensor", "comment"});
  r.Id("id", &radar->id);
  r.NumberIn("east_m", -limits::kMaxHorizontalM, limits::kMaxHorizontalM,
             &radar->position_enu_m.x());
  r.NumberIn("north_m", -limits::kMaxHorizontalM, limits::kMaxHorizontalM,
             &radar->position_enu_m.y());
  r.NumberIn("up_m", -limits::kMaxAbsHeightM, limits::kMaxAbsHeightM,
             &radar->position_enu_m.z());
  r.OptionalNumberIn("ground_up_m", -limits::kMaxAbsHeightM,
                     radar->position_enu_m.z(), &radar->ground_up_m);
  if (r.ok() && !ids->insert(radar->id).second) {
    r.Fail("id", "duplicate radar id '" + radar->id + "'");
  }
  if (const nlohmann::json* overrides = r.Object("sensor", false)) {
    if (!ReadSensorObject(path, pointer + "/sensor", *overrides, &radar->sensor,
                          error)) {
      return false;
    }
  }
  if (!r.ok()) {
    *error = r.error();
    return false;
  }
  return true;
}

// The scans a run draws, bounded before any is drawn.
bool CheckScanCount(const std::string& path, const Problem& problem,
                    std::string* error) {
  FlightPath flight_path;
  std::string why;
  FlightPath::FromRoute(problem.route, &flight_path, &why);
  double scans = 0.0;
  for (const ProblemRadar& radar : problem.radars) {
    scans += flight_path.duration_s() * radar.sensor.scan_rate_hz.Max();
  }
  if (scans > limits::kMaxSimulatedScans) {
    *error = JsonError(path, "/radars",
                       "a run would draw " + std::to_string(scans) +
                           " scans; at most 5e7 (shorten the route or lower "
                           "the scan rates)");
    return false;
  }
  return true;
}

bool ProblemFromJson(const std::string& path, const nlohmann::json& json,
                     Problem* problem, std::string* error) {
  *problem = Problem();
  JsonFields f(path, "", json);
  f.OnlyKeys({"name", "description", "origin", "radars", "sensor", "route",
              "faults", "scene", "drone_log", "comment"});
  f.String("name", &problem->name);
  f.OptionalString("description", &problem->description);
  const nlohmann::json* radars = f.Array("radars", true);
  const nlohmann::json* sensor = f.Object("sensor", false);
  const nlohmann::json* route = f.Object("route", true);
  const nlohmann::json* faults = f.Object("faults", false);
  if (const nlohmann::json* scene = f.Object("scene", false)) {
    if (!ReadScene(path, *scene, &problem->scene, error)) return false;
  }
  if (const nlohmann::json* origin = f.Object("origin", false)) {
    if (!ReadProblemOrigin(path, *origin, problem, error)) return false;
  }
  if (const nlohmann::json* drone_log = f.Object("drone_log", false)) {
    problem->drone_log.emplace();
    if (!ReadDroneLogModel(path, *drone_log, &*problem->drone_log, error))
      return false;
  }
  if (!f.ok()) {
    *error = f.error();
    return false;
  }
  SensorModel base;
  if (!ReadModelAndRoute(path, sensor, faults, *route, &base, problem, error))
    return false;
  if (radars->size() < (problem->drone_log ? 1u : 2u)) {
    *error = JsonError(path, "/radars",
                       "a network needs at least 2 radars (1 with a "
                       "\"drone_log\")");
    return false;
  }
  std::set<std::string> ids;
  for (size_t i = 0; i < radars->size(); ++i) {
    ProblemRadar radar;
    if (!ReadProblemRadar(path, i, (*radars)[i], base, &ids, &radar, error))
      return false;
    problem->radars.push_back(radar);
  }
  return CheckScanCount(path, *problem, error);
}

}  // namespace

bool ReadProblem(const std::string& path, Problem* problem,
                 std::string* error) {
  nlohmann::json json;
  return ReadJsonFile(path, &json, error) &&
         ProblemFromJson(path, json, problem, error);
}

bool ParseProblem(std::string text, const std::string& name, Problem* problem,
                  std::string* error) {
  nlohmann::json json;
  return ParseJsonText(std::move(text), name, &json, error) &&
         ProblemFromJson(name, json, problem, error);
}

}  // namespace radarcal
