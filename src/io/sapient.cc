// SAPIENT stream reading (framing, per-message validation, node positions,
// units and datums) and writing, on the generated code of
// src/io/proto/sapient.proto.
#include "radarcal/io/sapient.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <unordered_map>

#include "radarcal/core/angles.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/utc_time.h"
#include "sapient.pb.h"

namespace radarcal {
namespace {

namespace pb = ::radarcal::sapient;

std::string OffsetError(const std::string& name, std::size_t offset,
                        const std::string& reason) {
  return name + ":" + std::to_string(offset) + ": " + reason;
}

// One frame: the message bytes and where its frame starts.
struct Frame {
  std::size_t offset = 0;  // of the length prefix
  std::string_view payload;
};

// Reads the frame at `*at`; false with a reason when it does not fit.
bool NextFrame(std::string_view bytes, SapientFraming framing, std::size_t* at,
               Frame* frame, std::string* reason) {
  const std::size_t start = *at;
  const std::size_t left = bytes.size() - start;
  std::uint64_t length = 0;
  std::size_t header = 0;
  if (framing == SapientFraming::kPrefix32Le) {
    if (left < 4) {
      *reason = "truncated length prefix: " + std::to_string(left) +
                " of 4 bytes left";
      return false;
    }
    const auto* p =
        reinterpret_cast<const unsigned char*>(bytes.data() + start);
    length = std::uint64_t{p[0]} | std::uint64_t{p[1]} << 8 |
             std::uint64_t{p[2]} << 16 | std::uint64_t{p[3]} << 24;
    header = 4;
  } else {
    int shift = 0;
    while (true) {
      if (header == left) {
        *reason = "truncated varint length prefix";
        return false;
      }
      const unsigned char b =
          static_cast<unsigned char>(bytes[start + header++]);
      length |= std::uint64_t{b & 0x7Fu} << shift;
      if ((b & 0x80u) == 0) break;
      shift += 7;
      if (header == 5) {
        *reason = "varint length prefix longer than 5 bytes";
        return false;
      }
    }
  }
  if (length > kSapientMaxMessageBytes) {
    *reason = "frame length " + std::to_string(length) +
              " exceeds the limit of " +
              std::to_string(kSapientMaxMessageBytes) + " bytes";
    return false;
  }
  if (length > left - header) {
    *reason = "frame of " + std::to_string(length) +
              " bytes runs past the end (" + std::to_string(left - header) +
              " bytes left)";
    return false;
  }
  frame->offset = start;
  frame->payload = bytes.substr(start + header, length);
  *at = start + header + length;
  return true;
}

// True when the first frames (up to 8, or all) read under `framing` and parse
// as timestamped SapientMessages; `why` says where it failed otherwise.
bool FramesAs(std::string_view bytes, SapientFraming framing,
              std::string* why) {
  pb::SapientMessage message;
  std::size_t at = 0;
  for (int i = 0; i < 8 && at < bytes.size(); ++i) {
    Frame frame;
    const std::size_t offset = at;
    if (!NextFrame(bytes, framing, &at, &frame, why)) {
      *why = "offset " + std::to_string(offset) + ": " + *why;
      return false;
    }
    if (!message.ParseFromArray(frame.payload.data(),
                                static_cast<int>(frame.payload.size())) ||
        !message.has_timestamp()) {
      *why = "offset " + std::to_string(offset) +
             ": not a timestamped SapientMessage";
      return false;
    }
  }
  return true;
}

bool DetectFraming(std::string_view bytes, const std::string& name,
                   SapientFraming* framing, std::string* error) {
  std::string why32, why_varint;
  const bool prefix32 = FramesAs(bytes, SapientFraming::kPrefix32Le, &why32);
  const bool varint = FramesAs(bytes, SapientFraming::kVarint, &why_varint);
  if (prefix32 && varint) {
    *error = OffsetError(name, 0,
                         "ambiguous framing: the first messages read both as "
                         "4-byte little-endian and as varint length prefixes; "
                         "give --sapient_framing=prefix32le or varint");
    return false;
  }
  if (!prefix32 && !varint) {
    *error = OffsetError(
        name, 0,
        "not a SAPIENT stream: neither 4-byte little-endian length prefixes (" +
            why32 + ") nor varint length prefixes (" + why_varint +
            ") frame SapientMessages");
    return false;
  }
  *framing = prefix32 ? SapientFraming::kPrefix32Le : SapientFraming::kVarint;
  return true;
}

const char* ContentName(pb::SapientMessage::ContentCase c) {
  switch (c) {
    case pb::SapientMessage::kRegistration:
      return "registration";
    case pb::SapientMessage::kRegistrationAck:
      return "registration_ack";
    case pb::SapientMessage::kStatusReport:
      return "status_report";
    case pb::SapientMessage::kDetectionReport:
      return "detection_report";
    case pb::SapientMessage::kTask:
      return "task";
    case pb::SapientMessage::kTaskAck:
      return "task_ack";
    case pb::SapientMessage::kAlert:
      return "alert";
    case pb::SapientMessage::kAlertAck:
      return "alert_ack";
    case pb::SapientMessage::kError:
      return "error";
    case pb::SapientMessage::CONTENT_NOT_SET:
      break;
  }
  return "none";
}

// A UTM zone "30N" / "30S" (hemisphere, the standard's example) or with an
// MGRS latitude band ("33U": C-M south, P-X north).
bool ParseUtmZone(const std::string& text, int* zone, bool* north) {
  if (text.size() < 2 || text.size() > 3) return false;
  const char band = static_cast<char>(std::toupper(text.back()));
  const std::string digits = text.substr(0, text.size() - 1);
  if (digits.find_first_not_of("0123456789") != std::string::npos) return false;
  *zone = std::stoi(digits);
  if (*zone < 1 || *zone > 60) return false;
  if (band == 'N') {
    *north = true;
  } else if (band == 'S') {
    *north = false;
  } else if (band >= 'C' && band <= 'X' && band != 'I' && band != 'O') {
    *north = band >= 'P';
  } else {
    return false;
  }
  return true;
}

// An id radarcal can write into CSV and JSON as it is: printable ASCII
// without comma or quote (UUIDs and ULIDs are letters, digits and '-').
bool WritableId(const std::string& id) {
  for (unsigned char c : id) {
    if (c < 0x21 || c > 0x7E || c == ',' || c == '"' || c == '\\') return false;
  }
  return true;
}

// What the reader keeps per node (by node UUID) while it reads.
struct NodeState {
  bool has_position = false;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  std::string utm_zone;  // from the node's Registration
  int radar = -2;        // -2: not looked up yet, -1: not in --network
  // Distinct positions its kept detections used, with counts.
  std::vector<std::pair<Eigen::Vector3d, std::int64_t>> used;
  bool current_used = false;  // the latest position is used[.back()]
  std::string datum;          // of its range_bearing detections
  bool datum_seen = false;
  std::string last_object_id;  // its previous detection's, and track index
  int last_track = -1;
};

struct SapientState {
  std::optional<LocalFrame> frame;
  bool have_origin = false;
  std::int64_t origin_unix_ns = 0;
  std::unordered_map<std::string, NodeState> nodes;
  bool geoid_warned = false;
  std::int64_t by_content[16] = {};  // messages by SapientMessage content
};

class Reader {
 public:
  Reader(const std::string& name, ImportBuilder* builder, SapientState* state)
      : name_(name), builder_(builder), state_(state) {}

