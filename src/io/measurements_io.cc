// measurements.csv reading (validated row by row, then time-sorted) and
// writing.
#include "radarcal/io/measurements_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/network_io.h"

namespace radarcal {
namespace {

constexpr const char* kRequiredColumns[] = {"time_s", "radar_id", "range_m",
                                            "azimuth_deg"};

struct Columns {
  int time = -1, radar = -1, range = -1, azimuth = -1, elevation = -1,
      track = -1;
};

bool FindColumns(const std::string& path, const CsvReader& reader, Columns* c,
                 std::string* error) {
  for (const char* name : kRequiredColumns) {
    if (reader.Column(name) < 0) {
      *error = InputError(
          path, reader.header_line(),
          std::string("missing required column '") + name +
              "' (required: time_s, radar_id, range_m, azimuth_deg)");
      return false;
    }
  }
  c->time = reader.Column("time_s");
  c->radar = reader.Column("radar_id");
  c->range = reader.Column("range_m");
  c->azimuth = reader.Column("azimuth_deg");
  c->elevation = reader.Column("elevation_deg");
  c->track = reader.Column("track_id");
  return true;
}

// The field as a message quotes it.
std::string Quoted(std::string_view field) {
  return "'" + Printable(std::string(field), 32) + "'";
}

bool ParseRow(const std::string& path, int line,
              const std::vector<std::string_view>& fields, const Columns& c,
              const Network& network, Measurement* m, std::string* error) {
  auto fail = [&](const std::string& reason) {
    *error = InputError(path, line, reason);
    return false;
  };
  // A finite number within [low, high] (core/limits.h).
  auto number = [&](int column, const char* name, double low, double high,
                    double* value) {
    if (!ParseFiniteDouble(fields[column], value)) {
      return fail(std::string(name) + " " + Quoted(fields[column]) +
                  " is not a finite number");
    }
    if (*value < low || *value > high) {
      ClassicOStringStream range;
      range << name << " must lie in [" << low << ", " << high << "], got "
            << Printable(std::string(fields[column]), 32);
      return fail(range.str());
    }
    return true;
  };
  double azimuth_deg = 0.0;
  if (!number(c.time, "time_s", -limits::kMaxAbsTimeS, limits::kMaxAbsTimeS,
              &m->time_s) ||
      !number(c.range, "range_m", -limits::kMaxRangeM, limits::kMaxRangeM,
              &m->range_m) ||
      !number(c.azimuth, "azimuth_deg", -360.0, 360.0, &azimuth_deg)) {
    return false;
  }
  const std::string_view id = fields[c.radar];
  m->radar = network.FindRadar(std::string(id));
  if (m->radar < 0) {
    return fail("unknown radar id " + Quoted(id) + " (not in the network)");
  }
  if (m->range_m <= 0.0) {
    return fail("range_m must be > 0, got " +
                Printable(std::string(fields[c.range]), 32));
  }
  m->azimuth_rad = DegToRad(azimuth_deg);
  if (c.elevation >= 0 && !fields[c.elevation].empty()) {
    double elevation_deg = 0.0;
    if (!number(c.elevation, "elevation_deg", -90.0, 90.0, &elevation_deg))
      return false;
    m->elevation_rad = DegToRad(elevation_deg);
  }
  if (c.track >= 0) m->track_id = std::string(fields[c.track]);
  m->line = line;
  return true;
}

// Sorts by time, rows of equal time in file order, without a second copy of
// the rows: the permutation is found on (time, row) keys and applied in place.
void SortByTime(std::vector<Measurement>* rows) {
  const auto by_time = [](const Measurement& a, const Measurement& b) {
    return a.time_s < b.time_s;
  };
  if (std::is_sorted(rows->begin(), rows->end(), by_time)) return;
  std::vector<std::pair<double, size_t>> keys(rows->size());
  for (size_t i = 0; i < rows->size(); ++i) keys[i] = {(*rows)[i].time_s, i};
  std::sort(keys.begin(), keys.end());
  // Row keys[i].second goes to position i: follow each cycle once.
  std::vector<bool> placed(rows->size(), false);
  for (size_t start = 0; start < rows->size(); ++start) {
    if (placed[start]) continue;
    Measurement held = std::move((*rows)[start]);
    size_t to = start;
    while (true) {
      placed[to] = true;
      const size_t from = keys[to].second;
      if (from == start) break;
      (*rows)[to] = std::move((*rows)[from]);
      to = from;
    }
    (*rows)[to] = std::move(held);
  }
}

// The rows of an opened reader, validated and sorted (ReadMeasurements).
bool ReadMeasurementRows(const std::string& path, CsvReader* reader,
                         const Network& network,
                         std::vector<Measurement>* measurements,
                         std::string* error, int min_radars) {
  Columns columns;
  if (!FindColumns(path, *reader, &columns, error)) return false;
  measurements->clear();
  std::vector<int> rows_per_radar(network.radars.size(), 0);
  std::vector<std::string_view> fields;
  int line = 0;
  // The earliest and latest stamps with their lines, for the span limit.
  double first_s = 0.0, last_s = 0.0;
  int first_line = 0, last_line = 0;
  while (reader->Next(&fields, &line, error)) {
    Measurement m;
    if (!ParseRow(path, line, fields, columns, network, &m, error))
      return false;
    if (measurements->empty() || m.time_s < first_s) {
      first_s = m.time_s;
      first_line = line;
    }
    if (measurements->empty() || m.time_s > last_s) {
      last_s = m.time_s;
      last_line = line;
    }
    if (last_s - first_s > limits::kMaxLogSpanS) {
      const bool later = line == last_line;
      ClassicOStringStream reason;
      reason.precision(12);
      reason << "time_s " << m.time_s << " is " << (last_s - first_s)
             << " s from time_s " << (later ? first_s : last_s) << " (line "
             << (later ? first_line : last_line)
             << "); one log may span at most 366 days: check that all rows use "
                "the same time origin (UNIX seconds or seconds since the "
                "start, not both), or split the log";
      *error = InputError(path, line, reason.str());
      return false;
    }
    ++rows_per_radar[m.radar];
    m.row = static_cast<int>(measurements->size());
    measurements->push_back(std::move(m));
  }
  if (!error->empty()) return false;
  if (measurements->empty()) {
    *error = InputError(path, 0, "no measurement rows after the header");
    return false;
  }
  const int radars = static_cast<int>(
      std::count_if(rows_per_radar.begin(), rows_per_radar.end(),
                    [](int count) { return count > 0; }));
  if (radars < min_radars) {
    *error = InputError(
        path, 0,
        "the measurements name only " + std::to_string(radars) + " radar ('" +
            network.radars[measurements->front().radar].id +
            "'); calibration needs at least 2 radars seeing the drone, or one "
            "and the drone's own log (--drone_log)");
    return false;
  }
  measurements->shrink_to_fit();
  SortByTime(measurements);
  return true;
}

}  // namespace

bool ReadMeasurements(const std::string& path, const Network& network,
                      std::vector<Measurement>* measurements,
                      std::string* error, int min_radars) {
  CsvReader reader;
  return reader.Open(path, error) &&
         ReadMeasurementRows(path, &reader, network, measurements, error,
                             min_radars);
}

bool ParseMeasurements(std::string_view text, const std::string& name,
                       const Network& network,
                       std::vector<Measurement>* measurements,
                       std::string* error, int min_radars) {
  CsvReader reader;
  return reader.OpenText(text, name, error) &&
         ReadMeasurementRows(name, &reader, network, measurements, error,
                             min_radars);
}

bool ReadFlightLog(const std::string& network_path,
                   const std::string& measurements_path, FlightLog* log,
                   std::string* error, int min_radars) {
  *log = FlightLog();
  return ReadNetwork(network_path, &log->network, error) &&
         ReadMeasurements(measurements_path, log->network, &log->measurements,
                          error, min_radars);
}

std::string FormatAzimuthDeg(double azimuth_rad) {
  std::string text = FormatFixed(RadToDeg(WrapToTwoPi(azimuth_rad)), 9);
  if (text == "360.000000000") text = "0.000000000";
  return text;
}

void AppendMeasurementColumns(double time_s, const std::string& radar_id,
                              double range_m, double azimuth_rad,
                              double elevation_rad, bool elevation_column,
                              CsvLine* line) {
  line->Fixed(time_s, 6)
      .Text(radar_id)
      .Fixed(range_m, 6)
      .Text(FormatAzimuthDeg(azimuth_rad));
  if (elevation_column) line->Cell(RadToDeg(elevation_rad), 9);
}

std::string MeasurementsToCsv(const FlightLog& log) {
  const bool elevation = log.HasElevation();
  const bool track =
      std::any_of(log.measurements.begin(), log.measurements.end(),
                  [](const Measurement& m) { return !m.track_id.empty(); });
  std::vector<std::string> header = {"time_s", "radar_id", "range_m",
                                     "azimuth_deg"};
  if (elevation) header.push_back("elevation_deg");
  if (track) header.push_back("track_id");
  std::string csv = CsvHeader(header);
  CsvLine line;
  for (const Measurement& m : log.measurements) {
    AppendMeasurementColumns(m.time_s, log.network.radars[m.radar].id,
                             m.range_m, m.azimuth_rad, m.elevation_rad,
                             elevation, &line);
    if (track) line.Text(m.track_id);
    line.AppendTo(&csv);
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
  std::vector<RadarCalibration> radars(correction_rad.size());
  for (size_t r = 0; r < radars.size(); ++r)
    radars[r].azimuth_correction_rad = correction_rad[r];
  return CorrectedMeasurementsCsv(table, network, radars);
}

std::string CorrectedMeasurementsCsv(
    const CsvTable& table, const Network& network,
    const std::vector<RadarCalibration>& radars) {
  const int radar_column = table.Column("radar_id");
  const int azimuth_column = table.Column("azimuth_deg");
  const int range_column = table.Column("range_m");
  const int elevation_column = table.Column("elevation_deg");
  std::string csv = CsvHeader(table.header);
  for (const CsvRow& row : table.rows) {
    std::vector<std::string> fields = row.fields;
    const RadarCalibration& c = radars[network.FindRadar(fields[radar_column])];
    double azimuth_deg = 0.0, range_m = 0.0, elevation_deg = kNaN;
    ParseFiniteDouble(fields[azimuth_column], &azimuth_deg);
    ParseFiniteDouble(fields[range_column], &range_m);
    if (elevation_column >= 0 && !fields[elevation_column].empty())
      ParseFiniteDouble(fields[elevation_column], &elevation_deg);
    // Eq. (24): corrected azimuth = measured + correction; with error terms,
    // the bearing the whole model puts behind the measurement (with tilt, and
    // the elevation).
    double corrected_rad = DegToRad(azimuth_deg) + c.azimuth_correction_rad;
    if (c.HasAzimuthTerms()) {
      const double slant_m =
          range_m - (std::isnan(c.range_bias_m) ? 0.0 : c.range_bias_m);
      double elevation_rad = DegToRad(elevation_deg);
      TrueBearingElevation(DegToRad(azimuth_deg), elevation_rad,
                           -c.azimuth_correction_rad, c.azimuth_terms, slant_m,
                           &corrected_rad, &elevation_rad);
      if (HasTilt(c.azimuth_terms) && !std::isnan(elevation_rad))
        fields[elevation_column] = FormatFixed(RadToDeg(elevation_rad), 9);
    }
    fields[azimuth_column] = FormatAzimuthDeg(corrected_rad);
    csv += CsvHeader(fields);
  }
  return csv;
}

}  // namespace radarcal
