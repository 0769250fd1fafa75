// The field-format readers and writers (io/sapient, io/asterix048, io/pcap):
// decoders on hand-built bytes (protobuf wire format written here field by
// field, CAT048 items with FX, repetitive, compound, SP and RE fields, both
// pcap byte orders, midnight), every truncation of a valid input, and the
// round trips simulate -> import -> calibrate against the CSV path.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "radarcal/core/angles.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/io/asterix048.h"
#include "radarcal/io/import_log.h"
#include "radarcal/io/pcap.h"
#include "radarcal/io/sapient.h"
#include "radarcal/io/utc_time.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::Slurp;

// --- protobuf wire format, by hand (the standard's field numbers) ---------
std::string Varint(std::uint64_t v) {
  std::string out;
  do {
    unsigned char b = v & 0x7F;
    v >>= 7;
    if (v) b |= 0x80;
    out.push_back(static_cast<char>(b));
  } while (v);
  return out;
}
std::string Key(int field, int wire) { return Varint(field << 3 | wire); }
std::string VarintField(int field, std::uint64_t v) {
  return Key(field, 0) + Varint(v);
}
std::string DoubleField(int field, double v) {
  std::string out = Key(field, 1);
  char bytes[8];
  std::memcpy(bytes, &v, 8);
  return out + std::string(bytes, 8);
}
std::string BytesField(int field, const std::string& b) {
  return Key(field, 2) + Varint(b.size()) + b;
}

constexpr std::int64_t kStart = 1717243200;  // 2024-06-01T12:00:00Z
const std::string kNode = "0b9d6b8e-4c1f-4f7a-9c39-2f1d3e5a7b01";

std::string Message(int content_field, const std::string& content,
                    double time_s = 0.0, const std::string& node = kNode) {
  const std::int64_t ns = std::llround(time_s * 1e9);
  const std::string stamp = VarintField(1, kStart + ns / 1000000000) +
                            VarintField(2, ns % 1000000000);
  return BytesField(1, stamp) + BytesField(2, node) +
         BytesField(content_field, content);
}

std::string LatLon(double lat, double lon, double height, int datum = 1) {
  return DoubleField(1, lon) + DoubleField(2, lat) + DoubleField(3, height) +
         VarintField(7, 1) + VarintField(8, datum);
}

std::string Status(const std::string& location, double time_s = 0.0,
                   const std::string& node = kNode) {
  return Message(6, BytesField(7, location), time_s, node);
}

// A DetectionReport with a RangeBearing in `units` (coordinate_system).
std::string RangeBearing(double range, double azimuth, int units, int datum,
                         double time_s, const std::string& node = kNode,
                         double elevation = kNaN, double range_error = kNaN) {
  std::string rb;
  if (!std::isnan(elevation)) rb += DoubleField(1, elevation);
  rb += DoubleField(2, azimuth) + DoubleField(3, range);
  if (!std::isnan(range_error)) rb += DoubleField(6, range_error);
  rb += VarintField(7, units) + VarintField(8, datum);
  return Message(7, BytesField(2, "OBJ1") + BytesField(5, rb), time_s, node);
}

std::string Prefix32(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) {
    const std::uint32_t n = static_cast<std::uint32_t>(m.size());
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>(n >> (8 * i)));
    out += m;
  }
  return out;
}

std::string Delimited(const std::vector<std::string>& messages) {
  std::string out;
  for (const std::string& m : messages) out += Varint(m.size()) + m;
  return out;
}

bool Import(const std::string& bytes, ImportedLog* log, std::string* error,
            ImportOptions options = ImportOptions(),
            SapientFraming framing = SapientFraming::kAuto) {
  ImportBuilder builder(options, "sapient");
  return ParseSapient(bytes, "log", framing, &builder, error) &&
         FinishSapient(&builder, log, error);
}

