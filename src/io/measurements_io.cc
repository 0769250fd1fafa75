// measurements.csv reading (validated row by row, then time-sorted) and
// writing.
#include "radarcal/io/measurements_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "radarcal/core/angles.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/network_io.h"

namespace radarcal {
namespace {

constexpr const char* kRequiredColumns[] = {"time_s", "radar_id", "range_m",
                                            "azimuth_deg"};

struct Columns {
  int time = -1, radar = -1, range = -1, azimuth = -1, elevation = -1,
      track = -1;
};

bool FindColumns(const std::string& path, const CsvTable& table, Columns* c,
                 std::string* error) {
  for (const char* name : kRequiredColumns) {
    if (table.Column(name) < 0) {
      *error = InputError(
          path, table.header_line,
          std::string("missing required column '") + name +
              "' (required: time_s, radar_id, range_m, azimuth_deg)");
      return false;
    }
  }
  c->time = table.Column("time_s");
  c->radar = table.Column("radar_id");
  c->range = table.Column("range_m");
  c->azimuth = table.Column("azimuth_deg");
  c->elevation = table.Column("elevation_deg");
  c->track = table.Column("track_id");
  return true;
}

bool ParseRow(const std::string& path, const CsvRow& row, const Columns& c,
              const Network& network, Measurement* m, std::string* error) {
  auto number = [&](int column, const char* name, double* value) {
    if (ParseFiniteDouble(row.fields[column], value)) return true;
    *error = InputError(path, row.line,
                        std::string(name) + " '" + row.fields[column] +
                            "' is not a finite number");
    return false;
  };
  double azimuth_deg = 0.0;
  if (!number(c.time, "time_s", &m->time_s) ||
      !number(c.range, "range_m", &m->range_m) ||
      !number(c.azimuth, "azimuth_deg", &azimuth_deg)) {
    return false;
  }
  const std::string& id = row.fields[c.radar];
  m->radar = network.FindRadar(id);
  if (m->radar < 0) {
    *error = InputError(path, row.line,
                        "unknown radar id '" + id + "' (not in the network)");
    return false;
  }
  if (m->range_m <= 0.0) {
    *error = InputError(path, row.line,
                        "range_m must be > 0, got " + row.fields[c.range]);
    return false;
  }
  if (std::abs(azimuth_deg) > 360.0) {
    *error = InputError(
        path, row.line,
        "azimuth_deg must lie in [-360, 360], got " + row.fields[c.azimuth]);
    return false;
  }
  m->azimuth_rad = DegToRad(azimuth_deg);
  if (c.elevation >= 0 && !row.fields[c.elevation].empty()) {
    double elevation_deg = 0.0;
    if (!number(c.elevation, "elevation_deg", &elevation_deg)) return false;
    if (std::abs(elevation_deg) > 90.0) {
      *error = InputError(path, row.line,
                          "elevation_deg must lie in [-90, 90], got " +
                              row.fields[c.elevation]);
      return false;
    }
    m->elevation_rad = DegToRad(elevation_deg);
  }
  if (c.track >= 0) m->track_id = row.fields[c.track];
  m->line = row.line;
  return true;
}

}  // namespace

bool ReadMeasurements(const std::string& path, const Network& network,
                      std::vector<Measurement>* measurements,
                      std::string* error, int min_radars) {
  CsvTable table;
  if (!ReadCsv(path, &table, error)) return false;
  Columns columns;
  if (!FindColumns(path, table, &columns, error)) return false;
  if (table.rows.empty()) {
    *error = InputError(path, 0, "no measurement rows after the header");
    return false;
  }
  measurements->clear();
  measurements->reserve(table.rows.size());
  std::set<int> radars;
  for (const CsvRow& row : table.rows) {
    Measurement m;
    if (!ParseRow(path, row, columns, network, &m, error)) return false;
    radars.insert(m.radar);
    measurements->push_back(std::move(m));
  }
  if (static_cast<int>(radars.size()) < min_radars) {
    *error = InputError(
        path, 0,
        "the measurements name only " + std::to_string(radars.size()) +
            " radar ('" + network.radars[*radars.begin()].id +
            "'); calibration needs at least 2 radars seeing the drone");
    return false;
  }
  std::stable_sort(measurements->begin(), measurements->end(),
                   [](const Measurement& a, const Measurement& b) {
                     return a.time_s < b.time_s;
                   });
  return true;
}

bool ReadFlightLog(const std::string& network_path,
                   const std::string& measurements_path, FlightLog* log,
                   std::string* error) {
  *log = FlightLog();
  return ReadNetwork(network_path, &log->network, error) &&
         ReadMeasurements(measurements_path, log->network, &log->measurements,
                          error);
}

std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  std::string text = buffer;
  // "-0.000" reads as a sign error; print it as zero.
  if (text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos) {
    text.erase(0, 1);
  }
  return text;
}

std::string FormatAzimuthDeg(double azimuth_rad) {
  std::string text = FormatFixed(RadToDeg(WrapToTwoPi(azimuth_rad)), 9);
  if (text == "360.000000000") text = "0.000000000";
  return text;
}

std::string MeasurementsToCsv(const FlightLog& log) {
  const bool elevation = log.HasElevation();
  const bool track =
      std::any_of(log.measurements.begin(), log.measurements.end(),
                  [](const Measurement& m) { return !m.track_id.empty(); });
  std::string csv = "time_s,radar_id,range_m,azimuth_deg";
  if (elevation) csv += ",elevation_deg";
  if (track) csv += ",track_id";
  csv += "\n";
  for (const Measurement& m : log.measurements) {
    csv += FormatFixed(m.time_s, 6) + "," + log.network.radars[m.radar].id +
           "," + FormatFixed(m.range_m, 6) + "," +
           FormatAzimuthDeg(m.azimuth_rad);
    if (elevation) {
      csv += ",";
      if (m.HasElevation()) csv += FormatFixed(RadToDeg(m.elevation_rad), 9);
    }
    if (track) csv += "," + m.track_id;
    csv += "\n";
  }
  return csv;
}

bool WriteMeasurements(const std::string& path, const FlightLog& log,
                       std::string* error) {
  return WriteFileAtomically(path, MeasurementsToCsv(log), error);
}

std::string CorrectedMeasurementsCsv(
    const CsvTable& table, const Network& network,
    const std::vector<double>& correction_rad) {
  const int radar_column = table.Column("radar_id");
  const int azimuth_column = table.Column("azimuth_deg");
  auto join = [](const std::vector<std::string>& fields) {
    std::string line;
    for (size_t i = 0; i < fields.size(); ++i)
      line += (i ? "," : "") + fields[i];
    return line + "\n";
  };
  std::string csv = join(table.header);
  for (const CsvRow& row : table.rows) {
    std::vector<std::string> fields = row.fields;
    const int radar = network.FindRadar(fields[radar_column]);
    double azimuth_deg = 0.0;
    ParseFiniteDouble(fields[azimuth_column], &azimuth_deg);
    // Eq. (24): corrected azimuth = measured + correction.
    const double corrected_rad = DegToRad(azimuth_deg) + correction_rad[radar];
    fields[azimuth_column] = FormatAzimuthDeg(corrected_rad);
    csv += join(fields);
  }
  return csv;
}

}  // namespace radarcal
