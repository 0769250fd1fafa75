// CAT048 decoding by the UAP's length rules, the import of its records into
// our measurements, and the simulator's writer.
#include "radarcal/io/asterix048.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/pcap.h"
#include "radarcal/io/utc_time.h"

namespace radarcal {
namespace {

std::string At(const std::string& name, std::size_t offset,
               const std::string& reason) {
  return name + ":" + std::to_string(offset) + ": " + reason;
}

// How the length of a UAP item is found.
enum class Rule {
  kFixed,
  kExtended,
  kRepetitive,
  kExplicit,
  kCompound130,
  kCompound120
};

struct UapItem {
  const char* name;
  Rule rule;
  int size;  // fixed: octets; repetitive: octets per repetition
};

// CAT048's UAP, FRN 1..28.
constexpr UapItem kUap[28] = {
    {"I048/010", Rule::kFixed, 2},       {"I048/140", Rule::kFixed, 3},
    {"I048/020", Rule::kExtended, 1},    {"I048/040", Rule::kFixed, 4},
    {"I048/070", Rule::kFixed, 2},       {"I048/090", Rule::kFixed, 2},
    {"I048/130", Rule::kCompound130, 0}, {"I048/220", Rule::kFixed, 3},
    {"I048/240", Rule::kFixed, 6},       {"I048/250", Rule::kRepetitive, 8},
    {"I048/161", Rule::kFixed, 2},       {"I048/042", Rule::kFixed, 4},
    {"I048/200", Rule::kFixed, 4},       {"I048/170", Rule::kExtended, 1},
    {"I048/210", Rule::kFixed, 4},       {"I048/030", Rule::kExtended, 1},
    {"I048/080", Rule::kFixed, 2},       {"I048/100", Rule::kFixed, 4},
    {"I048/110", Rule::kFixed, 2},       {"I048/120", Rule::kCompound120, 0},
    {"I048/230", Rule::kFixed, 2},       {"I048/260", Rule::kFixed, 7},
    {"I048/055", Rule::kFixed, 1},       {"I048/050", Rule::kFixed, 2},
    {"I048/065", Rule::kFixed, 1},       {"I048/060", Rule::kFixed, 2},
    {"SP", Rule::kExplicit, 0},          {"RE", Rule::kExplicit, 0},
};

// Length of the item starting at `p` with `left` octets before the record's
// block ends; 0 with a reason when it does not fit or is malformed.
std::size_t ItemLength(const UapItem& item, const unsigned char* p,
                       std::size_t left, std::string* reason) {
  auto need = [&](std::size_t n) {
    if (n <= left) return true;
    *reason = std::string(item.name) + " runs past the end of its data block";
    return false;
  };
  switch (item.rule) {
    case Rule::kFixed:
      return need(item.size) ? item.size : 0;
    case Rule::kExtended: {
      std::size_t n = 0;
      do {
        if (!need(n + 1)) return 0;
      } while (p[n++] & 1);
      return n;
    }
    case Rule::kRepetitive: {
      if (!need(1)) return 0;
      const std::size_t n = 1 + std::size_t{p[0]} * item.size;
      return need(n) ? n : 0;
    }
    case Rule::kExplicit: {
      if (!need(1)) return 0;
      if (p[0] == 0) {
        *reason = std::string(item.name) + " has length 0 (it counts itself)";
        return 0;
      }
      return need(p[0]) ? p[0] : 0;
    }
    case Rule::kCompound130: {
      // Primary subfield: 7 one-octet subfields (SRL .. APD), then FX.
      if (!need(1)) return 0;
      if (p[0] & 1) {
        *reason = "I048/130 announces subfields beyond its seven";
        return 0;
      }
      std::size_t n = 1;
      for (int bit = 7; bit >= 1; --bit) n += (p[0] >> bit) & 1;
      return need(n) ? n : 0;
    }
    case Rule::kCompound120: {
      // Primary subfield: CAL (2 octets), RDS (repetitive, 6 octets each).
      if (!need(1)) return 0;
      if (p[0] & 1) {
        *reason = "I048/120 announces subfields beyond its two";
        return 0;
      }
      std::size_t n = 1;
      if (p[0] & 0x80) n += 2;
      if (p[0] & 0x40) {
        if (!need(n + 1)) return 0;
        n += 1 + std::size_t{p[n]} * 6;
      }
      return need(n) ? n : 0;
    }
  }
  return 0;
}

// One record at `p` (`left` octets to the block's end); its length, or 0.
std::size_t DecodeRecord(const unsigned char* p, std::size_t left,
                         Cat048Record* record, std::string* reason) {
  bool present[28] = {};
  std::size_t n = 0;  // FSPEC octets
  bool any = false;
  while (true) {
    if (n == 4) {
      *reason = "wrong FSPEC: longer than the 4 octets of CAT048's 28 items";
      return 0;
    }
    if (n == left) {
      *reason = "FSPEC runs past the end of its data block";
      return 0;
    }
    const unsigned char octet = p[n];
    for (int bit = 7; bit >= 1; --bit) {
      if (octet >> bit & 1) {
        present[7 * n + (7 - bit)] = true;
        any = true;
      }
    }
    ++n;
    if (!(octet & 1)) break;
  }
  if (!any) {
    *reason = "wrong FSPEC: no item present";
    return 0;
  }
  for (int frn = 0; frn < 28; ++frn) {
    if (!present[frn]) continue;
    const unsigned char* item = p + n;
    const std::size_t length = ItemLength(kUap[frn], item, left - n, reason);
    if (length == 0) return 0;
    switch (frn) {
      case 0:  // I048/010
        record->has_source = true;
        record->sac = item[0];
        record->sic = item[1];
        break;
      case 1:  // I048/140
        record->has_time = true;
        record->time_of_day = std::uint32_t{item[0]} << 16 |
                              std::uint32_t{item[1]} << 8 | item[2];
        break;
      case 3:  // I048/040
        record->has_position = true;
        record->rho = std::uint32_t{item[0]} << 8 | item[1];
        record->theta = std::uint32_t{item[2]} << 8 | item[3];
        break;
      case 10:  // I048/161
        record->has_track = true;
        record->track_number = (item[0] & 0x0F) << 8 | item[1];
        break;
      case 18: {  // I048/110
        record->has_height = true;
        int raw = (item[0] & 0x3F) << 8 | item[1];
        if (raw & 0x2000) raw -= 0x4000;
        record->height = raw;
        break;
      }
      default:
        break;
    }
    n += length;
  }
  return n;
}

}  // namespace

bool DecodeAsterixBlocks(
    std::string_view bytes, std::size_t base_offset, const std::string& name,
    const std::function<bool(const Cat048Record&, std::string*)>& on_record,
    AsterixCounts* counts, std::string* error) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t at = 0;
  while (at < bytes.size()) {
    const std::size_t block = at;
    if (bytes.size() - at < 3) {
      *error = At(name, base_offset + block,
                  "truncated data block header: " +
                      std::to_string(bytes.size() - at) + " of 3 octets");
      return false;
    }
    const int category = data[at];
    const std::size_t length = std::size_t{data[at + 1]} << 8 | data[at + 2];
    if (length < 3) {
      *error = At(name, base_offset + block,
                  "data block LEN " + std::to_string(length) +
                      " is smaller than its 3-octet header");
      return false;
    }
    if (length > bytes.size() - at) {
      *error = At(name, base_offset + block,
                  "data block LEN " + std::to_string(length) +
                      " runs past the end (" +
                      std::to_string(bytes.size() - at) + " octets left)");
      return false;
    }
    ++counts->blocks;
    const std::size_t end = at + length;
    if (category == 34) {
      ++counts->cat034_blocks;
      at = end;
      continue;
    }
    if (category != 48) {
      *error = At(name, base_offset + block,
                  "unknown ASTERIX category " + std::to_string(category) +
                      " (only 048 is read, 034 skipped)");
      return false;
    }
    at += 3;
    while (at < end) {
      Cat048Record record;
      record.offset = base_offset + at;
      std::string reason;
      const std::size_t n = DecodeRecord(data + at, end - at, &record, &reason);
      if (n == 0) {
        *error = At(name, base_offset + at, reason);
        return false;
      }
      ++counts->records;
      if (!on_record(record, error)) return false;
      at += n;
    }
  }
  return true;
}