  bool Message(const Frame& frame, std::string* error);

 private:
  bool Fail(const Frame& frame, const std::string& reason, std::string* error) {
    *error = OffsetError(name_, frame.offset,
                         "message " + std::to_string(index_) + ": " + reason);
    return false;
  }
  bool ToEnu(const Frame& frame, const pb::Location& location,
             const NodeState& node, const char* what, Eigen::Vector3d* enu,
             bool* has_z, std::string* error);
  bool Detection(const Frame& frame, const pb::SapientMessage& message,
                 double time_s, NodeState* node, std::string* error);
  // The detection's radar by its node; false with *keep false when skipped.
  bool NodeRadar(const Frame& frame, const std::string& node_id,
                 NodeState* node, bool* keep, std::string* error);
  // Radians per unit of angle and metres per unit of range.
  bool RangeBearingScales(const Frame& frame, const pb::RangeBearing& rb,
                          double* angle_scale, double* range_scale,
                          std::string* error);
  // The node's north datum, which must not change between its detections.
  bool RangeBearingDatum(const Frame& frame, const pb::RangeBearing& rb,
                         const std::string& node_id, NodeState* node,
                         std::string* error);
  // A range_bearing or location detection into `d`; *keep false when it is
  // skipped (counted by reason).
  bool FromRangeBearing(const Frame& frame, const pb::RangeBearing& rb,
                        const std::string& node_id, NodeState* node,
                        ImportedDetection* d, bool* keep, std::string* error);
  bool FromLocation(const Frame& frame, const pb::Location& location,
                    const NodeState& node, ImportedDetection* d, bool* keep,
                    std::string* error);

