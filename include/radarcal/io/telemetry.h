// The drone's own flight log (calibrate --drone_log): a CSV with a header,
// '#' comment lines, columns in any order:
//   time_s (seconds on the radars' time axis) or time_utc
//   (YYYY-MM-DDTHH:MM:SS[.f]Z, needs the UTC of time 0),
//   lat_deg, lon_deg (WGS-84),
//   height_ellipsoid_m (WGS-84 ellipsoidal) or height_above_origin_m (ENU up),
//   optional sigma_h_m and sigma_v_m (1-sigma, horizontal per axis and
//   vertical) or sigma_east_m, sigma_north_m, sigma_up_m.
// The column names of the usual exports are mapped with
// TelemetryColumns::Parse ("lat_deg=Lat,lon_deg=Lng,time_s=TimeS"). Rows must
// come in increasing time. Errors read "path:line: reason".
#ifndef RADARCAL_IO_TELEMETRY_H_
#define RADARCAL_IO_TELEMETRY_H_

#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "radarcal/core/types.h"

namespace radarcal {

// The file's column for each field ("" for the field's own name).
struct TelemetryColumns {
  std::map<std::string, std::string> names;
  // UTC of the radars' time 0 for a time_utc column (ns since 1970).
  std::int64_t time_zero_unix_ns = 0;
  bool has_time_zero = false;

  // The file column of `field`.
  std::string Column(const std::string& field) const;
  // "field=column,field=column"; false with a reason on an unknown field.
  bool Parse(const std::string& mapping, std::string* why);
};

// Reads the log into ENU about the network's origin (required).
bool ReadDroneLog(const std::string& path, const TelemetryColumns& columns,
                  const Network& network, DroneTelemetry* telemetry,
                  std::string* error);

// ReadDroneLog on a text in memory; `name` stands for the path in messages.
bool ParseDroneLog(std::string_view text, const std::string& name,
                   const TelemetryColumns& columns, const Network& network,
                   DroneTelemetry* telemetry, std::string* error);

// The log as CSV (time_s, lat_deg, lon_deg, height_ellipsoid_m and, when the
// fixes have them, sigma_east_m, sigma_north_m, sigma_up_m).
std::string DroneLogToCsv(const DroneTelemetry& telemetry,
                          const GeodeticPoint& origin);

}  // namespace radarcal

#endif  // RADARCAL_IO_TELEMETRY_H_
