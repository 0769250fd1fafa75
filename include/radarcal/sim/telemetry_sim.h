// A simulated drone log of a flight: fixes of the true path at the log's own
// clock, with GNSS noise (per fix and axis, normal) from a stream of its own.
#ifndef RADARCAL_SIM_TELEMETRY_SIM_H_
#define RADARCAL_SIM_TELEMETRY_SIM_H_

#include <cstdint>

#include "radarcal/core/telemetry.h"
#include "radarcal/sim/route.h"

namespace radarcal {

struct TelemetrySimOptions {
  double rate_hz = 5.0;
  double sigma_h_m = 3.0;  // per horizontal axis
  double sigma_v_m = 3.0;
  double clock_offset_s = 0.0;  // stamped = true time + this
  double start_s = 0.0;         // true time of the first fix
  double end_s = -1.0;          // true time of the last (< 0: flight end)
  bool write_sigmas = true;     // the fixes state their sigmas
};

// Stream index of the log's noise.
inline constexpr std::uint64_t kTelemetryStreamOffset = 0x40000;

DroneTelemetry SimulateTelemetry(const FlightPath& path, std::uint64_t seed,
                                 const TelemetrySimOptions& options);

}  // namespace radarcal

#endif  // RADARCAL_SIM_TELEMETRY_SIM_H_