std::string EncodeCat048Record(const Cat048Record& r) {
  unsigned char fspec[4] = {};
  auto set = [&](int frn) {  // 1-based
    const int i = (frn - 1) / 7;
    fspec[i] |= 1 << (7 - (frn - 1) % 7);
  };
  if (r.has_source) set(1);
  if (r.has_time) set(2);
  set(3);  // I048/020
  if (r.has_position) set(4);
  if (r.has_track) set(11);
  set(14);  // I048/170
  if (r.has_height) set(19);
  int last = 0;
  for (int i = 0; i < 4; ++i)
    if (fspec[i]) last = i;
  std::string out;
  for (int i = 0; i <= last; ++i)
    out.push_back(static_cast<char>(fspec[i] | (i < last ? 1 : 0)));
  auto put = [&](std::uint32_t value, int octets) {
    for (int i = octets - 1; i >= 0; --i)
      out.push_back(static_cast<char>((value >> (8 * i)) & 0xFF));
  };
  if (r.has_source) put(static_cast<std::uint32_t>(r.sac << 8 | r.sic), 2);
  if (r.has_time) put(r.time_of_day, 3);
  put(0x20, 1);  // I048/020: TYP = single PSR detection, no extension
  if (r.has_position) put(r.rho << 16 | r.theta, 4);
  if (r.has_track) put(static_cast<std::uint32_t>(r.track_number & 0x0FFF), 2);
  put(0x0100, 2);  // I048/170: first octet with FX, second without
  if (r.has_height) put(static_cast<std::uint32_t>(r.height) & 0x3FFF, 2);
  return out;
}