  const std::string& name_;
  ImportBuilder* builder_;
  SapientState* state_;
  pb::SapientMessage message_;
  std::int64_t index_ = 0;
};

bool Reader::ToEnu(const Frame& frame, const pb::Location& location,
                   const NodeState& node, const char* what,
                   Eigen::Vector3d* enu, bool* has_z, std::string* error) {
  const std::string where = std::string(what) + ": ";
  if (!location.has_x() || !location.has_y())
    return Fail(frame, where + "location without x or y", error);
  const double x = location.x(), y = location.y(), z = location.z();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    return Fail(frame, where + "location x, y or z is not finite", error);
  *has_z = location.has_z();
  GeodeticPoint point;
  point.height_m = z;
  switch (location.coordinate_system()) {
    case pb::LOCATION_COORDINATE_SYSTEM_LAT_LNG_DEG_M:
      point.lat_deg = y;
      point.lon_deg = x;
      break;
    case pb::LOCATION_COORDINATE_SYSTEM_LAT_LNG_RAD_M:
      point.lat_deg = RadToDeg(y);
      point.lon_deg = RadToDeg(x);
      break;
    case pb::LOCATION_COORDINATE_SYSTEM_UTM_M: {
      const std::string zone_text =
          location.has_utm_zone() ? location.utm_zone() : node.utm_zone;
      int zone = 0;
      bool north = true;
      if (zone_text.empty())
        return Fail(frame,
                    where +
                        "UTM location without utm_zone (and no zone in "
                        "the node's Registration)",
                    error);
      if (!ParseUtmZone(zone_text, &zone, &north))
        return Fail(frame, where + "bad UTM zone '" + zone_text + "'", error);
      if (!UtmToGeodetic(zone, north, x, y, &point))
        return Fail(frame, where + "UTM coordinates out of range", error);
      break;
    }
    default:
      return Fail(frame,
                  where + "location coordinate_system " +
                      std::to_string(location.coordinate_system()) +
                      " is not lat/lng (1, 2) or UTM (5)",
                  error);
  }
  if (std::abs(point.lat_deg) > 90.0 || std::abs(point.lon_deg) > 180.0)
    return Fail(frame, where + "latitude or longitude out of range", error);
  if (location.datum() == pb::LOCATION_DATUM_WGS84_G && !state_->geoid_warned) {
    state_->geoid_warned = true;
    builder_->log().Warn(
        "locations with a geoid (mean sea level) height are used as "
        "ellipsoidal heights: an offset common to nearby nodes, which leaves "
        "azimuths unchanged");
  }
  if (!state_->frame) {
    ImportedLog& log = builder_->log();
    if (!log.network.origin) log.network.origin = point;
    state_->frame.emplace(*log.network.origin);
  }
  *enu = state_->frame->ToEnu(point);
  return true;
}

bool Reader::Message(const Frame& frame, std::string* error) {
  index_ = builder_->next_source_index++;
  ImportedLog& log = builder_->log();
  ++log.messages;
  if (!message_.ParseFromArray(frame.payload.data(),
                               static_cast<int>(frame.payload.size()))) {
    return Fail(frame,
                "does not parse as a SapientMessage (" +
                    std::to_string(frame.payload.size()) + " bytes)",
                error);
  }
  ++state_->by_content[message_.content_case()];
  if (!message_.has_timestamp()) return Fail(frame, "no timestamp", error);
  const auto& stamp = message_.timestamp();
  // Seconds up to 2200-01-01, so that nanoseconds fit in 64 bits.
  if (stamp.seconds() < 0 || stamp.seconds() > 7258118400LL ||
      stamp.nanos() < 0 || stamp.nanos() >= 1000000000) {
    return Fail(frame, "timestamp out of range", error);
  }
  const std::int64_t unix_ns =
      stamp.seconds() * kNanosPerSecond + stamp.nanos();
  if (!state_->have_origin) {
    state_->have_origin = true;
    state_->origin_unix_ns = unix_ns;
    log.time_origin_utc = FormatUtc(unix_ns);
  }
  const double time_s =
      static_cast<double>(unix_ns - state_->origin_unix_ns) * 1e-9;
  const auto content = message_.content_case();
  if (content != pb::SapientMessage::kRegistration &&
      content != pb::SapientMessage::kStatusReport &&
      content != pb::SapientMessage::kDetectionReport) {
    return true;
  }
  if (message_.node_id().empty()) return Fail(frame, "no node_id", error);
  if (!WritableId(message_.node_id())) {
    return Fail(frame,
                "node_id holds a space, comma, quote, backslash, control or "
                "non-ASCII character",
                error);
  }
  NodeState& node = state_->nodes[message_.node_id()];
  if (content == pb::SapientMessage::kRegistration) {
    const auto& definition =
        message_.registration().status_definition().location_definition();
    if (definition.has_zone()) node.utm_zone = definition.zone();
    return true;
  }
  if (content == pb::SapientMessage::kStatusReport) {
    if (!message_.status_report().has_node_location()) return true;
    Eigen::Vector3d enu;
    bool has_z = false;
    if (!ToEnu(frame, message_.status_report().node_location(), node,
               "node_location", &enu, &has_z, error)) {
      return false;
    }
    if (!has_z) {
      log.Warn("node " + message_.node_id() +
               ": node_location without altitude; 0 m assumed");
    }
    if (!node.has_position || enu != node.position_enu_m)
      node.current_used = false;
    node.has_position = true;
    node.position_enu_m = enu;
    return true;
  }
  return Detection(frame, message_, time_s, &node, error);
}

bool Reader::NodeRadar(const Frame& frame, const std::string& node_id,
                       NodeState* node, bool* keep, std::string* error) {
  if (node->radar == -2) {
    node->radar = builder_->RadarForKey(node_id, true);
    if (node->radar < 0) {
      builder_->log().Warn("node " + node_id +
                           " is not in --network: its detections are skipped");
    }
  }
  if (node->radar < 0) {
    builder_->Skip("node not in --network");
    *keep = false;
    return true;
  }
  if (!node->has_position) {
    return Fail(frame,
                "detection of node " + node_id +
                    " before any StatusReport.node_location of that node",
                error);
  }
  return true;
}

bool Reader::RangeBearingScales(const Frame& frame, const pb::RangeBearing& rb,
                                double* angle_scale, double* range_scale,
                                std::string* error) {
  switch (rb.coordinate_system()) {
    case pb::RANGE_BEARING_COORDINATE_SYSTEM_DEGREES_M:
      *angle_scale = DegToRad(1.0), *range_scale = 1.0;
      return true;
    case pb::RANGE_BEARING_COORDINATE_SYSTEM_RADIANS_M:
      *angle_scale = 1.0, *range_scale = 1.0;
      return true;
    case pb::RANGE_BEARING_COORDINATE_SYSTEM_DEGREES_KM:
      *angle_scale = DegToRad(1.0), *range_scale = 1000.0;
      return true;
    case pb::RANGE_BEARING_COORDINATE_SYSTEM_RADIANS_KM:
      *angle_scale = 1.0, *range_scale = 1000.0;
      return true;
    default:
      return Fail(frame,
                  "range_bearing coordinate_system " +
                      std::to_string(rb.coordinate_system()) +
                      " is not one of 1-4 (degrees/radians, m/km)",
                  error);
  }
}

bool Reader::RangeBearingDatum(const Frame& frame, const pb::RangeBearing& rb,
                               const std::string& node_id, NodeState* node,
                               std::string* error) {
  const char* datum = nullptr;
  switch (rb.datum()) {
    case pb::RANGE_BEARING_DATUM_TRUE:
      datum = "true";
      break;
    case pb::RANGE_BEARING_DATUM_MAGNETIC:
      datum = "magnetic";
      break;
    case pb::RANGE_BEARING_DATUM_GRID:
      datum = "grid";
      break;
    case pb::RANGE_BEARING_DATUM_PLATFORM:
      datum = "platform";
      break;
    case pb::RANGE_BEARING_DATUM_UNSPECIFIED:
      datum = "";
      break;
    default:
      return Fail(frame,
                  "range_bearing datum " + std::to_string(rb.datum()) +
                      " is not one of 0-4",
                  error);
  }
  if (node->datum_seen && node->datum != datum) {
    return Fail(frame,
                "node " + node_id + " changes its north datum from '" +
                    node->datum + "' to '" + datum + "'",
                error);
  }
  node->datum_seen = true;
  node->datum = datum;
  return true;
}

bool Reader::FromRangeBearing(const Frame& frame, const pb::RangeBearing& rb,
                              const std::string& node_id, NodeState* node,
                              ImportedDetection* d, bool* keep,
                              std::string* error) {
  double angle_scale = 0.0, range_scale = 0.0;
  if (!RangeBearingScales(frame, rb, &angle_scale, &range_scale, error) ||
      !RangeBearingDatum(frame, rb, node_id, node, error)) {
    return false;
  }
  const double values[] = {rb.range(),         rb.azimuth(),
                           rb.elevation(),     rb.range_error(),
                           rb.azimuth_error(), rb.elevation_error()};
  for (double v : values) {
    if (!std::isfinite(v))
      return Fail(frame, "range_bearing holds a non-finite value", error);
  }
  if (!rb.has_range() || !rb.has_azimuth()) {
    builder_->Skip(rb.has_range() ? "range_bearing without azimuth"
                                  : "range_bearing without range");
    *keep = false;
    return true;
  }
  d->range_m = rb.range() * range_scale;
  d->azimuth_rad = rb.azimuth() * angle_scale;
  // measurements.csv holds ranges to 1e-6 m: a smaller one would be written
  // as 0, which calibrate refuses (a location that close is skipped).
  if (!(d->range_m >= 1e-3))
    return Fail(frame, "range_bearing.range must be at least 1 mm", error);
  if (std::abs(d->azimuth_rad) > 2.0 * kPi)
    return Fail(frame, "range_bearing.azimuth beyond +-360 degrees", error);
  if (rb.has_elevation()) {
    d->elevation_rad = rb.elevation() * angle_scale;
    if (std::abs(d->elevation_rad) > 0.5 * kPi)
      return Fail(frame, "range_bearing.elevation beyond +-90 degrees", error);
  }
  if (rb.range_error() < 0.0 || rb.azimuth_error() < 0.0 ||
      rb.elevation_error() < 0.0) {
    return Fail(frame, "range_bearing holds a negative error", error);
  }
  if (rb.has_range_error()) d->range_sigma_m = rb.range_error() * range_scale;
  if (rb.has_azimuth_error())
    d->azimuth_sigma_rad = rb.azimuth_error() * angle_scale;
  if (rb.has_elevation_error())
    d->elevation_sigma_rad = rb.elevation_error() * angle_scale;
  return true;
}

bool Reader::FromLocation(const Frame& frame, const pb::Location& location,
                          const NodeState& node, ImportedDetection* d,
                          bool* keep, std::string* error) {
  Eigen::Vector3d target;
  bool has_z = false;
  if (!ToEnu(frame, location, node, "location", &target, &has_z, error))
    return false;
  *keep = false;
  if (!has_z) {
    builder_->Skip("location without altitude");
    return true;
  }
  const Eigen::Vector3d relative = target - node.position_enu_m;
  d->range_m = relative.norm();
  if (d->range_m < 1e-3) {
    builder_->Skip("location at the node itself");
    return true;
  }
  d->azimuth_rad = WrapToTwoPi(std::atan2(relative.x(), relative.y()));
  d->elevation_rad = std::atan2(relative.z(), relative.head<2>().norm());
  d->from_location = true;
  *keep = true;
  return true;
}

bool Reader::Detection(const Frame& frame, const pb::SapientMessage& message,
                       double time_s, NodeState* node_state,
                       std::string* error) {
  NodeState& node = *node_state;
  bool keep = true;
  if (!NodeRadar(frame, message.node_id(), &node, &keep, error)) return false;
  if (!keep) return true;
  const pb::DetectionReport& report = message.detection_report();
  ImportedDetection d;
  d.time_s = time_s;
  d.radar = node.radar;
  if (!WritableId(report.object_id())) {
    return Fail(frame,
                "object_id holds a space, comma, quote, backslash, control or "
                "non-ASCII character",
                error);
  }
  if (!report.object_id().empty()) {
    if (report.object_id() != node.last_object_id || node.last_track < 0) {
      node.last_object_id = report.object_id();
      node.last_track = builder_->TrackIndex(report.object_id());
    }
    d.track = node.last_track;
  }
  d.source_index = index_;
  if (report.has_range_bearing()) {
    if (!FromRangeBearing(frame, report.range_bearing(), message.node_id(),
                          &node, &d, &keep, error)) {
      return false;
    }
  } else if (report.has_location()) {
    if (!FromLocation(frame, report.location(), node, &d, &keep, error))
      return false;
  } else {
    builder_->Skip("neither range_bearing nor location");
    return true;
  }
  if (!keep) return true;
  // measurements.csv's limit, so that calibrate reads what import writes
  // (a range in km can also overflow to infinity here).
  if (!(d.range_m <= limits::kMaxRangeM)) {
    return Fail(frame,
                "range beyond 1,000 km, the limit of measurements.csv "
                "(core/limits.h)",
                error);
  }
  if (builder_->OutsideWindow(time_s)) return true;
  if (!node.current_used) {
    node.used.emplace_back(node.position_enu_m, 0);
    node.current_used = true;
  }
  ++node.used.back().second;
  builder_->Add(d);
  return true;
}

// The reader's state of one import, kept in the builder across its files.
SapientState& StateOf(ImportBuilder* builder) {
  if (!builder->format_state)
    builder->format_state = std::make_shared<SapientState>();
  return *static_cast<SapientState*>(builder->format_state.get());
}

std::string Metres(double value) { return FixedText(value, 1) + " m"; }

bool ParseImpl(std::string_view bytes, const std::string& name,
               SapientFraming framing, ImportBuilder* builder,
               std::string* error, SapientFraming* framing_used,
               const std::function<void(std::size_t)>& consumed) {
  if (bytes.empty()) {
    *error = OffsetError(name, 0, "empty file");
    return false;
  }
  if (framing == SapientFraming::kAuto &&
      !DetectFraming(bytes, name, &framing, error)) {
    return false;
  }
  if (framing_used != nullptr) *framing_used = framing;
  Reader reader(name, builder, &StateOf(builder));
  std::size_t at = 0;
  std::size_t reported = 0;
  while (at < bytes.size()) {
    Frame frame;
    std::string reason;
    const std::size_t offset = at;
    if (!NextFrame(bytes, framing, &at, &frame, &reason)) {
      *error = OffsetError(name, offset, reason);
      return false;
    }
    if (!reader.Message(frame, error)) return false;
    if (consumed && at - reported >= (8u << 20)) {
      consumed(at);
      reported = at;
    }
  }
  return true;
}

}  // namespace

bool ParseSapientFraming(const std::string& name, SapientFraming* framing) {
  if (name == "auto") {
    *framing = SapientFraming::kAuto;
  } else if (name == "prefix32le") {
    *framing = SapientFraming::kPrefix32Le;
  } else if (name == "varint") {
    *framing = SapientFraming::kVarint;
  } else {
    return false;
  }
  return true;
}

const char* SapientFramingName(SapientFraming framing) {
  switch (framing) {
    case SapientFraming::kAuto:
      return "auto";
    case SapientFraming::kPrefix32Le:
      return "prefix32le";
    case SapientFraming::kVarint:
      return "varint";
  }
  return "auto";
}

bool ParseSapient(std::string_view bytes, const std::string& name,
                  SapientFraming framing, ImportBuilder* builder,
                  std::string* error, SapientFraming* framing_used) {
  return ParseImpl(bytes, name, framing, builder, error, framing_used, {});
}

bool ReadSapientFile(const std::string& path, SapientFraming framing,
                     ImportBuilder* builder, std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) {
    *error = InputError(path, 0,
                        std::string("cannot open: ") + std::strerror(errno));
    return false;
  }
  struct stat info;
  if (::fstat(fd, &info) != 0) {
    ::close(fd);
    *error = InputError(path, 0,
                        std::string("cannot stat: ") + std::strerror(errno));
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    ::close(fd);
    *error = InputError(path, 0,
                        S_ISDIR(info.st_mode) ? "is a directory, not a file"
                                              : "not a regular file");
    return false;
  }
  const std::size_t size = static_cast<std::size_t>(info.st_size);
  if (size == 0) {
    ::close(fd);
    *error = OffsetError(path, 0, "empty file");
    return false;
  }
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) {
    *error =
        InputError(path, 0, std::string("cannot map: ") + std::strerror(errno));
    return false;
  }
  ::madvise(map, size, MADV_SEQUENTIAL);
  const long page = ::sysconf(_SC_PAGESIZE);
  // Drop the pages already read: a clean file-backed page costs no RSS once
  // released, so a long log does not stay resident.
  auto release = [&](std::size_t consumed) {
    const std::size_t end = consumed / page * page;
    if (end > 0) ::madvise(map, end, MADV_DONTNEED);
  };
  SapientFraming used = framing;
  const bool ok =
      ParseImpl(std::string_view(static_cast<const char*>(map), size), path,
                framing, builder, error, &used, release);
  ::munmap(map, size);
  if (ok) {
    builder->log().inputs.push_back(path + " (" + std::to_string(size) +
                                    " bytes, framing " +
                                    SapientFramingName(used) + ")");
  }
  return ok;
}

