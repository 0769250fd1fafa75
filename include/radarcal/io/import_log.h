// The half of `radarcal import` that every field format shares: the detections
// a reader (io/sapient.h, io/asterix048.h) turned into our Measurement rows,
// what it counted and skipped, and the three files import writes:
// network.json, measurements.csv (with track_id, per-detection errors,
// source_index and from_location columns and a "# time_origin_utc=" comment)
// and import_report.json.
#ifndef RADARCAL_IO_IMPORT_LOG_H_
#define RADARCAL_IO_IMPORT_LOG_H_

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// The storage behind LargeBlockAllocator; throw std::bad_alloc on failure.
void* AllocateLargeBlock(std::size_t bytes);
void FreeLargeBlock(void* block, std::size_t bytes);

// One imported detection: a measurement (the fields of Measurement) plus what
// the source said about it. Plain data, ~90 bytes, so that a million of them
// cost little to keep and move; the track id is an index into
// ImportedLog::track_ids.
struct ImportedDetection {
  double time_s = 0.0;
  double range_m = 0.0;             // slant
  double azimuth_rad = 0.0;         // from the radar's own north
  double elevation_rad = kNaN;      // NaN: not measured
  double range_sigma_m = kNaN;      // the source's per-detection errors
  double azimuth_sigma_rad = kNaN;  // (SAPIENT *_error fields), NaN if none
  double elevation_sigma_rad = kNaN;
  std::int64_t source_index = 0;  // message / record index over all inputs
  int radar = -1;                 // index into ImportedLog::network.radars
  int track = -1;                 // index into ImportedLog::track_ids
  bool from_location = false;     // SAPIENT Location turned into range/az

  bool HasElevation() const { return !std::isnan(elevation_rad); }
};

// An allocator that maps blocks of 4 MB and more directly, asking for
// transparent huge pages: a log of a million detections then costs a few
// hundred page faults instead of tens of thousands (each several
// microseconds on a virtual machine). Smaller blocks come from malloc.
template <typename T>
struct LargeBlockAllocator {
  using value_type = T;
  LargeBlockAllocator() = default;
  template <typename U>
  LargeBlockAllocator(const LargeBlockAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(AllocateLargeBlock(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) { FreeLargeBlock(p, n * sizeof(T)); }
  template <typename U>
  bool operator==(const LargeBlockAllocator<U>&) const {
    return true;
  }
  template <typename U>
  bool operator!=(const LargeBlockAllocator<U>&) const {
    return false;
  }
};

// What the user asked for (flags of `radarcal import`).
struct ImportOptions {
  // --network: radar ids and the source's keys (sapient_node_id,
  // asterix_sac_sic), positions (needed for ASTERIX), origin, sigmas.
  std::optional<Network> network;
  // Keep detections with time_s in [start, end] (seconds after the origin).
  double time_window_start_s = -std::numeric_limits<double>::infinity();
  double time_window_end_s = std::numeric_limits<double>::infinity();
  // A SAPIENT node whose reported position moves more than this is warned
  // about; metres.
  double max_node_motion_m = 5.0;
  // pcap captures: only UDP datagrams to this port carry ASTERIX; 0: all.
  int udp_port = 0;
};

// Per-radar figures for the report.
struct ImportedRadar {
  std::string source_key;  // SAPIENT node UUID or ASTERIX "SAC/SIC"
  std::int64_t detections = 0;
  std::int64_t from_location = 0;
  double max_motion_m = 0.0;  // largest distance of a used node position from
                              // the one written (SAPIENT)
  std::int64_t position_reports = 0;
};

struct ImportedLog {
  std::string format;  // "sapient", "asterix048"
  Network network;     // radars in --network order, then first appearance
  std::vector<ImportedRadar> radars;  // indexed like network.radars
  // Sorted by time (stable)
  std::vector<ImportedDetection, LargeBlockAllocator<ImportedDetection>>
      detections;
  std::vector<std::string> track_ids;  // the source's track / object ids

  // The detections as a flight log for the estimators (rows in time order).
  FlightLog ToFlightLog() const;

  // Report.
  std::string time_origin_utc;  // what time_s = 0 is, ISO 8601 (or time of day)
  std::string time_origin_rule;  // how the origin was chosen
  std::int64_t messages = 0;     // messages (SAPIENT) or records (ASTERIX) read
  std::map<std::string, std::int64_t> messages_by_type;
  std::map<std::string, std::int64_t> skipped_by_reason;
  std::vector<std::string> inputs;    // "path (N bytes, framing)"
  std::vector<std::string> notes;     // conventions applied (units, LSBs)
  std::vector<std::string> warnings;  // each once

  std::int64_t skipped() const;
  // Adds a warning unless it is already there.
  void Warn(const std::string& warning);
};

// The rows as measurements.csv: the columns calibrate reads, formatted exactly
// as MeasurementsToCsv does, then track_id, the error columns any row has,
// source_index and from_location (0/1). The first line is the comment
// "# time_origin_utc=<origin>".
std::string ImportedMeasurementsToCsv(const ImportedLog& log);

// import_report.json.
std::string ImportReportToJson(const ImportedLog& log);

// State shared by the readers while they read one or more inputs. Not for
// users: the readers' entry points take and fill it.
class ImportBuilder {
 public:
  explicit ImportBuilder(ImportOptions options, std::string format);

  const ImportOptions& options() const { return options_; }
  ImportedLog& log() { return log_; }

  // The radar a source key maps to: a --network radar whose key or id matches,
  // else (when `may_add`) a new radar with the key as its id. -1 when the key
  // is not in --network.
  int RadarForKey(const std::string& key, bool may_add);

  // Counts a skipped detection; `reason` is a string literal (counted by
  // address on the hot path, by text in the log after Finish).
  void Skip(const char* reason);

  // True (and the detection counted as skipped) when time_s lies outside
  // --time_window.
  bool OutsideWindow(double time_s);

  // Adds a detection (its radar set).
  void Add(const ImportedDetection& detection);

  // The index of a track id in ImportedLog::track_ids, added when new.
  int TrackIndex(const std::string& track_id);

  // Sorts the detections by time, drops radars that are neither in --network
  // nor seen, and checks that something is left.
  bool Finish(ImportedLog* out, std::string* error);

  std::int64_t next_source_index = 0;
  // The reader's own state across the files of one import.
  std::shared_ptr<void> format_state;

 private:
  ImportOptions options_;
  ImportedLog log_;
  std::unordered_map<std::string, int> radar_by_key_;
  std::unordered_map<std::string, int> track_by_id_;
  std::vector<std::pair<const char*, std::int64_t>> skips_;
  int network_radars_ = 0;
};

}  // namespace radarcal

#endif  // RADARCAL_IO_IMPORT_LOG_H_
