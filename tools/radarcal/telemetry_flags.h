// calibrate --drone_log and simulate --drone_log_sigma_m: the drone log's
// flags, reading it into the flight log, and writing a simulated one.
#ifndef RADARCAL_TOOLS_TELEMETRY_FLAGS_H_
#define RADARCAL_TOOLS_TELEMETRY_FLAGS_H_

#include <gflags/gflags.h>

#include <string>
#include <vector>

#include "output_folder.h"
#include "radarcal/core/types.h"
#include "radarcal/sim/simulator.h"

DECLARE_double(drone_log_sigma_m);

namespace radarcal::cli {

// calibrate's and simulate's drone log flags.
extern const std::vector<std::string> kDroneLogFlags;
extern const std::vector<std::string> kSimulateDroneLogFlags;

// With --drone_log: reads it into log->telemetry; false with "path:line:
// reason".
bool ReadDroneLogFromFlags(FlightLog* log, std::string* error);

// The radars a flight log needs: 1 with --drone_log (the log places the
// drone), else 2.
int RadarsNeededFromFlags();

// Whether simulate writes drone_log.csv: --drone_log_sigma_m > 0, or the
// problem's own "drone_log".
bool SimulatesDroneLog(const SimulatedFlight& flight);

// Writes drone_log.csv of the simulated flight when SimulatesDroneLog: the
// flags' log, else the problem's.
bool WriteSimulatedDroneLog(const SimulatedFlight& flight, OutputFolder* out,
                            std::string* error);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_TELEMETRY_FLAGS_H_
