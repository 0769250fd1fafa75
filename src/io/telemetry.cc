// The drone log reader and writer (io/telemetry.h).
#include "radarcal/io/telemetry.h"

#include <cmath>
#include <memory>
#include <sstream>

#include "radarcal/core/geodesy.h"
#include "radarcal/core/limits.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/utc_time.h"

namespace radarcal {
namespace {

const char* const kFields[] = {
    "time_s",        "time_utc",           "lat_deg",
    "lon_deg",       "height_ellipsoid_m", "height_above_origin_m",
    "sigma_h_m",     "sigma_v_m",          "sigma_east_m",
    "sigma_north_m", "sigma_up_m"};

// Column indices of one file.
struct Layout {
  int time_s = -1, time_utc = -1, lat = -1, lon = -1;
  int height_ellipsoid = -1, height_above_origin = -1;
  int sigma[5] = {-1, -1, -1, -1, -1};  // h, v, east, north, up
};

bool FindColumns(const std::string& path, const CsvReader& reader,
                 const TelemetryColumns& c, Layout* l, std::string* error) {
  auto col = [&](const char* field) { return reader.Column(c.Column(field)); };
  l->time_s = col("time_s");
  l->time_utc = col("time_utc");
  l->lat = col("lat_deg");
  l->lon = col("lon_deg");
  l->height_ellipsoid = col("height_ellipsoid_m");
  l->height_above_origin = col("height_above_origin_m");
  const char* sigmas[] = {"sigma_h_m", "sigma_v_m", "sigma_east_m",
                          "sigma_north_m", "sigma_up_m"};
  for (int i = 0; i < 5; ++i) l->sigma[i] = col(sigmas[i]);
  std::string missing;
  if ((l->time_s < 0) == (l->time_utc < 0))
    missing =
        "exactly one of " + c.Column("time_s") + " and " + c.Column("time_utc");
  else if (l->lat < 0 || l->lon < 0)
    missing = c.Column("lat_deg") + " and " + c.Column("lon_deg");
  else if ((l->height_ellipsoid < 0) == (l->height_above_origin < 0))
    missing = "exactly one of " + c.Column("height_ellipsoid_m") + " and " +
              c.Column("height_above_origin_m") + " (name the height)";
  else if (l->time_utc >= 0 && !c.has_time_zero)
    missing = "a time_s column (a time_utc column needs the UTC of time 0)";
  if (missing.empty()) return true;
  *error = InputError(path, 1, "the header needs " + missing);
  return false;
}

// One row into `fix`; false with the reason.
bool ParseRow(const std::vector<std::string_view>& f, const Layout& l,
              const TelemetryColumns& c, const LocalFrame& frame,
              const GeodeticPoint& origin, TelemetryFix* fix,
              std::string* why) {
  auto number = [&](int column, const char* name, double* value) {
    if (ParseFiniteDouble(f[column], value)) return true;
    *why = std::string(name) + " '" + Printable(std::string(f[column])) +
           "' is not a finite number";
    return false;
  };
  double lat = 0, lon = 0, h = 0;
  if (l.time_s >= 0) {
    if (!number(l.time_s, "time_s", &fix->time_s)) return false;
  } else {
    std::int64_t ns = 0;
    if (!ParseUtc(std::string(f[l.time_utc]), &ns)) {
      *why = "time_utc '" + Printable(std::string(f[l.time_utc])) +
             "' is not YYYY-MM-DDTHH:MM:SS[.f]Z";
      return false;
    }
    fix->time_s = 1e-9 * static_cast<double>(ns - c.time_zero_unix_ns);
  }
  const bool ellipsoid = l.height_ellipsoid >= 0;
  if (!number(l.lat, "lat_deg", &lat) || !number(l.lon, "lon_deg", &lon) ||
      !number(ellipsoid ? l.height_ellipsoid : l.height_above_origin, "height",
              &h)) {
    return false;
  }
  if (std::abs(fix->time_s) > limits::kMaxAbsTimeS || std::abs(lat) > 90.0 ||
      std::abs(lon) > 180.0 || std::abs(h) > limits::kMaxAbsHeightM) {
    *why =
        "time, lat_deg (|.| <= 90), lon_deg (|.| <= 180) or height out of "
        "range";
    return false;
  }
  fix->position_enu_m =
      frame.ToEnu({lat, lon, ellipsoid ? h : origin.height_m});
  if (!ellipsoid) fix->position_enu_m.z() = h;
  // As route.csv's waypoints: within the limits of a position (core/limits.h);
  // a fix on the far side of the Earth has an ENU up of thousands of km.
  if (!(fix->position_enu_m.head<2>().lpNorm<Eigen::Infinity>() <=
        limits::kMaxHorizontalM) ||
      !(std::abs(fix->position_enu_m.z()) <= limits::kMaxAbsHeightM)) {
    *why =
        "fix too far from the network origin (ENU beyond 1,000 km, or up "
        "beyond 20 km)";
    return false;
  }
  double s[5] = {kNaN, kNaN, kNaN, kNaN, kNaN};
  for (int i = 0; i < 5; ++i) {
    if (l.sigma[i] < 0 || f[l.sigma[i]].empty()) continue;
    if (!number(l.sigma[i], "sigma", &s[i])) return false;
    if (!(s[i] > 0.0 && s[i] < 1e4)) {
      *why = "a sigma must lie in (0, 10000) m";
      return false;
    }
  }
  fix->sigma_enu_m = Eigen::Vector3d(std::isnan(s[2]) ? s[0] : s[2],
                                     std::isnan(s[3]) ? s[0] : s[3],
                                     std::isnan(s[4]) ? s[1] : s[4]);
  return true;
}

}  // namespace

std::string TelemetryColumns::Column(const std::string& field) const {
  const auto it = names.find(field);
  return it == names.end() ? field : it->second;
}

bool TelemetryColumns::Parse(const std::string& mapping, std::string* why) {
  std::stringstream in(mapping);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t equals = item.find('=');
    const std::string field = item.substr(0, equals);
    bool known = false;
    for (const char* f : kFields) known = known || field == f;
    if (equals == std::string::npos || !known || equals + 1 == item.size()) {
      *why = "'" + Printable(item) +
             "' is not field=column with a field of time_s, time_utc, "
             "lat_deg, lon_deg, height_ellipsoid_m, height_above_origin_m, "
             "sigma_h_m, sigma_v_m, sigma_east_m, sigma_north_m, sigma_up_m";
      return false;
    }
    names[field] = item.substr(equals + 1);
  }
  return true;
}