std::string Cat048DataBlock(const std::string& records) {
  const std::size_t length = records.size() + 3;
  std::string out;
  out.push_back(static_cast<char>(48));
  out.push_back(static_cast<char>(length >> 8));
  out.push_back(static_cast<char>(length & 0xFF));
  return out + records;
}

namespace {

// What the reader keeps across the inputs of one import.
struct AsterixState {
  bool have_origin = false;
  double origin_tod_s = 0.0;  // time of day of time_s = 0
  double last_tod_s = 0.0;    // unwrapped, of the previous record
  bool have_capture_day = false;
  std::int64_t origin_unix_ns = 0;  // from a pcap capture time
  AsterixCounts counts;
};

AsterixState& StateOf(ImportBuilder* builder) {
  if (!builder->format_state)
    builder->format_state = std::make_shared<AsterixState>();
  return *static_cast<AsterixState*>(builder->format_state.get());
}

// The first timed record fixes time_s = 0 and the log's UTC time origin.
void SetTimeOrigin(const Cat048Record& r, double tod_s,
                   const std::int64_t* capture_ns, AsterixState* state,
                   ImportedLog* log) {
  state->have_origin = true;
  state->origin_tod_s = tod_s;
  state->last_tod_s = tod_s;
  const std::int64_t tod_ns =
      static_cast<std::int64_t>(r.time_of_day) * kNanosPerSecond / 128;
  if (capture_ns != nullptr) {
    // The capture's clock gives the date: the midnight nearest to make the
    // record's time of day agree with it.
    std::int64_t day = *capture_ns / (kSecondsPerDay * kNanosPerSecond);
    const std::int64_t capture_tod =
        *capture_ns - day * kSecondsPerDay * kNanosPerSecond;
    if (tod_ns - capture_tod > kSecondsPerDay * kNanosPerSecond / 2) --day;
    if (capture_tod - tod_ns > kSecondsPerDay * kNanosPerSecond / 2) ++day;
    log->time_origin_utc =
        FormatUtc(day * kSecondsPerDay * kNanosPerSecond + tod_ns);
    log->time_origin_rule =
        "time_s = I048/140 time of day - the first record's, unwrapped at "
        "midnight; the date is the pcap capture's";
  } else {
    log->time_origin_utc = FormatTimeOfDay(tod_ns);
    log->time_origin_rule =
        "time_s = I048/140 time of day - the first record's, unwrapped at "
        "midnight; CAT048 carries no date, so the origin is a UTC time of "
        "day";
  }
}

// time_s of a time of day. Midnight: a time of day more than 12 h before the
// previous record's is on the next day (and 12 h after, on the day before).
double UnwrappedTime(double tod_s, AsterixState* state) {
  while (tod_s < state->last_tod_s - 43200.0) tod_s += 86400.0;
  while (tod_s > state->last_tod_s + 43200.0) tod_s -= 86400.0;
  state->last_tod_s = tod_s;
  return tod_s - state->origin_tod_s;
}

// The record's range, azimuth, elevation and track into `d`; false with the
// builder's skip reason counted when the record cannot be a detection.
bool FillDetection(const Cat048Record& r, int radar, ImportBuilder* builder,
                   ImportedDetection* d) {
  if (!r.has_position) {
    builder->Skip("no I048/040 measured position");
    return false;
  }
  if (r.rho == 0) {
    builder->Skip("zero range (RHO = 0)");
    return false;
  }
  const ImportedLog& log = builder->log();
  d->radar = radar;
  d->range_m = r.rho * kRhoLsbM;
  d->azimuth_rad = DegToRad(r.theta * kThetaLsbDeg);
  if (r.has_height) {
    const double origin_height =
        log.network.origin ? log.network.origin->height_m : 0.0;
    const double rise = r.height * kHeightLsbM - origin_height -
                        log.network.radars[radar].position_enu_m.z();
    if (std::abs(rise) >= d->range_m) {
      builder->Skip("I048/110 height difference exceeds the slant range");
      return false;
    }
    d->elevation_rad = std::asin(rise / d->range_m);
  }
  if (r.has_track)
    d->track = builder->TrackIndex(std::to_string(r.track_number));
  return true;
}

bool Record(const Cat048Record& r, const std::string& name,
            const std::int64_t* capture_ns, ImportBuilder* builder,
            std::string* error) {
  AsterixState& state = StateOf(builder);
  ImportedLog& log = builder->log();
  const std::int64_t index = builder->next_source_index++;
  ++log.messages;
  ++log.messages_by_type["cat048_record"];
  if (!r.has_source) {
    builder->Skip("no I048/010 data source");
    return true;
  }
  const std::string key = std::to_string(r.sac) + "/" + std::to_string(r.sic);
  const int radar = builder->RadarForKey(key, false);
  if (radar < 0) {
    log.Warn("SAC/SIC " + key +
             " is not in --network (asterix_sac_sic): its records are "
             "skipped");
    builder->Skip("SAC/SIC not in --network");
    return true;
  }
  if (!r.has_time) {
    builder->Skip("no I048/140 time of day");
    return true;
  }
  if (r.time_of_day >= 86400u * 128u) {
    *error = At(name, r.offset,
                "I048/140 time of day " + std::to_string(r.time_of_day) +
                    "/128 s is not below 24 h");
    return false;
  }
  const double tod_s = r.time_of_day * kTimeOfDayLsbS;
  if (!state.have_origin) SetTimeOrigin(r, tod_s, capture_ns, &state, &log);
  ImportedDetection d;
  d.time_s = UnwrappedTime(tod_s, &state);
  if (!FillDetection(r, radar, builder, &d)) return true;
  d.source_index = index;
  if (builder->OutsideWindow(d.time_s)) return true;
  builder->Add(d);
  return true;
}

}  // namespace