namespace {

// The mean of the positions a node's detections used, about the first so
// that a node that never moves keeps its position exactly; `motion_m` is the
// largest distance of one of them from the mean.
Eigen::Vector3d MeanUsedPosition(const NodeState& node, double* motion_m) {
  const Eigen::Vector3d first = node.used.front().first;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::int64_t count = 0;
  for (const auto& [position, n] : node.used) {
    offset += static_cast<double>(n) * (position - first);
    count += n;
  }
  const Eigen::Vector3d mean = first + offset / static_cast<double>(count);
  *motion_m = 0.0;
  for (const auto& used : node.used)
    *motion_m = std::max(*motion_m, (used.first - mean).norm());
  return mean;
}

// What a north datum other than true or grid means for the bias estimated.
void WarnAboutDatum(const RadarSite& site, bool moved, ImportedLog* log) {
  if (site.north_datum == "platform") {
    log->Warn("radar " + site.id +
              ": north datum is the platform heading; the bias estimated is "
              "the heading's error and holds only while the heading stays as "
              "it was" +
              (moved ? std::string(" (the node moved, so its heading may have "
                                   "changed)")
                     : std::string()));
  } else if (site.north_datum == "magnetic") {
    log->Warn("radar " + site.id +
              ": north datum is magnetic; the bias estimated includes the "
              "magnetic declination at the node");
  }
}

// A node's key, datum and mean position into its radar, with warnings.
void FinishNode(const std::string& node_id, const NodeState& node,
                const ImportOptions& options, int given, ImportedLog* log) {
  RadarSite& site = log->network.radars[node.radar];
  ImportedRadar& imported = log->radars[node.radar];
  imported.source_key = node_id;
  if (site.id != node_id) site.sapient_node_id = node_id;
  if (node.datum_seen && !node.datum.empty()) {
    if (!site.north_datum.empty() && site.north_datum != node.datum) {
      log->Warn("radar " + site.id + ": --network says north_datum '" +
                site.north_datum + "' but the log's range_bearing datum is '" +
                node.datum + "'; the log's is used");
    }
    site.north_datum = node.datum;
  }
  if (node.used.empty()) return;
  double motion = 0.0;
  const Eigen::Vector3d mean = MeanUsedPosition(node, &motion);
  // --network positions compare only in the frame of its own origin.
  if (node.radar < given && options.network->origin) {
    const double moved = (site.position_enu_m - mean).norm();
    if (moved > options.max_node_motion_m) {
      log->Warn("radar " + site.id + ": the log puts the node " +
                Metres(moved) +
                " from its --network position; the log's position is used");
    }
  }
  site.position_enu_m = mean;
  imported.max_motion_m = motion;
  imported.position_reports = static_cast<std::int64_t>(node.used.size());
  if (motion > options.max_node_motion_m) {
    log->Warn("radar " + site.id + " (node " + node_id + ") moved up to " +
              Metres(motion) +
              " from its mean position during the flight "
              "(threshold " +
              Metres(options.max_node_motion_m) +
              "); network.json holds the mean, so its ranges carry the motion");
  }
  WarnAboutDatum(site, motion > options.max_node_motion_m, log);
}

}  // namespace