TEST(Sapient, UnitsDatumsErrorsAndBothFramings) {
  const std::vector<std::string> messages = {
      Status(LatLon(54.352, 18.6466, 2.0)),
      RangeBearing(1000.0, 45.0, 1, 2, 1.0),                 // deg, m
      RangeBearing(1.5, 0.5, 4, 2, 2.0, kNode, 0.1, 0.002),  // rad, km
  };
  for (const std::string& bytes : {Prefix32(messages), Delimited(messages)}) {
    ImportedLog log;
    std::string error;
    ASSERT_TRUE(Import(bytes, &log, &error)) << error;
    ASSERT_EQ(log.detections.size(), 2u);
    EXPECT_DOUBLE_EQ(log.detections[0].range_m, 1000.0);
    EXPECT_NEAR(log.detections[0].azimuth_rad, DegToRad(45.0), 1e-15);
    EXPECT_FALSE(log.detections[0].HasElevation());
    EXPECT_DOUBLE_EQ(log.detections[1].range_m, 1500.0);
    EXPECT_DOUBLE_EQ(log.detections[1].azimuth_rad, 0.5);
    EXPECT_DOUBLE_EQ(log.detections[1].elevation_rad, 0.1);
    EXPECT_DOUBLE_EQ(log.detections[1].range_sigma_m, 2.0);
    EXPECT_DOUBLE_EQ(log.detections[1].time_s, 2.0);
    EXPECT_EQ(log.track_ids[log.detections[1].track], "OBJ1");
    EXPECT_EQ(log.detections[1].source_index, 2);
    ASSERT_EQ(log.network.radars.size(), 1u);
    EXPECT_EQ(log.network.radars[0].id, kNode);
    EXPECT_EQ(log.network.radars[0].north_datum, "magnetic");
    // The first node location is the ENU origin.
    EXPECT_LT(log.network.radars[0].position_enu_m.norm(), 1e-9);
    EXPECT_EQ(log.time_origin_utc, "2024-06-01T12:00:00.000000000Z");
    bool declination = false;
    for (const std::string& w : log.warnings)
      declination |= w.find("declination") != std::string::npos;
    EXPECT_TRUE(declination);
  }
}

TEST(Sapient, DetectionTimeIsTheMessageTimestampAndWindowFilters) {
  ImportOptions options;
  options.time_window_start_s = 1.5;
  options.time_window_end_s = 2.5;
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(Import(Prefix32({Status(LatLon(54.352, 18.6466, 2.0), 0.25),
                               RangeBearing(900.0, 10.0, 1, 1, 1.25),
                               RangeBearing(900.0, 10.0, 1, 1, 2.25),
                               RangeBearing(900.0, 10.0, 1, 1, 3.25)}),
                     &log, &error, options))
      << error;
  ASSERT_EQ(log.detections.size(), 1u);
  EXPECT_DOUBLE_EQ(log.detections[0].time_s, 2.0);  // from the first message
  EXPECT_EQ(log.skipped_by_reason["outside --time_window"], 2);
}

TEST(Sapient, UnknownFieldsAreHarmless) {
  // additional_information (13) at the top level; an unknown field 99 and a
  // Task (8) with content this reader does not know.
  const std::string extra =
      BytesField(13, "free text") + DoubleField(99, 1.5) + VarintField(100, 7);
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(Import(Prefix32({Status(LatLon(54.352, 18.6466, 2.0)) + extra,
                               Message(8, BytesField(1, "TASK") + extra, 0.5),
                               RangeBearing(800.0, 20.0, 1, 1, 1.0) + extra}),
                     &log, &error))
      << error;
  ASSERT_EQ(log.detections.size(), 1u);
  EXPECT_DOUBLE_EQ(log.detections[0].range_m, 800.0);
  EXPECT_EQ(log.messages_by_type["task"], 1);
}

TEST(Sapient, LocationOnlyDetectionsBecomeRangeAzimuthFromTheNode) {
  const GeodeticPoint node{54.352, 18.6466, 2.0};
  const LocalFrame frame(node);
  const Eigen::Vector3d target_enu(300.0, 400.0, 50.0);
  const GeodeticPoint target = frame.ToGeodetic(target_enu);
  const std::string location =
      DoubleField(1, target.lon_deg) + DoubleField(2, target.lat_deg) +
      DoubleField(3, target.height_m) + VarintField(7, 1) + VarintField(8, 1);
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(Import(
      Prefix32({Status(LatLon(node.lat_deg, node.lon_deg, 2.0)),
                Message(7, BytesField(2, "T") + BytesField(6, location), 1.0)}),
      &log, &error))
      << error;
  ASSERT_EQ(log.detections.size(), 1u);
  const ImportedDetection& d = log.detections[0];
  EXPECT_TRUE(d.from_location);
  EXPECT_NEAR(d.range_m, target_enu.norm(), 1e-6);
  EXPECT_NEAR(d.azimuth_rad, std::atan2(300.0, 400.0), 1e-9);
  EXPECT_NEAR(d.elevation_rad, std::atan2(50.0, 500.0), 1e-9);
  EXPECT_NE(ImportedMeasurementsToCsv(log).find(",1\n"), std::string::npos);
}

