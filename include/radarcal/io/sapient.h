// SAPIENT (BSI Flex 335 v2.0) recorded streams: a sequence of SapientMessage
// protobufs, each framed either as the standard's TCP framing (a 4-byte
// little-endian length, then the message; dstl's BSI Flex 335 v2 test harness,
// SocketCommsCommon.SendPacket) or as protobuf's varint length-delimited
// concatenation (writeDelimitedTo). radarcal reads:
//   SapientMessage.timestamp, node_id;
//   Registration.status_definition.location_definition.zone (UTM zone);
//   StatusReport.node_location (the node's position);
//   DetectionReport.object_id and range_bearing (range, azimuth, elevation,
//   their errors, units per coordinate_system, north per datum) or location
//   (a position, turned into range/azimuth/elevation from the node).
// A detection's time is its message's timestamp: a v2.0 DetectionReport has
// no time of its own. time_s counts from the first message's timestamp.
#ifndef RADARCAL_IO_SAPIENT_H_
#define RADARCAL_IO_SAPIENT_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "radarcal/core/geodesy.h"
#include "radarcal/core/types.h"
#include "radarcal/io/import_log.h"

namespace radarcal {

enum class SapientFraming {
  kAuto,        // detect from the first frames; fail when ambiguous
  kPrefix32Le,  // 4-byte little-endian length prefix (the standard's TCP)
  kVarint,      // varint length prefix (protobuf writeDelimitedTo)
};

// "auto" | "prefix32le" | "varint".
bool ParseSapientFraming(const std::string& name, SapientFraming* framing);
const char* SapientFramingName(SapientFraming framing);

// The largest message accepted; a longer frame is an error, never an
// allocation.
inline constexpr std::uint32_t kSapientMaxMessageBytes = 64u << 20;

// Reads one recorded stream held in `bytes` into `builder`; several streams
// read into one builder share their node state and time origin. Errors read
// "name:offset: reason", offset = the byte offset of the frame at fault.
// `framing_used` (optional) receives the framing read.
bool ParseSapient(std::string_view bytes, const std::string& name,
                  SapientFraming framing, ImportBuilder* builder,
                  std::string* error, SapientFraming* framing_used = nullptr);

// ParseSapient on a file, mapped read-only and released behind the read
// position, so memory follows the detections kept, not the file size.
bool ReadSapientFile(const std::string& path, SapientFraming framing,
                     ImportBuilder* builder, std::string* error);

// Ends a SAPIENT import: network positions (the mean node position its
// detections used), datums, motion and datum warnings, sorted detections.
bool FinishSapient(ImportBuilder* builder, ImportedLog* log,
                   std::string* error);

// Reads the files in order and finishes the log (positions, datums,
// warnings).
bool ImportSapient(const std::vector<std::string>& paths,
                   SapientFraming framing, const ImportOptions& options,
                   ImportedLog* log, std::string* error);

// The writer, for the simulator and the benchmark.
struct SapientWriteOptions {
  GeodeticPoint origin;             // the ENU origin of the log's network
  std::int64_t start_unix_ns = 0;   // UTC of time_s = 0
  double status_interval_s = 10.0;  // StatusReport period of every node
  SapientFraming framing = SapientFraming::kPrefix32Le;
  // Per radar (indexed like the network): node UUIDs and the object id of the
  // one target; empty: derived from the radar id.
  std::vector<std::string> node_ids;
  std::vector<std::string> object_ids;
};

// A stream of the flight: per node a Registration and StatusReports with its
// WGS-84 position (every status_interval_s from time 0), and one
// DetectionReport per measurement (range m, azimuth and elevation in degrees,
// the radar's north_datum, errors from the network's sigmas when given).
// Timestamps are written at 1 us, the resolution of measurements.csv, so both
// formats carry the same flight.
std::string SapientLogFromFlight(const FlightLog& log,
                                 const SapientWriteOptions& options);

// A deterministic UUID (version-4 layout) and ULID for a name, so simulated
// logs are reproducible byte for byte.
std::string SapientUuidFor(const std::string& name);
std::string SapientUlidFor(std::int64_t unix_ms, const std::string& name,
                           std::uint64_t counter);

}  // namespace radarcal

#endif  // RADARCAL_IO_SAPIENT_H_