bool FinishSapient(ImportBuilder* builder, ImportedLog* out,
                   std::string* error) {
  SapientState& state = StateOf(builder);
  ImportedLog& log = builder->log();
  const ImportOptions& options = builder->options();
  const int given =
      options.network ? static_cast<int>(options.network->radars.size()) : 0;
  for (const auto& [node_id, node] : state.nodes) {
    if (node.radar >= 0) FinishNode(node_id, node, options, given, &log);
  }
  log.time_origin_rule =
      "time_s = SapientMessage.timestamp - the first message's timestamp";
  log.notes = {
      "framing: 4-byte little-endian length prefix (BSI Flex 335 v2 TCP) or "
      "varint length-delimited",
      "a detection's time is its SapientMessage.timestamp (a BSI Flex 335 v2.0 "
      "DetectionReport has no time of its own)",
      "range_bearing units per coordinate_system (degrees or radians, m or "
      "km); azimuth from the node's north per datum; errors as given",
      "radar positions: StatusReport.node_location (WGS-84 lat/lng, or UTM "
      "with utm_zone or the Registration's zone), the latest before each "
      "detection; network.json holds the mean over the detections kept",
      "Location-only detections become range/azimuth/elevation from the "
      "node's position (from_location = 1); they carry the node's north "
      "error just the same",
      "ENU origin: --network's origin, else the first node location read"};
  for (int c = 0; c < 16; ++c) {
    if (state.by_content[c] > 0) {
      log.messages_by_type[ContentName(
          static_cast<pb::SapientMessage::ContentCase>(c))] +=
          state.by_content[c];
    }
  }
  state.nodes.clear();
  return builder->Finish(out, error);
}