TEST(Sapient, UtmNodeLocationsWithTheirZone) {
  const double lat = 54.352, lon = 18.6466;
  int zone;
  bool north;
  double x, y;
  ASSERT_TRUE(GeodeticToUtm({lat, lon, 0.0}, &zone, &north, &x, &y));
  const std::string utm = DoubleField(1, x) + DoubleField(2, y) +
                          DoubleField(3, 2.0) + VarintField(7, 5) +
                          VarintField(8, 1) +
                          BytesField(9, std::to_string(zone) + "N");
  ImportOptions options;
  Network network;
  network.origin = GeodeticPoint{lat, lon, 0.0};
  RadarSite site;
  site.id = "R1";
  site.sapient_node_id = kNode;
  network.radars.push_back(site);
  options.network = network;
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(Import(Prefix32({Status(utm), RangeBearing(500, 1, 1, 1, 1.0)}),
                     &log, &error, options))
      << error;
  EXPECT_EQ(log.network.radars[0].id, "R1");
  EXPECT_LT(
      (log.network.radars[0].position_enu_m - Eigen::Vector3d(0, 0, 2)).norm(),
      1e-6);
}

TEST(Sapient, WarnsWhenANodeMoves) {
  const LocalFrame frame({54.352, 18.6466, 0.0});
  const GeodeticPoint moved = frame.ToGeodetic({8.0, 0.0, 0.0});
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(
      Import(Prefix32({Status(LatLon(54.352, 18.6466, 0.0)),
                       RangeBearing(500, 1, 1, 4, 1.0),
                       Status(LatLon(moved.lat_deg, moved.lon_deg, 0.0), 2.0),
                       RangeBearing(500, 1, 1, 4, 3.0)}),
             &log, &error))
      << error;
  EXPECT_NEAR(log.network.radars[0].position_enu_m.x(), 4.0, 1e-6);
  EXPECT_NEAR(log.radars[0].max_motion_m, 4.0, 1e-6);
  ImportOptions strict;
  strict.max_node_motion_m = 3.0;
  ImportedLog log3;
  ASSERT_TRUE(
      Import(Prefix32({Status(LatLon(54.352, 18.6466, 0.0)),
                       RangeBearing(500, 1, 1, 4, 1.0),
                       Status(LatLon(moved.lat_deg, moved.lon_deg, 0.0), 2.0),
                       RangeBearing(500, 1, 1, 4, 3.0)}),
             &log3, &error, strict))
      << error;
  std::string warnings;
  for (const std::string& w : log3.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("moved up to 4.0 m"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("heading may have changed"), std::string::npos)
      << warnings;
  EXPECT_EQ(log3.network.radars[0].north_datum, "platform");
}

// A detection beyond what measurements.csv accepts (core/limits.h) is refused
// at import, so import never writes a log that calibrate refuses: a range
// over 1,000 km, one that overflows to infinity in km units, a location that
// far from its node, a range below 1 mm.
TEST(Sapient, RangesBeyondTheLimitAreRefused) {
  const std::string status = Status(LatLon(54.352, 18.6466, 2.0));
  for (const std::string& detection :
       {RangeBearing(2000.0, 45.0, 3, 1, 1.0),       // deg, km: 2,000 km
        RangeBearing(1e307, 45.0, 3, 1, 1.0),        // deg, km: overflows
        RangeBearing(1.0e6 + 1.0, 45.0, 1, 1, 1.0),  // deg, m
        Message(7, BytesField(6, LatLon(54.352, 38.0, 2.0)), 1.0)}) {
    ImportedLog log;
    std::string error;
    EXPECT_FALSE(Import(Prefix32({status, detection}), &log, &error));
    EXPECT_NE(error.find("message 1: range beyond 1,000 km"), std::string::npos)
        << error;
  }
  // Nor below 1 mm (measurements.csv would hold 0.000000).
  ImportedLog log;
  std::string error;
  EXPECT_FALSE(Import(Prefix32({status, RangeBearing(1e-7, 45.0, 1, 1, 1.0)}),
                      &log, &error));
  EXPECT_NE(error.find("message 1: range_bearing.range must be at least 1 mm"),
            std::string::npos)
      << error;
  // 999 km is kept.
  EXPECT_TRUE(Import(Prefix32({status, RangeBearing(999.0, 45.0, 3, 1, 1.0)}),
                     &log, &error))
      << error;
}

// A log longer than measurements.csv's 366 days is refused at import too
// (with the way out), not written for calibrate to refuse.
TEST(Sapient, ALogSpanningMoreThan366DaysIsRefused) {
  const std::string status = Status(LatLon(54.352, 18.6466, 2.0));
  const double day_s = 86400.0;
  ImportedLog log;
  std::string error;
  EXPECT_FALSE(Import(Prefix32({status, RangeBearing(900.0, 45.0, 1, 1, 1.0),
                                RangeBearing(900.0, 45.0, 1, 1, 400 * day_s)}),
                      &log, &error));
  EXPECT_EQ(error.rfind("the detections span 400.0 days", 0), 0u) << error;
  EXPECT_TRUE(Import(Prefix32({status, RangeBearing(900.0, 45.0, 1, 1, 1.0),
                               RangeBearing(900.0, 45.0, 1, 1, 366 * day_s)}),
                     &log, &error))
      << error;
}

// The first node's location becomes network.json's origin: one beyond the
// 20 km height network.json holds is refused at import (found fuzzing: a node
// at 1.8e218 m), and one at 19 km is kept.
TEST(Sapient, AnOriginBeyondNetworkJsonsLimitsIsRefused) {
  ImportedLog log;
  std::string error;
  EXPECT_FALSE(Import(Prefix32({Status(LatLon(54.352, 18.6466, 1.8e218)),
                                RangeBearing(900.0, 45.0, 1, 1, 1.0)}),
                      &log, &error));
  EXPECT_NE(error.find("the network origin (the first node's location) lies "
                       "at 54.352 deg, 18.6466 deg, 1.8e+218 m up"),
            std::string::npos)
      << error;
  EXPECT_TRUE(Import(Prefix32({Status(LatLon(54.352, 18.6466, 19000.0)),
                               RangeBearing(900.0, 45.0, 1, 1, 1.0)}),
                     &log, &error))
      << error;
}

TEST(Sapient, HugeLengthPrefixIsAnErrorNotAnAllocation) {
  std::string error;
  ImportedLog log;
  EXPECT_FALSE(Import(std::string("\xff\xff\xff\xff\x0a", 5), &log, &error,
                      ImportOptions(), SapientFraming::kPrefix32Le));
  EXPECT_EQ(error,
            "log:0: frame length 4294967295 exceeds the limit of "
            "67108864 bytes");
  EXPECT_FALSE(Import(std::string("\xff\xff\xff\xff\x0f", 5), &log, &error,
                      ImportOptions(), SapientFraming::kVarint));
  EXPECT_NE(error.find("exceeds the limit"), std::string::npos) << error;
}

TEST(Sapient, EveryTruncationFailsCleanly) {
  const std::string bytes = Prefix32({Status(LatLon(54.352, 18.6466, 2.0)),
                                      RangeBearing(1000.0, 45.0, 1, 1, 1.0)});
  for (size_t n = 0; n < bytes.size(); ++n) {
    for (SapientFraming framing :
         {SapientFraming::kAuto, SapientFraming::kPrefix32Le}) {
      ImportedLog log;
      std::string error;
      EXPECT_FALSE(
          Import(bytes.substr(0, n), &log, &error, ImportOptions(), framing))
          << n;
      // A cut at a frame boundary reads, and keeps no detection.
      EXPECT_TRUE(error.rfind("log:", 0) == 0 ||
                  error.rfind("no detections kept", 0) == 0)
          << error;
    }
  }
}

TEST(Sapient, WriterRoundTripsThroughTheReader) {
  FlightLog flight;
  flight.network.radars.resize(2);
  flight.network.radars[0].id = "A";
  flight.network.radars[0].position_enu_m = {-500.0, 10.0, 3.0};
  flight.network.radars[1].id = "B";
  flight.network.radars[1].position_enu_m = {700.0, -20.0, 1.0};
  flight.network.radars[1].north_datum = "grid";
  for (int i = 0; i < 50; ++i) {
    Measurement m;
    m.time_s = 0.37 + 0.5 * i;
    m.radar = i % 2;
    m.range_m = 900.0 + i;
    m.azimuth_rad = 0.1 * i;
    if (i % 2) m.elevation_rad = 0.01 * i;
    flight.measurements.push_back(m);
  }
  SapientWriteOptions write;
  write.origin = {54.352, 18.6466, 0.0};
  write.start_unix_ns = kStart * kNanosPerSecond;
  for (SapientFraming framing :
       {SapientFraming::kPrefix32Le, SapientFraming::kVarint}) {
    write.framing = framing;
    ImportOptions options;
    Network network = flight.network;
    network.origin = write.origin;
    network.radars[0].sapient_node_id = SapientUuidFor("node A");
    network.radars[1].sapient_node_id = SapientUuidFor("node B");
    options.network = network;
    ImportedLog log;
    std::string error;
    SapientFraming detected;
    ImportBuilder builder(options, "sapient");
    ASSERT_TRUE(ParseSapient(SapientLogFromFlight(flight, write), "log",
                             SapientFraming::kAuto, &builder, &error,
                             &detected))
        << error;
    EXPECT_EQ(detected, framing);
    ASSERT_TRUE(FinishSapient(&builder, &log, &error)) << error;
    const FlightLog back = log.ToFlightLog();
    ASSERT_EQ(back.measurements.size(), flight.measurements.size());
    for (size_t i = 0; i < back.measurements.size(); ++i) {
      const Measurement &a = flight.measurements[i], &b = back.measurements[i];
      EXPECT_NEAR(b.time_s, a.time_s, 1e-9);
      EXPECT_EQ(b.radar, a.radar);
      EXPECT_DOUBLE_EQ(b.range_m, a.range_m);
      EXPECT_NEAR(b.azimuth_rad, a.azimuth_rad, 1e-14);
      EXPECT_EQ(b.HasElevation(), a.HasElevation());
    }
    EXPECT_EQ(log.network.radars[1].north_datum, "grid");
    for (int r = 0; r < 2; ++r) {
      EXPECT_LT((log.network.radars[r].position_enu_m -
                 flight.network.radars[r].position_enu_m)
                    .norm(),
                1e-6);
    }
  }
}

// --- ASTERIX CAT048 ---------------------------------------------------------
std::string Bytes(std::initializer_list<int> octets) {
  std::string out;
  for (int o : octets) out.push_back(static_cast<char>(o));
  return out;
}

std::vector<Cat048Record> Decode(const std::string& bytes, std::string* error) {
  std::vector<Cat048Record> records;
  AsterixCounts counts;
  if (!DecodeAsterixBlocks(
          bytes, 0, "ast",
          [&](const Cat048Record& r, std::string*) {
            records.push_back(r);
            return true;
          },
          &counts, error)) {
    records.clear();
  }
  return records;
}

TEST(Asterix048, SkipsEveryKindOfItemByItsLengthRule) {
  // FSPEC of 4 octets (FX on the first three): FRN 1, 2, 3, 4, 7 | 10, 11,
  // 14 | 16, 19, 20 | 27, 28.
  std::string record = Bytes({0xF3, 0x33, 0x4D, 0x06});
  record += Bytes({25, 10});                    // I048/010
  record += Bytes({0x54, 0x60, 0x00});          // I048/140 = 43200 s
  record += Bytes({0x21, 0x01, 0x00});          // I048/020, 3 octets (FX)
  record += Bytes({0x0F, 0xA0, 0x40, 0x00});    // I048/040 RHO 4000, 90 deg
  record += Bytes({0xE0, 1, 2, 3});             // I048/130, 3 subfields
  record += Bytes({2}) + std::string(16, 'x');  // I048/250, REP = 2
  record += Bytes({0x0F, 0xFF});                // I048/161 = 4095
  record += Bytes({0x01, 0x00});                // I048/170, 2 octets
  record += Bytes({0x01, 0x01, 0x00});          // I048/030, 3 octets
  record += Bytes({0x3F, 0xFC});                // I048/110 = -4 (25 ft)
  record += Bytes({0xC0, 9, 9, 2}) + std::string(12, 'y');  // I048/120
  record += Bytes({4, 1, 2, 3});                            // SP, LEN 4
  record += Bytes({2, 7});                                  // RE, LEN 2
  const std::string block = Cat048DataBlock(record + record);
  std::string error;
  const std::vector<Cat048Record> records = Decode(block, &error);
  ASSERT_EQ(records.size(), 2u) << error;
  for (const Cat048Record& r : records) {
    EXPECT_EQ(r.sac, 25);
    EXPECT_EQ(r.sic, 10);
    EXPECT_EQ(r.time_of_day, 43200u * 128u);
    EXPECT_EQ(r.rho, 4000u);
    EXPECT_EQ(r.theta, 0x4000u);
    EXPECT_EQ(r.track_number, 4095);
    EXPECT_EQ(r.height, -4);
  }
  EXPECT_EQ(records[1].offset, 3 + record.size());
  // Every truncation of the block fails with an offset, never reads past it.
  for (size_t n = 1; n < block.size(); ++n) {
    std::string truncated = block.substr(0, n);
    if (n >= 3) {  // keep LEN consistent so the record decoding is tested
      truncated[1] = static_cast<char>(n >> 8);
      truncated[2] = static_cast<char>(n & 0xFF);
    }
    std::string why;
    Decode(truncated, &why);
    if (n != 3 && n != 3 + record.size()) {
      EXPECT_EQ(why.rfind("ast:", 0), 0u) << n << ": " << why;
    }
  }
}

TEST(Asterix048, EncoderAndDecoderAgree) {
  Cat048Record r;
  r.has_source = r.has_time = r.has_position = r.has_track = r.has_height =
      true;
  r.sac = 7;
  r.sic = 200;
  r.time_of_day = 86400 * 128 - 1;
  r.rho = 65535;
  r.theta = 12345;
  r.track_number = 77;
  r.height = -8192;
  std::string error;
  const std::vector<Cat048Record> back =
      Decode(Cat048DataBlock(EncodeCat048Record(r)), &error);
  ASSERT_EQ(back.size(), 1u) << error;
  EXPECT_EQ(back[0].time_of_day, r.time_of_day);
  EXPECT_EQ(back[0].rho, r.rho);
  EXPECT_EQ(back[0].theta, r.theta);
  EXPECT_EQ(back[0].track_number, 77);
  EXPECT_EQ(back[0].height, -8192);
}

ImportOptions AsterixNetwork() {
  Network network;
  for (int i = 0; i < 2; ++i) {
    RadarSite site;
    site.id = "R" + std::to_string(i + 1);
    site.asterix_sac = 25;
    site.asterix_sic = i + 1;
    site.range_sigma_m = 1.0;
    site.position_enu_m = {100.0 * i, 0.0, 2.0};
    network.radars.push_back(site);
  }
  ImportOptions options;
  options.network = network;
  return options;
}

std::string AsterixRecord(int sic, double tod_s, double rho_m) {
  Cat048Record r;
  r.has_source = r.has_time = r.has_position = true;
  r.sac = 25;
  r.sic = sic;
  r.time_of_day = static_cast<std::uint32_t>(std::llround(tod_s * 128));
  r.rho = static_cast<std::uint32_t>(std::llround(rho_m / kRhoLsbM));
  r.theta = 8192;  // 45 deg
  return Cat048DataBlock(EncodeCat048Record(r));
}

TEST(Asterix048, TimeOfDayWrapsAtMidnight) {
  const std::string bytes = AsterixRecord(1, 86399.5, 1000.0) +
                            AsterixRecord(2, 86399.75, 1000.0) +
                            AsterixRecord(1, 0.25, 1000.0) +
                            AsterixRecord(2, 86399.875, 1000.0) +  // late
                            AsterixRecord(2, 1.0, 1000.0);
  ImportBuilder builder(AsterixNetwork(), "asterix048");
  ImportedLog log;
  std::string error;
  ASSERT_TRUE(ParseAsterix048(bytes, "ast", &builder, &error) &&
              FinishAsterix048(&builder, &log, &error))
      << error;
  ASSERT_EQ(log.detections.size(), 5u);
  const double expected[] = {0.0, 0.25, 0.375, 0.75, 1.5};
  for (int i = 0; i < 5; ++i)
    EXPECT_DOUBLE_EQ(log.detections[i].time_s, expected[i]);
  EXPECT_EQ(log.time_origin_utc, "23:59:59.500000000");
  // The quantisation joins the given range sigma: sqrt(1 + LSB^2/12).
  EXPECT_NEAR(log.network.radars[0].range_sigma_m,
              std::sqrt(1.0 + kRhoLsbM * kRhoLsbM / 12.0), 1e-12);
  EXPECT_NEAR(kRhoLsbM / std::sqrt(12.0), 2.088, 1e-3);
}

TEST(Pcap, BothByteOrdersAndNanosecondTimestamps) {
  const std::string payload = AsterixRecord(1, 100.0, 1000.0);
  const std::string little = PcapFromUdp(
      {{kStart * kNanosPerSecond + 123456000, 8600, 8600, payload}});
  // The same capture written big-endian with nanosecond timestamps.
  std::string big = little;
  auto swap32 = [&](size_t at) {
    std::reverse(big.begin() + at, big.begin() + at + 4);
  };
  auto swap16 = [&](size_t at) {
    std::reverse(big.begin() + at, big.begin() + at + 2);
  };
  big.replace(0, 4, "\xa1\xb2\x3c\x4d", 4);
  swap16(4);
  swap16(6);
  for (size_t at : {8, 12, 16, 20, 24, 32, 36}) swap32(at);
  big.replace(28, 4, "\x07\x5b\xca\x00", 4);  // 123456000 ns, big-endian
  for (const std::string& capture : {little, big}) {
    std::map<std::string, std::int64_t> skipped;
    std::int64_t packets = 0;
    std::vector<UdpDatagram> datagrams;
    std::string error;
    ASSERT_TRUE(ParsePcap(
        capture, "cap",
        [&](const UdpDatagram& d, std::string*) {
          datagrams.push_back(d);
          return true;
        },
        &skipped, &packets, &error))
        << error;
    ASSERT_EQ(datagrams.size(), 1u);
    EXPECT_EQ(datagrams[0].payload, payload);
    EXPECT_EQ(datagrams[0].destination_port, 8600);
    EXPECT_EQ(datagrams[0].unix_ns, kStart * kNanosPerSecond + 123456000);
    EXPECT_EQ(datagrams[0].payload_offset, 24 + 16 + 14 + 20 + 8u);
    for (size_t n = 1; n < capture.size(); ++n) {
      std::string why;
      const bool ok = ParsePcap(
          capture.substr(0, n), "cap",
          [](const UdpDatagram&, std::string*) { return true; }, &skipped,
          &packets, &why);
      EXPECT_EQ(ok, n == 24) << n;
    }
  }
}

TEST(UtcTime, ParsesAndFormats) {
  std::int64_t ns = 0;
  ASSERT_TRUE(ParseUtc("2024-06-01T12:00:00Z", &ns));
  EXPECT_EQ(ns, kStart * kNanosPerSecond);
  ASSERT_TRUE(ParseUtc("2024-02-29T23:59:59.5Z", &ns));
  EXPECT_EQ(FormatUtc(ns), "2024-02-29T23:59:59.500000000Z");
  EXPECT_FALSE(ParseUtc("2023-02-29T00:00:00Z", &ns));
  EXPECT_FALSE(ParseUtc("2024-06-01 12:00:00Z", &ns));
  EXPECT_FALSE(ParseUtc("2024-06-01T12:00:00", &ns));
}

// --- round trips through the command line -----------------------------------
class FormatRoundTrip : public testing::TempDirTest {
 protected:
  // Per estimator, per radar id: the correction in degrees.
  std::map<std::string, std::map<std::string, double>> Calibrate(
      const std::string& dir) {
    const testing::CliResult r =
        RunCli({"calibrate", "--network=" + dir + "/network.json",
                "--measurements=" + dir + "/measurements.csv",
                "--output_dir=" + dir + "/cal", "--estimator=both"});
    EXPECT_EQ(r.code, 0) << r.err;
    std::map<std::string, std::map<std::string, double>> out;
    const nlohmann::json json =
        nlohmann::json::parse(Slurp(dir + "/cal/calibration.json"));
    for (const auto& result : json["results"]) {
      for (const auto& radar : result["radars"]) {
        out[result["estimator"]][radar["radar_id"]] =
            radar["azimuth_correction_deg"].get<double>();
      }
    }
    return out;
  }

  void Simulate(const std::string& format, const std::string& dir,
                const std::string& start = "2024-06-01T12:00:00Z") {
    const testing::CliResult r = RunCli(
        {"simulate",
         "--problem=" + testing::kSourceDir + "/problems/paper_4radar.json",
         "--seed=7", "--format=" + format, "--start_time_utc=" + start,
         "--output_dir=" + dir});
    ASSERT_EQ(r.code, 0) << r.err;
  }

  double MaxDifference(
      const std::map<std::string, std::map<std::string, double>>& a,
      const std::map<std::string, std::map<std::string, double>>& b) {
    double worst = 0.0;
    EXPECT_EQ(a.size(), 2u);
    for (const auto& [estimator, radars] : a) {
      EXPECT_EQ(radars.size(), 4u);
      for (const auto& [id, value] : radars) {
        EXPECT_EQ(b.at(estimator).count(id), 1u) << id;
        worst = std::max(worst, std::abs(value - b.at(estimator).at(id)));
      }
    }
    return worst;
  }
};

TEST_F(FormatRoundTrip, SapientGivesTheCsvCorrectionsTo1e9Degrees) {
  Simulate("csv", Dir("csv"));
  Simulate("sapient", Dir("sapient"));
  const testing::CliResult r = RunCli(
      {"import", "--format=sapient", "--input=" + Dir("sapient/flight.sapient"),
       "--network=" + Dir("sapient/network.json"),
       "--output_dir=" + Dir("imported")});
  ASSERT_EQ(r.code, 0) << r.err;
  const double difference =
      MaxDifference(Calibrate(Dir("csv")), Calibrate(Dir("imported")));
  std::printf("SAPIENT round trip: largest correction difference %.3g deg\n",
              difference);
  EXPECT_LE(difference, 1e-9);
  const nlohmann::json report =
      nlohmann::json::parse(Slurp(Dir("imported/import_report.json")));
  EXPECT_EQ(report["detections"]["skipped"], 0);
  EXPECT_EQ(report["time_origin_utc"], "2024-06-01T12:00:00.000000000Z");
  EXPECT_EQ(Slurp(Dir("imported/measurements.csv"))
                .rfind("# time_origin_utc=2024-06-01T12:00:00.000000000Z\n", 0),
            0u);
}

TEST_F(FormatRoundTrip, AsterixAcrossMidnightWithinItsQuantisation) {
  Simulate("csv", Dir("csv"));
  // 640 s from 23:55:00: the flight crosses midnight.
  Simulate("asterix048", Dir("asterix"), "2024-06-01T23:55:00Z");
  const auto reference = Calibrate(Dir("csv"));
  for (const char* file : {"flight.ast", "flight.pcap"}) {
    const std::string out = Dir(std::string("imported_") + file);
    const testing::CliResult r = RunCli(
        {"import", "--format=asterix048", "--input=" + Dir("asterix/") + file,
         "--network=" + Dir("asterix/network.json"), "--output_dir=" + out});
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json report =
        nlohmann::json::parse(Slurp(out + "/import_report.json"));
    EXPECT_GT(report["time_span_s"][1].get<double>(), 635.0);
    EXPECT_LT(report["time_span_s"][1].get<double>(), 640.0);
    const double difference = MaxDifference(reference, Calibrate(out));
    std::printf(
        "ASTERIX round trip (%s): largest correction difference %.4f "
        "deg\n",
        file, difference);
    // RHO's 7.2 m LSB adds 2.09 m RMS to ~1 m range noise and THETA's LSB
    // 0.0016 deg RMS; each correction's CRLB here is ~0.03-0.04 deg, and the
    // added range noise moves the estimate by a small fraction of it.
    EXPECT_LE(difference, 0.01);
    EXPECT_GT(difference, 0.0);  // the quantisation is there
  }
  const std::string pcap_origin = nlohmann::json::parse(
      Slurp(Dir("imported_flight.pcap/import_report.json")))["time_origin_utc"];
  EXPECT_EQ(pcap_origin.rfind("2024-06-01T23:55:00.", 0), 0u) << pcap_origin;
}

TEST_F(FormatRoundTrip, CalibrateSaysAMagneticBiasIncludesTheDeclination) {
  Simulate("csv", Dir("csv"));
  nlohmann::json network =
      nlohmann::json::parse(Slurp(Dir("csv/network.json")));
  network["radars"][1]["north_datum"] = "magnetic";
  network["radars"][2]["north_datum"] = "platform";
  std::ofstream(Dir("csv/network.json")) << network.dump(2);
  Calibrate(Dir("csv"));
  const nlohmann::json calibration =
      nlohmann::json::parse(Slurp(Dir("csv/cal/calibration.json")));
  for (const auto& result : calibration["results"]) {
    const std::string warnings = result["warnings"].dump();
    EXPECT_NE(warnings.find("radar R2: north datum is magnetic, so the "
                            "correction includes the magnetic declination"),
              std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find("radar R3: north datum is the platform heading"),
              std::string::npos)
        << warnings;
  }
}

}  // namespace
}  // namespace radarcal
