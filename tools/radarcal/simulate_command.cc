// radarcal simulate: one synthetic calibration flight of a problem file,
// written as a real log plus its truth (truth.json, trajectory_truth.csv):
//   --format=csv         network.json, measurements.csv
//   --format=sapient     network.json (origin, sapient_node_id), flight.sapient
//   --format=asterix048  network.json (asterix_sac_sic), flight.ast (raw data
//                        blocks) and flight.pcap (the same blocks over UDP)
// Same problem, seed and start time give byte-identical files.
#include <cstdio>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "output_folder.h"
#include "radarcal/io/asterix048.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/sapient.h"
#include "radarcal/io/tables_io.h"
#include "radarcal/io/utc_time.h"
#include "radarcal/sim/simulator.h"
#include "route_flags.h"
#include "telemetry_flags.h"

DEFINE_bool(write_sigmas, false,
            "simulate: put the drawn noise sigmas into network.json "
            "(by default the network carries none and batch estimates them)");
DEFINE_string(format, "",
              "simulate: csv (default) | sapient | asterix048; import: "
              "sapient | asterix048 (required)");
DEFINE_string(start_time_utc, "2024-06-01T12:00:00Z",
              "simulate: UTC of the flight's time 0 in the SAPIENT and "
              "ASTERIX logs, YYYY-MM-DDTHH:MM:SS[.f]Z");
DEFINE_double(trajectory_step_s, radarcal::kTrajectoryStepS,
              "simulate: time step of trajectory_truth.csv (s), in [0.01, "
              "3600]; the end of the flight is always a sample");

namespace radarcal::cli {
namespace {

// Where a simulated network without an origin is put for the formats that
// need geodetic positions (SAPIENT): the example origin of the README.
constexpr GeodeticPoint kDefaultOrigin = {54.3520, 18.6466, 0.0};

bool WriteSapientFlight(SimulatedFlight flight, std::int64_t start_ns,
                        OutputFolder* out, std::string* error) {
  FlightLog& log = flight.log;
  if (!log.network.origin) log.network.origin = kDefaultOrigin;
  SapientWriteOptions options;
  options.origin = *log.network.origin;
  options.start_unix_ns = start_ns;
  for (RadarSite& site : log.network.radars) {
    site.sapient_node_id = SapientUuidFor("node " + site.id);
    site.north_datum = "true";
    options.node_ids.push_back(site.sapient_node_id);
  }
  return out->Write("network.json", NetworkToJson(log.network), error) &&
         out->Write("flight.sapient", SapientLogFromFlight(log, options),
                    error) &&
         WriteTruthFiles(flight, FLAGS_trajectory_step_s, out, error);
}

bool WriteAsterixFlight(SimulatedFlight flight, std::int64_t start_ns,
                        OutputFolder* out, std::string* error) {
  FlightLog& log = flight.log;
  for (size_t r = 0; r < log.network.radars.size(); ++r) {
    log.network.radars[r].asterix_sac = 25;
    log.network.radars[r].asterix_sic = static_cast<int>(r + 1);
  }
  AsterixWriteOptions options;
  options.start_unix_ns = start_ns;
  if (log.network.origin)
    options.origin_height_m = log.network.origin->height_m;
  std::string blocks;
  for (const std::string& block : Asterix048BlocksFromFlight(log, options))
    blocks += block;
  return out->Write("network.json", NetworkToJson(log.network), error) &&
         out->Write("flight.ast", blocks, error) &&
         out->Write("flight.pcap", Asterix048PcapFromFlight(log, options),
                    error) &&
         WriteTruthFiles(flight, FLAGS_trajectory_step_s, out, error);
}

}  // namespace

int RunSimulate() {
  if (const int code = RequireFlags("simulate", {"output_dir"});
      code != kExitOk) {
    return code;
  }
  const std::string format = FLAGS_format.empty() ? "csv" : FLAGS_format;
  if (format != "csv" && format != "sapient" && format != "asterix048") {
    return BadInput(
        "simulate: --format must be csv, sapient or asterix048, "
        "got '" +
        FLAGS_format + "'");
  }
  std::int64_t start_ns = 0;
  if (!ParseUtc(FLAGS_start_time_utc, &start_ns)) {
    return BadInput(
        "simulate: --start_time_utc must be "
        "YYYY-MM-DDTHH:MM:SS[.f]Z, got '" +
        FLAGS_start_time_utc + "'");
  }
  if (!(FLAGS_trajectory_step_s >= 0.01 && FLAGS_trajectory_step_s <= 3600.0))
    return BadInput("simulate: --trajectory_step_s must be in [0.01, 3600] s");
  std::string path, error;
  Problem problem;
  if (!FLAGS_route.empty()) {
    if (!ProblemForRoute(&problem, &error)) return BadInput(error);
  } else if (!ProblemPathFromFlags(&path, &error) ||
             !ReadProblem(path, &problem, &error)) {
    return BadInput(error);
  }
  SimulatedFlight flight;
  SimulateOptions options;
  options.write_sigmas = FLAGS_write_sigmas;
  if (!Simulate(problem, FLAGS_seed, options, &flight, &error)) {
    return BadInput(
        InputError(FLAGS_route.empty() ? path : FLAGS_route, 0, error));
  }
  if (flight.log.RadarsSeen() < (SimulatesDroneLog(flight) ? 1 : 2)) {
    return BadInput(
        InputError(FLAGS_route.empty() ? path : FLAGS_route, 0,
                   "fewer than 2 radars detect the drone in this flight"));
  }
  // A drone log is geodetic: the network gets the default origin if it has
  // none.
  if (SimulatesDroneLog(flight) && !flight.log.network.origin)
    flight.log.network.origin = kDefaultOrigin;
  const std::string& dir = FLAGS_output_dir;
  OutputFolder out(dir);
  const bool ok =
      format == "sapient" ? WriteSapientFlight(flight, start_ns, &out, &error)
      : format == "asterix048"
          ? WriteAsterixFlight(flight, start_ns, &out, &error)
          : WriteSimulatedFlight(flight, FLAGS_trajectory_step_s, &out, &error);
  if (!ok || !WriteSimulatedDroneLog(flight, &out, &error))
    return BadInput(error);
  out.Commit();
  const std::vector<int> counts = flight.log.CountPerRadar();
  std::printf("simulated %s, seed %llu: %.1f s flight, %zu measurements (",
              problem.name.c_str(), static_cast<unsigned long long>(FLAGS_seed),
              flight.truth.flight_duration_s, flight.log.measurements.size());
  for (size_t r = 0; r < counts.size(); ++r) {
    std::printf("%s%s %d", r ? ", " : "",
                flight.log.network.radars[r].id.c_str(), counts[r]);
  }
  std::printf(") -> %s (%s)\n", dir.c_str(), format.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
