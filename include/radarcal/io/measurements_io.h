// measurements.csv (README, "File formats"): one detection per row,
// time_s,radar_id,range_m,azimuth_deg required, elevation_deg and track_id
// optional, columns in any order, rows in any time order.
#ifndef RADARCAL_IO_MEASUREMENTS_IO_H_
#define RADARCAL_IO_MEASUREMENTS_IO_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/format.h"

namespace radarcal {

// Reads and validates measurements.csv against the network's radar ids and
// returns the measurements sorted by time (stable). Fails when fewer than
// `min_radars` radars appear (calibration needs 2). An empty elevation_deg
// field means "not measured".
bool ReadMeasurements(const std::string& path, const Network& network,
                      std::vector<Measurement>* measurements,
                      std::string* error, int min_radars = 2);
// ReadMeasurements on a text in memory; `name` stands for the path in
// messages.
bool ParseMeasurements(std::string_view text, const std::string& name,
                       const Network& network,
                       std::vector<Measurement>* measurements,
                       std::string* error, int min_radars = 2);

// Reads network.json and measurements.csv into one flight log (1 radar is
// enough with a drone log: min_radars 1).
bool ReadFlightLog(const std::string& network_path,
                   const std::string& measurements_path, FlightLog* log,
                   std::string* error, int min_radars = 2);

// The CSV text of the measurements: elevation_deg only when some row has one,
// track_id only when some row has one. Fixed decimals, so output is
// reproducible.
std::string MeasurementsToCsv(const FlightLog& log);

bool WriteMeasurements(const std::string& path, const FlightLog& log,
                       std::string* error);

// Re-emits a validated measurements table (rows in file order, all columns as
// read) with each azimuth corrected, azimuth + correction (Eq. 24), wrapped to
// [0, 360). `correction_rad` is indexed like `network.radars`.
std::string CorrectedMeasurementsCsv(const CsvTable& table,
                                     const Network& network,
                                     const std::vector<double>& correction_rad);
// The same with each radar's full azimuth model (`radars` indexed like
// `network.radars`): with azimuth error terms the corrected azimuth is the
// true bearing the model puts behind the measured one at its slant range
// (TrueBearing, core/azimuth_model.h; the range less any range bias); with
// tilt, the elevation column is corrected too (TrueBearingElevation).
std::string CorrectedMeasurementsCsv(
    const CsvTable& table, const Network& network,
    const std::vector<RadarCalibration>& radars);

// The columns measurements.csv starts with, formatted as it holds them:
// time_s, radar_id, range_m, azimuth_deg and, with `elevation_column`,
// elevation_deg (empty when the row has none).
void AppendMeasurementColumns(double time_s, const std::string& radar_id,
                              double range_m, double azimuth_rad,
                              double elevation_rad, bool elevation_column,
                              CsvLine* line);

// An azimuth in degrees, [0, 360), 9 decimals, as measurements.csv holds it;
// a value that rounds up to 360 prints as 0.
std::string FormatAzimuthDeg(double azimuth_rad);

}  // namespace radarcal

#endif  // RADARCAL_IO_MEASUREMENTS_IO_H_