bool ParseAsterix048(std::string_view bytes, const std::string& name,
                     ImportBuilder* builder, std::string* error) {
  if (bytes.empty()) {
    *error = At(name, 0, "empty file");
    return false;
  }
  AsterixState& state = StateOf(builder);
  if (!LooksLikePcap(bytes)) {
    return DecodeAsterixBlocks(
        bytes, 0, name,
        [&](const Cat048Record& r, std::string* e) {
          return Record(r, name, nullptr, builder, e);
        },
        &state.counts, error);
  }
  ImportedLog& log = builder->log();
  const int port = builder->options().udp_port;
  std::int64_t packets = 0;
  const bool ok = ParsePcap(
      bytes, name,
      [&](const UdpDatagram& datagram, std::string* e) {
        if (port != 0 && datagram.destination_port != port) {
          builder->Skip("pcap: UDP datagram not to --udp_port");
          return true;
        }
        const std::int64_t capture = datagram.unix_ns;
        return DecodeAsterixBlocks(
            datagram.payload, datagram.payload_offset, name,
            [&](const Cat048Record& r, std::string* e2) {
              return Record(r, name, &capture, builder, e2);
            },
            &state.counts, e);
      },
      &log.skipped_by_reason, &packets, error);
  log.messages_by_type["pcap_packet"] += packets;
  return ok;
}

bool ReadAsterix048File(const std::string& path, ImportBuilder* builder,
                        std::string* error) {
  std::string content;
  if (!ReadFileToString(path, &content, error)) return false;
  if (!ParseAsterix048(content, path, builder, error)) return false;
  builder->log().inputs.push_back(
      path + " (" + std::to_string(content.size()) + " bytes, " +
      (LooksLikePcap(content) ? "pcap" : "raw data blocks") + ")");
  return true;
}

