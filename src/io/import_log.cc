// The shared end of every importer: radar bookkeeping, the time window, and the
// three output files.
#include "radarcal/io/import_log.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <new>
#include <nlohmann/json.hpp>

#include "radarcal/core/angles.h"
#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/json.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/schema.h"

namespace radarcal {

namespace {
constexpr std::size_t kLargeBlockBytes = 4u << 20;
constexpr std::size_t kHugePageBytes = 2u << 20;
}  // namespace

void* AllocateLargeBlock(std::size_t bytes) {
  if (bytes < kLargeBlockBytes) {
    void* p = std::malloc(bytes == 0 ? 1 : bytes);
    if (p == nullptr) throw std::bad_alloc();
    return p;
  }
  const std::size_t size =
      (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) throw std::bad_alloc();
  ::madvise(p, size, MADV_HUGEPAGE);
  return p;
}

void FreeLargeBlock(void* block, std::size_t bytes) {
  if (bytes < kLargeBlockBytes) {
    std::free(block);
    return;
  }
  ::munmap(block,
           (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes);
}

std::int64_t ImportedLog::skipped() const {
  std::int64_t total = 0;
  for (const auto& [reason, count] : skipped_by_reason) total += count;
  return total;
}

void ImportedLog::Warn(const std::string& warning) {
  if (std::find(warnings.begin(), warnings.end(), warning) == warnings.end())
    warnings.push_back(warning);
}

ImportBuilder::ImportBuilder(ImportOptions options, std::string format)
    : options_(std::move(options)) {
  log_.format = std::move(format);
  if (options_.network) {
    log_.network = *options_.network;
    network_radars_ = static_cast<int>(log_.network.radars.size());
    for (int i = 0; i < network_radars_; ++i) {
      const RadarSite& radar = log_.network.radars[i];
      ImportedRadar imported;
      if (!radar.sapient_node_id.empty()) {
        radar_by_key_[radar.sapient_node_id] = i;
        imported.source_key = radar.sapient_node_id;
      }
      if (radar.asterix_sac >= 0) {
        imported.source_key = std::to_string(radar.asterix_sac) + "/" +
                              std::to_string(radar.asterix_sic);
        radar_by_key_[imported.source_key] = i;
      }
      radar_by_key_.emplace(radar.id, i);  // keys win over ids
      log_.radars.push_back(imported);
    }
  }
}

int ImportBuilder::RadarForKey(const std::string& key, bool may_add) {
  const auto it = radar_by_key_.find(key);
  if (it != radar_by_key_.end()) return it->second;
  if (!may_add || options_.network) return -1;
  const int index = static_cast<int>(log_.network.radars.size());
  RadarSite site;
  site.id = key;
  log_.network.radars.push_back(site);
  ImportedRadar imported;
  imported.source_key = key;
  log_.radars.push_back(imported);
  radar_by_key_[key] = index;
  return index;
}

void ImportBuilder::Skip(const char* reason) {
  for (auto& [text, count] : skips_) {
    if (text == reason) {
      ++count;
      return;
    }
  }
  skips_.emplace_back(reason, 1);
}

bool ImportBuilder::OutsideWindow(double time_s) {
  if (time_s >= options_.time_window_start_s &&
      time_s <= options_.time_window_end_s) {
    return false;
  }
  Skip("outside --time_window");
  return true;
}

void ImportBuilder::Add(const ImportedDetection& detection) {
  ImportedRadar& radar = log_.radars[detection.radar];
  ++radar.detections;
  radar.from_location += detection.from_location;
  log_.detections.push_back(detection);
}

int ImportBuilder::TrackIndex(const std::string& track_id) {
  const auto [it, added] =
      track_by_id_.emplace(track_id, static_cast<int>(log_.track_ids.size()));
  if (added) log_.track_ids.push_back(track_id);
  return it->second;
}

FlightLog ImportedLog::ToFlightLog() const {
  FlightLog log;
  log.network = network;
  log.measurements.reserve(detections.size());
  for (const ImportedDetection& d : detections) {
    Measurement m;
    m.time_s = d.time_s;
    m.radar = d.radar;
    m.range_m = d.range_m;
    m.azimuth_rad = d.azimuth_rad;
    m.elevation_rad = d.elevation_rad;
    if (d.track >= 0) m.track_id = track_ids[d.track];
    log.measurements.push_back(std::move(m));
  }
  return log;
}

bool ImportBuilder::Finish(ImportedLog* out, std::string* error) {
  for (const auto& [reason, count] : skips_)
    log_.skipped_by_reason[reason] += count;
  skips_.clear();
  if (log_.detections.empty()) {
    *error = "no detections kept (" + std::to_string(log_.messages) +
             " messages or records read, " + std::to_string(log_.skipped()) +
             " detections skipped)";
    return false;
  }
  const auto by_time = [](const ImportedDetection& a,
                          const ImportedDetection& b) {
    return a.time_s < b.time_s;
  };
  // Logs come nearly always in time order: sort only when they do not.
  if (!std::is_sorted(log_.detections.begin(), log_.detections.end(),
                      by_time)) {
    std::stable_sort(log_.detections.begin(), log_.detections.end(), by_time);
  }
  // network.json's limits, so that calibrate reads what import writes.
  if (log_.network.origin) {
    const GeodeticPoint& o = *log_.network.origin;
    if (!(std::abs(o.lat_deg) <= 90.0 && std::abs(o.lon_deg) <= 180.0 &&
          std::abs(o.height_m) <= limits::kMaxAbsHeightM)) {
      *error = "the network origin (the first node's location) lies at " +
               GeneralText(o.lat_deg, 9) + " deg, " +
               GeneralText(o.lon_deg, 9) + " deg, " +
               GeneralText(o.height_m, 4) +
               " m up, beyond the latitude, longitude and +-20 km height "
               "network.json holds; give --network with an origin near the "
               "radars";
      return false;
    }
  }
  for (const RadarSite& radar : log_.network.radars) {
    const Eigen::Vector3d& p = radar.position_enu_m;
    if (!(std::abs(p.x()) <= limits::kMaxHorizontalM &&
          std::abs(p.y()) <= limits::kMaxHorizontalM &&
          std::abs(p.z()) <= limits::kMaxAbsHeightM)) {
      *error =
          "radar '" + Printable(radar.id) + "' lies " +
          FormatFixed(p.head<2>().norm() / 1000.0, 0) + " km east/north and " +
          FormatFixed(p.z() / 1000.0, 0) +
          " km up from the origin, beyond the 1,000 km and 20 km network.json "
          "holds; give --network with an origin near the radars";
      return false;
    }
  }
  // measurements.csv's limit, so that calibrate reads what import writes.
  const double span_s =
      log_.detections.back().time_s - log_.detections.front().time_s;
  if (span_s > limits::kMaxLogSpanS) {
    *error = "the detections span " + FormatFixed(span_s / 86400.0, 1) +
             " days, and one log may span at most 366 days (measurements.csv); "
             "import a part of it with --time_window";
    return false;
  }
  *out = std::move(log_);
  log_ = ImportedLog();
  return true;
}

std::string ImportedMeasurementsToCsv(const ImportedLog& log) {
  bool elevation = false, range_sigma = false, azimuth_sigma = false,
       elevation_sigma = false;
  for (const ImportedDetection& d : log.detections) {
    elevation |= d.HasElevation();
    range_sigma |= !std::isnan(d.range_sigma_m);
    azimuth_sigma |= !std::isnan(d.azimuth_sigma_rad);
    elevation_sigma |= !std::isnan(d.elevation_sigma_rad);
  }
  std::vector<std::string> header = {"time_s", "radar_id", "range_m",
                                     "azimuth_deg"};
  if (elevation) header.push_back("elevation_deg");
  header.push_back("track_id");
  if (range_sigma) header.push_back("range_sigma_m");
  if (azimuth_sigma) header.push_back("azimuth_sigma_deg");
  if (elevation_sigma) header.push_back("elevation_sigma_deg");
  header.push_back("source_index");
  header.push_back("from_location");
  std::string csv =
      "# time_origin_utc=" + log.time_origin_utc + "\n" + CsvHeader(header);
  CsvLine line;
  for (const ImportedDetection& d : log.detections) {
    AppendMeasurementColumns(d.time_s, log.network.radars[d.radar].id,
                             d.range_m, d.azimuth_rad, d.elevation_rad,
                             elevation, &line);
    line.Text(d.track >= 0 ? log.track_ids[d.track] : std::string());
    if (range_sigma) line.Cell(d.range_sigma_m, 6);
    if (azimuth_sigma) line.Cell(RadToDeg(d.azimuth_sigma_rad), 9);
    if (elevation_sigma) line.Cell(RadToDeg(d.elevation_sigma_rad), 9);
    line.Integer(d.source_index).Flag(d.from_location);
    line.AppendTo(&csv);
  }
  return csv;
}

std::string ImportReportToJson(const ImportedLog& log) {
  nlohmann::ordered_json json;
  json["schema_version"] = kSchemaVersion;
  json["format"] = log.format;
  json["inputs"] = log.inputs;
  json["time_origin_utc"] = log.time_origin_utc;
  json["time_origin_rule"] = log.time_origin_rule;
  double first = kNaN, last = kNaN;
  if (!log.detections.empty()) {
    first = log.detections.front().time_s;
    last = log.detections.back().time_s;
  }
  json["time_span_s"] = {JsonNumberOrNull(first), JsonNumberOrNull(last)};
  json["messages"] = {{"total", log.messages},
                      {"by_type", log.messages_by_type}};
  std::int64_t from_location = 0;
  for (const ImportedRadar& r : log.radars) from_location += r.from_location;
  json["detections"] = {{"kept", log.detections.size()},
                        {"skipped", log.skipped()},
                        {"skipped_by_reason", log.skipped_by_reason},
                        {"from_location", from_location}};
  json["radars"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < log.network.radars.size(); ++i) {
    const RadarSite& site = log.network.radars[i];
    const ImportedRadar& r = log.radars[i];
    nlohmann::ordered_json radar;
    radar["radar_id"] = site.id;
    radar["source_key"] = r.source_key;
    radar["detections"] = r.detections;
    radar["from_location"] = r.from_location;
    radar["north_datum"] =
        site.north_datum.empty() ? "true (not stated)" : site.north_datum;
    radar["east_m"] = site.position_enu_m.x();
    radar["north_m"] = site.position_enu_m.y();
    radar["up_m"] = site.position_enu_m.z();
    if (r.position_reports > 0) {
      radar["position_reports"] = r.position_reports;
      radar["max_node_motion_m"] = r.max_motion_m;
    }
    radar["range_sigma_m"] = JsonNumberOrNull(site.range_sigma_m);
    radar["azimuth_sigma_deg"] =
        JsonNumberOrNull(RadToDeg(site.azimuth_sigma_rad));
    json["radars"].push_back(radar);
  }
  json["conventions"] = log.notes;
  json["warnings"] = log.warnings;
  return json.dump(2) + "\n";
}

}  // namespace radarcal