bool ImportSapient(const std::vector<std::string>& paths,
                   SapientFraming framing, const ImportOptions& options,
                   ImportedLog* log, std::string* error) {
  ImportBuilder builder(options, "sapient");
  for (const std::string& path : paths) {
    if (!ReadSapientFile(path, framing, &builder, error)) return false;
  }
  return FinishSapient(&builder, log, error);
}

namespace {

std::uint64_t Mix(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::uint64_t HashName(const std::string& name) {
  std::uint64_t h = 0xCBF29CE484222325ull;  // FNV-1a
  for (unsigned char c : name) h = (h ^ c) * 0x100000001B3ull;
  return Mix(h);
}

void AppendFrame(const std::string& message, SapientFraming framing,
                 std::string* out) {
  std::uint32_t length = static_cast<std::uint32_t>(message.size());
  if (framing == SapientFraming::kVarint) {
    while (length >= 0x80) {
      out->push_back(static_cast<char>((length & 0x7F) | 0x80));
      length >>= 7;
    }
    out->push_back(static_cast<char>(length));
  } else {
    for (int i = 0; i < 4; ++i)
      out->push_back(static_cast<char>((length >> (8 * i)) & 0xFF));
  }
  out->append(message);
}

pb::RangeBearingDatum DatumOf(const std::string& datum) {
  if (datum == "magnetic") return pb::RANGE_BEARING_DATUM_MAGNETIC;
  if (datum == "grid") return pb::RANGE_BEARING_DATUM_GRID;
  if (datum == "platform") return pb::RANGE_BEARING_DATUM_PLATFORM;
  return pb::RANGE_BEARING_DATUM_TRUE;
}

}  // namespace

std::string SapientUuidFor(const std::string& name) {
  const std::uint64_t hi = HashName(name), lo = Mix(hi ^ 0x5A5A5A5A5A5A5A5Aull);
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%08x-%04x-4%03x-%04x-%012llx",
                static_cast<unsigned>(hi >> 32),
                static_cast<unsigned>((hi >> 16) & 0xFFFF),
                static_cast<unsigned>(hi & 0x0FFF),
                static_cast<unsigned>(0x8000 | ((lo >> 48) & 0x3FFF)),
                static_cast<unsigned long long>(lo & 0xFFFFFFFFFFFFull));
  return buffer;
}

