// Flags of the drone log (calibrate --drone_log, simulate --drone_log_*).
#include "telemetry_flags.h"

#include <gflags/gflags.h>

#include "common_flags.h"
#include "radarcal/io/telemetry.h"
#include "radarcal/io/utc_time.h"
#include "radarcal/sim/telemetry_sim.h"

DEFINE_string(drone_log, "",
              "calibrate: the drone's own GNSS log (CSV: time_s or time_utc, "
              "lat_deg, lon_deg, height_ellipsoid_m or height_above_origin_m, "
              "optional sigma_h_m, sigma_v_m); its fixes enter the batch "
              "problem");
DEFINE_string(drone_log_columns, "",
              "calibrate: column mapping of the drone log, "
              "field=column[,field=column...], e.g. "
              "lat_deg=Lat,lon_deg=Lng,height_ellipsoid_m=Alt,time_s=t");
DEFINE_string(drone_log_time_zero_utc, "",
              "calibrate: UTC of the measurements' time 0, for a drone log "
              "with time_utc (YYYY-MM-DDTHH:MM:SS[.f]Z)");
DEFINE_double(drone_log_sigma_m, 0.0,
              "simulate: > 0 writes drone_log.csv, a GNSS log of the true "
              "path at 5 Hz with this noise sigma per axis (m)");
DEFINE_bool(drone_log_write_sigmas, true,
            "simulate: the drone log states each fix's sigma (false: no "
            "sigma columns; calibrate estimates it)");
DEFINE_double(drone_log_clock_offset_s, 0.0,
              "simulate: the drone log's clock offset (stamped = true + "
              "this), seconds");

namespace radarcal::cli {

const std::vector<std::string> kDroneLogFlags = {
    "drone_log", "drone_log_columns", "drone_log_time_zero_utc"};
const std::vector<std::string> kSimulateDroneLogFlags = {
    "drone_log_sigma_m", "drone_log_clock_offset_s", "drone_log_write_sigmas"};

int RadarsNeededFromFlags() { return FLAGS_drone_log.empty() ? 2 : 1; }

bool ReadDroneLogFromFlags(FlightLog* log, std::string* error) {
  if (FLAGS_drone_log.empty()) return true;
  TelemetryColumns columns;
  if (!columns.Parse(FLAGS_drone_log_columns, error)) {
    *error = "--drone_log_columns: " + *error;
    return false;
  }
  if (!FLAGS_drone_log_time_zero_utc.empty()) {
    if (!ParseUtc(FLAGS_drone_log_time_zero_utc, &columns.time_zero_unix_ns)) {
      *error = "--drone_log_time_zero_utc must be YYYY-MM-DDTHH:MM:SS[.f]Z";
      return false;
    }
    columns.has_time_zero = true;
  }
  return ReadDroneLog(FLAGS_drone_log, columns, log->network, &log->telemetry,
                      error);
}

bool SimulatesDroneLog(const SimulatedFlight& flight) {
  return FLAGS_drone_log_sigma_m > 0.0 || !flight.log.telemetry.empty();
}

bool WriteSimulatedDroneLog(const SimulatedFlight& flight, OutputFolder* out,
                            std::string* error) {
  if (!SimulatesDroneLog(flight)) return true;
  // The problem's own log (problems/README.md, "drone_log") unless the flags
  // ask for one.
  DroneTelemetry log = flight.log.telemetry;
  if (FLAGS_drone_log_sigma_m > 0.0) {
    TelemetrySimOptions options;
    options.sigma_h_m = options.sigma_v_m = FLAGS_drone_log_sigma_m;
    options.clock_offset_s = FLAGS_drone_log_clock_offset_s;
    options.write_sigmas = FLAGS_drone_log_write_sigmas;
    log = SimulateTelemetry(flight.path, flight.truth.seed, options);
  }
  const GeodeticPoint origin =
      flight.log.network.origin.value_or(GeodeticPoint{54.3520, 18.6466, 0.0});
  return out->Write("drone_log.csv", DroneLogToCsv(log, origin), error);
}

}  // namespace radarcal::cli