bool FinishAsterix048(ImportBuilder* builder, ImportedLog* out,
                      std::string* error) {
  AsterixState& state = StateOf(builder);
  ImportedLog& log = builder->log();
  log.messages_by_type["data_block"] = state.counts.blocks;
  if (state.counts.cat034_blocks > 0)
    log.messages_by_type["cat034_block (skipped)"] = state.counts.cat034_blocks;
  const double rho_q_m = kRhoLsbM / std::sqrt(12.0);
  const double theta_q_rad = DegToRad(kThetaLsbDeg) / std::sqrt(12.0);
  for (RadarSite& site : log.network.radars) {
    if (!std::isnan(site.range_sigma_m))
      site.range_sigma_m = std::hypot(site.range_sigma_m, rho_q_m);
    if (!std::isnan(site.azimuth_sigma_rad))
      site.azimuth_sigma_rad = std::hypot(site.azimuth_sigma_rad, theta_q_rad);
  }
  const std::string note =
      "quantisation: RHO LSB 1/256 NM = " + FixedText(kRhoLsbM, 6) +
      " m (uniform, " + FixedText(rho_q_m, 4) +
      " m RMS), THETA LSB 360/65536 = " + FixedText(kThetaLsbDeg, 10) +
      " deg (" + FixedText(RadToDeg(theta_q_rad), 6) +
      " deg RMS), time LSB 1/128 s, I048/110 LSB 25 ft; a --network "
      "range_sigma_m s becomes sqrt(s^2 + LSB^2/12), likewise "
      "azimuth_sigma_deg";
  log.notes = {
      note,
      "SAC/SIC (I048/010) -> radar by --network's asterix_sac_sic; positions "
      "from --network",
      "range_m = RHO (slant), azimuth_deg = THETA from the radar's own north",
      "I048/110 height (mean sea level) -> elevation from the radar: ENU up = "
      "height - origin height_m (0 without origin)",
      "I048/161 track number -> track_id; other UAP items, SP and RE are "
      "skipped; category 034 blocks are skipped"};
  return builder->Finish(out, error);
}

bool ImportAsterix048(const std::vector<std::string>& paths,
                      const ImportOptions& options, ImportedLog* log,
                      std::string* error) {
  ImportBuilder builder(options, "asterix048");
  for (const std::string& path : paths) {
    if (!ReadAsterix048File(path, &builder, error)) return false;
  }
  return FinishAsterix048(&builder, log, error);
}

std::vector<std::string> Asterix048BlocksFromFlight(
    const FlightLog& log, const AsterixWriteOptions& options) {
  std::vector<std::string> blocks;
  blocks.reserve(log.measurements.size());
  const std::int64_t day_ns = kSecondsPerDay * kNanosPerSecond;
  for (const Measurement& m : log.measurements) {
    const RadarSite& site = log.network.radars[m.radar];
    Cat048Record r;
    r.has_source = true;
    r.sac = std::max(0, site.asterix_sac);
    r.sic = std::max(0, site.asterix_sic);
    r.has_time = true;
    std::int64_t ns = options.start_unix_ns +
                      static_cast<std::int64_t>(std::llround(m.time_s * 1e9));
    ns = ((ns % day_ns) + day_ns) % day_ns;
    r.time_of_day = static_cast<std::uint32_t>(
        std::llround(static_cast<double>(ns) * 128e-9) % (86400LL * 128));
    r.has_position = true;
    r.rho = static_cast<std::uint32_t>(
        std::min(65535LL, std::llround(m.range_m / kRhoLsbM)));
    r.theta = static_cast<std::uint32_t>(
        std::llround(RadToDeg(WrapToTwoPi(m.azimuth_rad)) / kThetaLsbDeg) %
        65536);
    r.has_track = true;
    // A row's numeric track id (a scene's, per radar) is its I048/161 track
    // number; 1 for every other row.
    r.track_number = 1;
    char* end = nullptr;
    const long track = std::strtol(m.track_id.c_str(), &end, 10);
    if (!m.track_id.empty() && *end == '\0' && track >= 0 && track < 4096)
      r.track_number = static_cast<std::uint32_t>(track);
    if (m.HasElevation()) {
      r.has_height = true;
      const double height_m = options.origin_height_m +
                              site.position_enu_m.z() +
                              m.range_m * std::sin(m.elevation_rad);
      r.height = static_cast<int>(std::max(
          -8192LL, std::min(8191LL, std::llround(height_m / kHeightLsbM))));
    }
    blocks.push_back(Cat048DataBlock(EncodeCat048Record(r)));
  }
  return blocks;
}

std::string Asterix048PcapFromFlight(const FlightLog& log,
                                     const AsterixWriteOptions& options) {
  const std::vector<std::string> blocks =
      Asterix048BlocksFromFlight(log, options);
  std::vector<UdpPacket> packets(blocks.size());
  for (size_t i = 0; i < blocks.size(); ++i) {
    packets[i].unix_ns = options.start_unix_ns +
                         static_cast<std::int64_t>(
                             std::llround(log.measurements[i].time_s * 1e6)) *
                             1000;
    packets[i].source_port = options.udp_port;
    packets[i].destination_port = options.udp_port;
    packets[i].payload = blocks[i];
  }
  return PcapFromUdp(packets);
}

}  // namespace radarcal