std::string SapientUlidFor(std::int64_t unix_ms, const std::string& name,
                           std::uint64_t counter) {
  // 48-bit time and 80 bits of "randomness", 26 Crockford base-32 digits.
  static const char kDigits[] = "0123456789ABCDEFGHJKMNPQRSTVWXYZ";
  const std::uint64_t random = Mix(HashName(name) + counter);
  unsigned char bytes[16];
  for (int i = 0; i < 6; ++i)
    bytes[i] = static_cast<unsigned char>(unix_ms >> (8 * (5 - i)));
  bytes[6] = static_cast<unsigned char>(counter >> 8);
  bytes[7] = static_cast<unsigned char>(counter);
  for (int i = 0; i < 8; ++i)
    bytes[8 + i] = static_cast<unsigned char>(random >> (8 * (7 - i)));
  std::string ulid(26, '0');
  for (int i = 0; i < 26; ++i) {
    // Digit i holds bits [130 - 5 (i + 1), 130 - 5 i) of the 128-bit value.
    const int high_bit = 130 - 5 * i - 1;  // bit index, 127 = MSB
    int value = 0;
    for (int b = 0; b < 5; ++b) {
      const int bit = high_bit - b;
      if (bit > 127 || bit < 0) continue;
      const int byte = 15 - bit / 8;
      value |= ((bytes[byte] >> (bit % 8)) & 1) << (4 - b);
    }
    ulid[i] = kDigits[value];
  }
  return ulid;
}

namespace {

// Writes one flight as a SAPIENT stream: a Registration per node, then the
// nodes' StatusReports every status_interval_s, interleaved in time with a
// DetectionReport per measurement.
class SapientWriter {
 public:
  SapientWriter(const FlightLog& log, const SapientWriteOptions& options)
      : log_(log), options_(options), frame_(options.origin) {
    const int radars = static_cast<int>(log.network.radars.size());
    node_ids_ = options.node_ids;
    object_ids_ = options.object_ids;
    node_ids_.resize(radars);
    object_ids_.resize(radars);
    for (int r = 0; r < radars; ++r) {
      const std::string& id = log.network.radars[r].id;
      if (node_ids_[r].empty()) node_ids_[r] = SapientUuidFor("node " + id);
      if (object_ids_[r].empty())
        object_ids_[r] =
            SapientUlidFor(options.start_unix_ns / 1000000, "object " + id, 0);
    }
    out_.reserve(log.measurements.size() * 170 + 4096);
  }