namespace {

// The fixes of an opened log `path`.
bool ReadFixes(const std::string& path, const TelemetryColumns& columns,
               const Network& network, CsvReader* reader,
               DroneTelemetry* telemetry, std::string* error) {
  Layout layout;
  if (!FindColumns(path, *reader, columns, &layout, error)) return false;
  const LocalFrame frame(*network.origin);
  std::vector<std::string_view> fields;
  int line = 0;
  while (reader->Next(&fields, &line, error)) {
    TelemetryFix fix;
    fix.line = line;
    std::string why;
    if (!ParseRow(fields, layout, columns, frame, *network.origin, &fix,
                  &why)) {
      *error = InputError(path, line, why);
      return false;
    }
    if (!telemetry->fixes.empty() &&
        !(fix.time_s > telemetry->fixes.back().time_s)) {
      *error = InputError(path, line, "time does not increase");
      return false;
    }
    telemetry->fixes.push_back(fix);
  }
  if (!error->empty()) return false;
  if (telemetry->fixes.size() < 2) {
    *error = InputError(path, line, "a drone log needs at least 2 fixes");
    return false;
  }
  return true;
}

bool HasOrigin(const std::string& path, const Network& network,
               std::string* error) {
  if (network.origin) return true;
  *error = path + ": a drone log needs the network's origin (network.json)";
  return false;
}

}  // namespace

bool ReadDroneLog(const std::string& path, const TelemetryColumns& columns,
                  const Network& network, DroneTelemetry* telemetry,
                  std::string* error) {
  *telemetry = DroneTelemetry();
  CsvReader reader;
  return HasOrigin(path, network, error) && reader.Open(path, error) &&
         ReadFixes(path, columns, network, &reader, telemetry, error);
}

bool ParseDroneLog(std::string_view text, const std::string& name,
                   const TelemetryColumns& columns, const Network& network,
                   DroneTelemetry* telemetry, std::string* error) {
  *telemetry = DroneTelemetry();
  CsvReader reader;
  return HasOrigin(name, network, error) &&
         reader.OpenText(text, name, error) &&
         ReadFixes(name, columns, network, &reader, telemetry, error);
}

std::string DroneLogToCsv(const DroneTelemetry& telemetry,
                          const GeodeticPoint& origin) {
  const bool sigmas =
      !telemetry.empty() && std::isfinite(telemetry.fixes[0].sigma_enu_m.x());
  std::vector<std::string> header = {"time_s", "lat_deg", "lon_deg",
                                     "height_ellipsoid_m"};
  if (sigmas)
    header.insert(header.end(),
                  {"sigma_east_m", "sigma_north_m", "sigma_up_m"});
  std::string csv = CsvHeader(header);
  const LocalFrame frame(origin);
  CsvLine line;
  for (const TelemetryFix& fix : telemetry.fixes) {
    const GeodeticPoint p = frame.ToGeodetic(fix.position_enu_m);
    line.Fixed(fix.time_s, 6)
        .Fixed(p.lat_deg, 9)
        .Fixed(p.lon_deg, 9)
        .Fixed(p.height_m, 4);
    if (sigmas) {
      for (int i = 0; i < 3; ++i) line.Fixed(fix.sigma_enu_m[i], 4);
    }
    line.AppendTo(&csv);
  }
  return csv;
}

}  // namespace radarcal