  std::string Write() {
    double first_s = 0.0;
    for (const Measurement& m : log_.measurements) {
      first_s = std::min(first_s, m.time_s);
    }
    const double start_s = std::floor(first_s);
    Registrations(start_s);
    double next_status_s = start_s;
    for (const Measurement& m : log_.measurements) {
      while (next_status_s <= m.time_s) {
        StatusReports(next_status_s);
        next_status_s += options_.status_interval_s;
      }
      DetectionReport(m);
    }
    return std::move(out_);
  }

 private:
  // Times at 1 us, the resolution of measurements.csv.
  std::int64_t UnixNs(double time_s) const {
    return options_.start_unix_ns +
           static_cast<std::int64_t>(std::llround(time_s * 1e6)) * 1000;
  }

  // Stamps, addresses and frames `message_`.
  void Emit(std::int64_t ns, int radar) {
    google::protobuf::Timestamp* stamp = message_.mutable_timestamp();
    stamp->set_seconds(ns / kNanosPerSecond);
    stamp->set_nanos(static_cast<int>(ns % kNanosPerSecond));
    message_.set_node_id(node_ids_[radar]);
    buffer_.clear();
    message_.SerializeToString(&buffer_);
    AppendFrame(buffer_, options_.framing, &out_);
  }

  void Registrations(double time_s) {
    for (int r = 0; r < static_cast<int>(node_ids_.size()); ++r) {
      message_.Clear();
      pb::Registration::LocationType* type =
          message_.mutable_registration()
              ->mutable_status_definition()
              ->mutable_location_definition();
      type->set_location_units(pb::LOCATION_COORDINATE_SYSTEM_LAT_LNG_DEG_M);
      Emit(UnixNs(time_s), r);
    }
  }

  void StatusReports(double time_s) {
    const std::int64_t ns = UnixNs(time_s);
    for (int r = 0; r < static_cast<int>(node_ids_.size()); ++r) {
      message_.Clear();
      pb::StatusReport* report = message_.mutable_status_report();
      report->set_report_id(
          SapientUlidFor(ns / 1000000, node_ids_[r], ++reports_));
      const GeodeticPoint point =
          frame_.ToGeodetic(log_.network.radars[r].position_enu_m);
      pb::Location* location = report->mutable_node_location();
      location->set_x(point.lon_deg);
      location->set_y(point.lat_deg);
      location->set_z(point.height_m);
      location->set_coordinate_system(
          pb::LOCATION_COORDINATE_SYSTEM_LAT_LNG_DEG_M);
      location->set_datum(pb::LOCATION_DATUM_WGS84_E);
      Emit(ns, r);
    }
  }

  void DetectionReport(const Measurement& m) {
    const RadarSite& site = log_.network.radars[m.radar];
    const std::int64_t ns = UnixNs(m.time_s);
    message_.Clear();
    pb::DetectionReport* report = message_.mutable_detection_report();
    report->set_report_id(
        SapientUlidFor(ns / 1000000, node_ids_[m.radar], ++reports_));
    // A row's own track (a scene's, numbered per radar) gets an object id of
    // its own; rows without one share the radar's.
    report->set_object_id(
        m.track_id.empty()
            ? object_ids_[m.radar]
            : SapientUlidFor(options_.start_unix_ns / 1000000,
                             "object " + site.id + " track " + m.track_id, 0));
    pb::RangeBearing* rb = report->mutable_range_bearing();
    rb->set_range(m.range_m);
    rb->set_azimuth(RadToDeg(m.azimuth_rad));
    if (m.HasElevation()) rb->set_elevation(RadToDeg(m.elevation_rad));
    if (!std::isnan(site.range_sigma_m))
      rb->set_range_error(site.range_sigma_m);
    if (!std::isnan(site.azimuth_sigma_rad))
      rb->set_azimuth_error(RadToDeg(site.azimuth_sigma_rad));
    if (m.HasElevation() && !std::isnan(site.elevation_sigma_rad))
      rb->set_elevation_error(RadToDeg(site.elevation_sigma_rad));
    rb->set_coordinate_system(pb::RANGE_BEARING_COORDINATE_SYSTEM_DEGREES_M);
    rb->set_datum(DatumOf(site.north_datum));
    Emit(ns, m.radar);
  }

  const FlightLog& log_;
  const SapientWriteOptions& options_;
  const LocalFrame frame_;
  std::vector<std::string> node_ids_, object_ids_;
  std::string out_, buffer_;
  pb::SapientMessage message_;
  std::uint64_t reports_ = 0;
};

}  // namespace

std::string SapientLogFromFlight(const FlightLog& log,
                                 const SapientWriteOptions& options) {
  return SapientWriter(log, options).Write();
}

}  // namespace radarcal
