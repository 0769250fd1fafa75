// Readers and writers of the public file formats (README): accepted
// variants, round trips, and atomic writes. Malformed input is covered by
// cli_bad_input_test.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>

#include "radarcal/core/angles.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/schema.h"
#include "test_util.h"

namespace radarcal {
namespace {

class IoTest : public testing::TempDirTest {
 protected:
  std::string Write(const std::string& name, const std::string& content) {
    const std::string path = Dir(name);
    std::ofstream(path, std::ios::binary) << content;
    return path;
  }
};

constexpr const char* kNetwork = R"({
  "origin": {"lat_deg": 54.3520, "lon_deg": 18.6466, "height_m": 0.0},
  "radars": [
    {"id": "R1", "east_m": 0.0, "north_m": 0.0, "up_m": 2.0,
     "range_sigma_m": 1.0, "azimuth_sigma_deg": 1.5},
    {"id": "R2", "lat_deg": 54.3521, "lon_deg": 18.6771, "height_m": 2.5}
  ]
})";

TEST_F(IoTest, ReadsEnuAndGeodeticRadars) {
  Network network;
  std::string error;
  ASSERT_TRUE(ReadNetwork(Write("network.json", kNetwork), &network, &error))
      << error;
  ASSERT_EQ(network.radars.size(), 2u);
  EXPECT_EQ(network.radars[0].id, "R1");
  EXPECT_DOUBLE_EQ(network.radars[0].position_enu_m.z(), 2.0);
  EXPECT_DOUBLE_EQ(network.radars[0].range_sigma_m, 1.0);
  EXPECT_NEAR(network.radars[0].azimuth_sigma_rad, DegToRad(1.5), 1e-15);
  EXPECT_TRUE(std::isnan(network.radars[1].range_sigma_m));
  // The geodetic radar is converted about the origin (see geodesy_test).
  EXPECT_NEAR(network.radars[1].position_enu_m.x(), 1983.1459, 1e-3);
  EXPECT_NEAR(network.radars[1].position_enu_m.y(), 11.5601, 1e-3);
  EXPECT_EQ(network.FindRadar("R2"), 1);
  EXPECT_EQ(network.FindRadar("R9"), -1);
}

TEST_F(IoTest, NetworkRoundTrip) {
  Network network;
  std::string error;
  ASSERT_TRUE(ReadNetwork(Write("network.json", kNetwork), &network, &error))
      << error;
  const std::string out = (dir_ / "copy.json").string();
  ASSERT_TRUE(WriteNetwork(out, network, &error)) << error;
  Network copy;
  ASSERT_TRUE(ReadNetwork(out, &copy, &error)) << error;
  ASSERT_EQ(copy.radars.size(), 2u);
  for (int r = 0; r < 2; ++r) {
    EXPECT_LT((copy.radars[r].position_enu_m - network.radars[r].position_enu_m)
                  .norm(),
              1e-9);
  }
  EXPECT_NEAR(copy.radars[0].azimuth_sigma_rad,
              network.radars[0].azimuth_sigma_rad, 1e-15);
}

// A radar's id may be given as "radar_id", the name of every output file;
// both at once is an error.
TEST_F(IoTest, NetworkTakesRadarIdForId) {
  Network network;
  std::string error;
  ASSERT_TRUE(ParseNetwork(R"({"radars": [
      {"radar_id": "A", "east_m": 0, "north_m": 0, "up_m": 2},
      {"id": "B", "east_m": 900, "north_m": 0, "up_m": 2}]})",
                           "n", &network, &error))
      << error;
  EXPECT_EQ(network.radars[0].id, "A");
  EXPECT_EQ(network.radars[1].id, "B");
  EXPECT_FALSE(ParseNetwork(R"({"radars": [
      {"id": "A", "radar_id": "A", "east_m": 0, "north_m": 0, "up_m": 2},
      {"id": "B", "east_m": 900, "north_m": 0, "up_m": 2}]})",
                            "n", &network, &error));
  EXPECT_EQ(error.rfind("n:/radars/0/radar_id: give the radar's id as", 0), 0u)
      << error;
}

TEST_F(IoTest, NetworkFieldFormatKeysRoundTrip) {
  const std::string text = R"({"radars": [
    {"id": "R1", "east_m": 0, "north_m": 0, "up_m": 2, "north_datum": "magnetic",
     "asterix_sac_sic": "25/10"},
    {"id": "R2", "east_m": 9, "north_m": 0, "up_m": 2, "north_datum": "platform",
     "sapient_node_id": "0b9d6b8e-4c1f-4f7a-9c39-2f1d3e5a7b01"}]})";
  Network network;
  std::string error;
  ASSERT_TRUE(ReadNetwork(Write("network.json", text), &network, &error))
      << error;
  EXPECT_EQ(network.radars[0].north_datum, "magnetic");
  EXPECT_EQ(network.radars[0].asterix_sac, 25);
  EXPECT_EQ(network.radars[0].asterix_sic, 10);
  EXPECT_EQ(network.radars[1].asterix_sac, -1);
  EXPECT_EQ(network.radars[1].sapient_node_id,
            "0b9d6b8e-4c1f-4f7a-9c39-2f1d3e5a7b01");
  const std::string out = (dir_ / "copy.json").string();
  ASSERT_TRUE(WriteNetwork(out, network, &error)) << error;
  Network copy;
  ASSERT_TRUE(ReadNetwork(out, &copy, &error)) << error;
  EXPECT_EQ(copy.radars[0].north_datum, "magnetic");
  EXPECT_EQ(copy.radars[0].asterix_sic, 10);
  EXPECT_EQ(copy.radars[1].north_datum, "platform");
  EXPECT_EQ(copy.radars[1].sapient_node_id, network.radars[1].sapient_node_id);
  const std::vector<std::string> warnings = NorthDatumWarnings(copy);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("declination"), std::string::npos);
}

TEST_F(IoTest, NetworkGroundHeightsReadAndRoundTrip) {
  const std::string text = R"({
  "origin": {"lat_deg": 54.3520, "lon_deg": 18.6466, "height_m": 10.0},
  "radars": [
    {"id": "R1", "east_m": 0, "north_m": 0, "up_m": 35, "ground_up_m": 33},
    {"id": "R2", "lat_deg": 54.3521, "lon_deg": 18.6771, "height_m": 52.5,
     "ground_height_m": 50.0},
    {"id": "R3", "east_m": 900, "north_m": 0, "up_m": 2}]})";
  Network network;
  std::string error;
  ASSERT_TRUE(ReadNetwork(Write("network.json", text), &network, &error))
      << error;
  EXPECT_DOUBLE_EQ(network.radars[0].ground_up_m, 33.0);
  // Geodetic: 2.5 m below the antenna, in ENU up about the origin.
  EXPECT_NEAR(
      network.radars[1].position_enu_m.z() - network.radars[1].ground_up_m, 2.5,
      1e-6);
  EXPECT_TRUE(std::isnan(network.radars[2].ground_up_m));
  const std::string out = (dir_ / "copy.json").string();
  ASSERT_TRUE(WriteNetwork(out, network, &error)) << error;
  Network copy;
  ASSERT_TRUE(ReadNetwork(out, &copy, &error)) << error;
  EXPECT_DOUBLE_EQ(copy.radars[0].ground_up_m, 33.0);
  EXPECT_NEAR(copy.radars[1].ground_up_m, network.radars[1].ground_up_m, 1e-9);
  EXPECT_TRUE(std::isnan(copy.radars[2].ground_up_m));
}

TEST_F(IoTest, MeasurementsAnyColumnOrderBomCrlfCommentsUnsorted) {
  Network network;
  std::string error;
  ASSERT_TRUE(ReadNetwork(Write("network.json", kNetwork), &network, &error))
      << error;
  const std::string csv =
      "\xEF\xBB\xBF# a comment before the header\r\n"
      "azimuth_deg,track_id,range_m,radar_id,time_s,elevation_deg\r\n"
      "10.5,T7,1000.0,R2,2.0,\r\n"
      "# a comment between rows\r\n"
      "\r\n"
      "359.9,T7,900.25,R1,1.0,1.5\r\n"
      "-5,T8,800,R1,1.0,\r\n";
  std::vector<Measurement> rows;
  ASSERT_TRUE(ReadMeasurements(Write("m.csv", csv), network, &rows, &error))
      << error;
  ASSERT_EQ(rows.size(), 3u);
  // Sorted by time, stable for equal times (file order kept).
  EXPECT_DOUBLE_EQ(rows[0].time_s, 1.0);
  EXPECT_DOUBLE_EQ(rows[0].range_m, 900.25);
  EXPECT_NEAR(rows[0].azimuth_rad, DegToRad(359.9), 1e-15);
  EXPECT_NEAR(rows[0].elevation_rad, DegToRad(1.5), 1e-15);
  EXPECT_EQ(rows[0].line, 6);
  EXPECT_EQ(rows[1].track_id, "T8");
  EXPECT_FALSE(rows[1].HasElevation());
  EXPECT_EQ(rows[2].radar, 1);
  EXPECT_EQ(rows[2].track_id, "T7");
}

TEST_F(IoTest, MeasurementsRoundTripKeepsValues) {
  FlightLog log;
  std::string error;
  ASSERT_TRUE(
      ReadNetwork(Write("network.json", kNetwork), &log.network, &error))
      << error;
  log.measurements = {
      {0.5, 0, 1234.567891, DegToRad(359.9999999), kNaN, "", 0},
      {0.75, 1, 99.000001, DegToRad(0.0000001), DegToRad(2.25), "", 0}};
  const std::string path = (dir_ / "m.csv").string();
  ASSERT_TRUE(WriteMeasurements(path, log, &error)) << error;
  std::vector<Measurement> back;
  ASSERT_TRUE(ReadMeasurements(path, log.network, &back, &error)) << error;
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(back[i].time_s, log.measurements[i].time_s, 1e-6);
    EXPECT_NEAR(back[i].range_m, log.measurements[i].range_m, 1e-6);
    EXPECT_NEAR(WrapToPi(back[i].azimuth_rad - log.measurements[i].azimuth_rad),
                0.0, DegToRad(1e-9));
  }
  EXPECT_FALSE(back[0].HasElevation());
  EXPECT_NEAR(back[1].elevation_rad, DegToRad(2.25), 1e-12);
}

TEST_F(IoTest, CorrectedMeasurementsApplyEq24AndKeepOtherColumns) {
  Network network;
  network.radars = {{"A"}, {"B"}};
  const std::string path =
      Write("m.csv",
            "snr_db,time_s,radar_id,range_m,azimuth_deg\n7,0.1,A,500,359.5\n"
            "8,0.2,B,600,10.0\n");
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ReadCsv(path, &table, &error)) << error;
  const std::string out = CorrectedMeasurementsCsv(
      table, network, {DegToRad(1.0), DegToRad(-12.5)});
  EXPECT_EQ(out,
            "snr_db,time_s,radar_id,range_m,azimuth_deg\n"
            "7,0.1,A,500,0.500000000\n"
            "8,0.2,B,600,357.500000000\n");
}

TEST_F(IoTest, CalibrationRoundTripAndFailedResultsCarryNoNumbers) {
  Calibration ok;
  ok.estimator = "batch";
  ok.status = CalibrationStatus::kConverged;
  RadarCalibration r;
  r.id = "R1";
  r.azimuth_correction_rad = DegToRad(-5.12);
  r.azimuth_correction_sigma_rad = DegToRad(0.04);
  r.detections_used = 1280;
  r.outliers = 3;
  ok.radars = {r};
  Calibration failed = ok;
  failed.estimator = "epoch_average";
  failed.status = CalibrationStatus::kFailed;
  failed.message = "no common epochs";

  Network network;
  network.origin = GeodeticPoint{54.3520, 18.6466, 0.0};
  RadarSite site;
  site.id = "R1";
  site.position_enu_m = {1000.0, 2000.0, 5.0};
  network.radars = {site};
  ok.radars[0].detections = 1290;
  failed.radars[0].detections = 1290;
  const std::string json = CalibrationsToJson(network, {ok, failed});
  EXPECT_NE(json.find("\"azimuth_correction_deg\": -5.12"), std::string::npos)
      << json;
  EXPECT_NE(json.find("\"azimuth_correction_deg\": null"), std::string::npos)
      << json;
  const nlohmann::json parsed = nlohmann::json::parse(json);
  EXPECT_EQ(parsed["schema_version"], kSchemaVersion);
  EXPECT_EQ(parsed["results"][0]["radars"][0]["radar_id"], "R1");
  EXPECT_EQ(parsed["results"][0]["radars"][0]["detections"], 1290);
  EXPECT_EQ(parsed["results"][0]["radars"][0]["detections_used"], 1280);
  // The radar's position in ENU and, back from it, in WGS-84: 2 km north of
  // the origin is 0.018 deg of latitude.
  const nlohmann::json& position = parsed["network"]["radars"][0];
  EXPECT_EQ(position["radar_id"], "R1");
  EXPECT_EQ(position["east_m"].get<double>(), 1000.0);
  EXPECT_NEAR(position["lat_deg"].get<double>(), 54.3520 + 0.01797, 1e-4);
  EXPECT_NEAR(position["lon_deg"].get<double>(), 18.6466 + 0.01541, 1e-4);
  EXPECT_NEAR(position["height_m"].get<double>(), 5.0, 0.5);
  EXPECT_NEAR(parsed["network"]["origin"]["lat_deg"].get<double>(), 54.3520,
              1e-12);

  const std::string path = (dir_ / "calibration.json").string();
  std::string error;
  ASSERT_TRUE(WriteCalibrations(path, network, {ok, failed}, &error)) << error;
  std::vector<Calibration> back;
  ASSERT_TRUE(ReadCalibrations(path, &back, &error)) << error;
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[0].IsUsable());
  EXPECT_NEAR(back[0].radars[0].azimuth_correction_rad, DegToRad(-5.12), 1e-15);
  EXPECT_EQ(back[0].radars[0].detections_used, 1280);
  EXPECT_EQ(back[0].radars[0].detections, 1290);
  EXPECT_EQ(back[0].radars[0].outliers, 3);
  EXPECT_FALSE(back[1].IsUsable());
  EXPECT_TRUE(std::isnan(back[1].radars[0].azimuth_correction_rad));

  // A schema 1 file ("id", "measurements_used") still reads.
  ASSERT_TRUE(ParseCalibrations(
      R"({"format_version": 1, "results": [{"estimator": "batch",
          "status": "converged", "radars": [{"id": "R1",
          "azimuth_correction_deg": -5.12, "measurements_used": 7,
          "outliers": 1}]}]})",
      "old", &back, &error))
      << error;
  EXPECT_EQ(back[0].radars[0].id, "R1");
  EXPECT_EQ(back[0].radars[0].detections_used, 7);
}

TEST_F(IoTest, TruthRoundTrip) {
  SimulationTruth truth;
  truth.problem = "p";
  truth.seed = 42;
  truth.target_height_m = 20.0;
  RadarTruth r;
  r.id = "R1";
  r.azimuth_bias_rad = DegToRad(7.3);
  r.range_bias_m = -2.0;
  r.time_offset_s = 0.25;
  r.azimuth_sigma_rad = DegToRad(1.2);
  truth.radars = {r};
  // A second radar with every model deviation on; the first has none, and its
  // entry must not mention them.
  RadarTruth d = r;
  d.id = "R2";
  d.azimuth_noise_dof = 3.0;
  d.range_noise_dof = 5.0;
  d.azimuth_harmonic1_cos_rad = DegToRad(0.3);
  d.azimuth_harmonic1_sin_rad = DegToRad(0.4);
  d.azimuth_harmonic2_cos_rad = DegToRad(-0.2);
  d.azimuth_harmonic2_sin_rad = DegToRad(0.1);
  d.azimuth_range_slope_rad_per_m = DegToRad(0.3) / 1000.0;
  d.tilt_rad = DegToRad(1.0);
  d.tilt_direction_rad = DegToRad(45.0);
  truth.radars.push_back(d);
  truth.stated_sigma_scale = 0.77;
  const std::string text = TruthToJson(truth);
  EXPECT_EQ(text.find("tilt_deg"), text.rfind("tilt_deg"));  // R2 only
  EXPECT_NE(text.find("\"azimuth_range_slope_deg_per_km\": 0.3"),
            std::string::npos)
      << text;
  const std::string path = (dir_ / "truth.json").string();
  std::string error;
  ASSERT_TRUE(WriteTruth(path, truth, &error)) << error;
  SimulationTruth back;
  ASSERT_TRUE(ReadTruth(path, &back, &error)) << error;
  EXPECT_EQ(back.seed, 42u);
  EXPECT_NEAR(back.radars[0].azimuth_bias_rad, DegToRad(7.3), 1e-15);
  EXPECT_DOUBLE_EQ(back.radars[0].range_bias_m, -2.0);
  EXPECT_DOUBLE_EQ(back.radars[0].time_offset_s, 0.25);
  EXPECT_EQ(back.radars[0].tilt_rad, 0.0);
  EXPECT_DOUBLE_EQ(back.stated_sigma_scale, 0.77);
  ASSERT_EQ(back.radars.size(), 2u);
  const RadarTruth& b = back.radars[1];
  EXPECT_EQ(b.azimuth_noise_dof, 3.0);
  EXPECT_EQ(b.range_noise_dof, 5.0);
  EXPECT_NEAR(b.azimuth_harmonic1_cos_rad, DegToRad(0.3), 1e-15);
  EXPECT_NEAR(b.azimuth_harmonic1_sin_rad, DegToRad(0.4), 1e-15);
  EXPECT_NEAR(b.azimuth_harmonic2_cos_rad, DegToRad(-0.2), 1e-15);
  EXPECT_NEAR(b.azimuth_harmonic2_sin_rad, DegToRad(0.1), 1e-15);
  EXPECT_NEAR(b.azimuth_range_slope_rad_per_m, DegToRad(0.3) / 1000.0, 1e-18);
  EXPECT_NEAR(b.tilt_rad, DegToRad(1.0), 1e-15);
  EXPECT_NEAR(b.tilt_direction_rad, DegToRad(45.0), 1e-15);
  // Without a stated scale the key is absent and reads back as NaN.
  truth.stated_sigma_scale = kNaN;
  EXPECT_EQ(TruthToJson(truth).find("stated_sigma_scale"), std::string::npos);
}

TEST_F(IoTest, AtomicWriteLeavesNothingOnFailure) {
  std::string error;
  const std::string path = (dir_ / "missing" / "out.json").string();
  EXPECT_FALSE(WriteFileAtomically(path, "{}", &error));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "missing"));
  const std::string good = (dir_ / "out.json").string();
  ASSERT_TRUE(WriteFileAtomically(good, "first", &error)) << error;
  ASSERT_TRUE(WriteFileAtomically(good, "second", &error)) << error;
  std::string content;
  ASSERT_TRUE(ReadFileToString(good, &content, &error));
  EXPECT_EQ(content, "second");
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) {
    (void)entry;
    ++files;
  }
  EXPECT_EQ(files, 1);  // no temporary left behind
}

TEST(ParseFiniteDouble, AcceptsDecimalsRejectsTheRest) {
  double v = 0.0;
  EXPECT_TRUE(ParseFiniteDouble("12.5", &v));
  EXPECT_DOUBLE_EQ(v, 12.5);
  EXPECT_TRUE(ParseFiniteDouble("-1e-3", &v));
  EXPECT_TRUE(ParseFiniteDouble(".5", &v));
  for (const char* bad :
       {"", "nan", "NaN", "inf", "-inf", "0x10", "1.5x", "1,5", " ", "1e999"}) {
    EXPECT_FALSE(ParseFiniteDouble(bad, &v)) << bad;
  }
}

// A JSON document nested far deeper than any input needs is refused before a
// value is built, with the pointer where it goes too deep; nothing recurses.
TEST_F(IoTest, JsonNestingIsCappedWithAPointer) {
  const int depth = 100000;
  const std::string path =
      Write("deep.json", "{\"radars\": " + std::string(depth, '[') +
                             std::string(depth, ']') + "}");
  Network network;
  std::string error;
  EXPECT_FALSE(ReadNetwork(path, &network, &error));
  std::string pointer = "/radars";
  for (int i = 0; i < 63; ++i) pointer += "/0";
  EXPECT_EQ(error, path + ":" + pointer + ": nesting deeper than 64 levels");
  // 64 levels are fine (and then fail as what they are).
  const std::string ok =
      Write("ok.json", "{\"radars\": " + std::string(63, '[') +
                           std::string(63, ']') + "}");
  EXPECT_FALSE(ReadNetwork(ok, &network, &error));
  EXPECT_EQ(error.find("nesting"), std::string::npos) << error;
}

TEST_F(IoTest, JsonErrorsAreOneLineWithEscapedPointers) {
  Network network;
  std::string error;
  // RFC 6901 escapes, then control characters.
  const std::string path =
      Write("keys.json", R"({"radars": [{"id": "R1", "east_m": 0, "north_m": 0,
        "up_m": 0, "a/b~c\nd": 1}]})");
  EXPECT_FALSE(ReadNetwork(path, &network, &error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_NE(error.find(":/radars/0/a~1b~0c\\nd: unknown key"),
            std::string::npos)
      << error;
  // A duplicate key is an error, not "the last one wins".
  const std::string duplicate =
      Write("dup.json", R"({"radars": [{"id": "R1", "id": "R2", "east_m": 0,
        "north_m": 0, "up_m": 0}]})");
  EXPECT_FALSE(ReadNetwork(duplicate, &network, &error));
  EXPECT_EQ(error, duplicate + ":/radars/0/id: duplicate key \"id\"");
  // A mistyped value is described, never printed whole.
  std::string items = "1";
  for (int i = 0; i < 50000; ++i) items += ",1";
  const std::string list =
      Write("list.json", "{\"radars\": [{\"id\": \"R1\", \"east_m\": [" +
                             items + "], \"north_m\": 0, \"up_m\": 0}]}");
  EXPECT_FALSE(ReadNetwork(list, &network, &error));
  EXPECT_EQ(error, list +
                       ":/radars/0/east_m: must be a number, got a list of "
                       "50001 items");
}

TEST(Printable, EscapesControlCharactersAndCutsLongText) {
  EXPECT_EQ(Printable("a\nb\tc\r\x01"), "a\\nb\\tc\\r\\x01");
  EXPECT_EQ(Printable(std::string(100, 'x'), 10), std::string(10, 'x') + "...");
  EXPECT_EQ(Printable("R1"), "R1");
}

TEST_F(IoTest, InputsThatAreNotFilesOrTooLargeAreRefused) {
  std::string content, error;
  EXPECT_FALSE(ReadFileToString("/dev/zero", &content, &error));
  EXPECT_EQ(error,
            "/dev/zero:0: is not a regular file or a pipe (a device or "
            "a socket); give a file");
  const std::string big = Write("big.txt", std::string(3 << 20, 'x'));
  EXPECT_FALSE(ReadFileToString(big, &content, &error, 2u << 20));
  EXPECT_EQ(error, big + ":0: larger than the 2 MiB this input may have");
  EXPECT_TRUE(content.empty());
  // A pipe is read, and its length checked as it arrives.
  const std::string fifo = (dir_ / "pipe").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { std::ofstream(fifo) << "time_s,radar_id\n"; });
  EXPECT_TRUE(ReadFileToString(fifo, &content, &error)) << error;
  writer.join();
  EXPECT_EQ(content, "time_s,radar_id\n");
}

TEST_F(IoTest, CsvReaderStreamsAndRefusesEndlessLines) {
  const std::string path =
      Write("m.csv", "\xEF\xBB\xBF# comment\r\na,b\r\n1,2\r\n\r\n3, 4\r\n");
  CsvReader reader;
  std::string error;
  ASSERT_TRUE(reader.Open(path, &error)) << error;
  EXPECT_EQ(reader.header(), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(reader.header_line(), 2);
  std::vector<std::string_view> fields;
  int line = 0;
  ASSERT_TRUE(reader.Next(&fields, &line, &error));
  EXPECT_EQ(line, 3);
  EXPECT_EQ(fields[1], "2");
  ASSERT_TRUE(reader.Next(&fields, &line, &error));
  EXPECT_EQ(line, 5);
  EXPECT_EQ(fields[1], "4");
  EXPECT_FALSE(reader.Next(&fields, &line, &error));
  EXPECT_EQ(error, "");
  // A line that never ends is stopped after 1 MiB, not read into memory.
  const std::string endless =
      Write("endless.csv", "a,b\n1," + std::string(3 << 20, '7'));
  CsvReader endless_reader;
  ASSERT_TRUE(endless_reader.Open(endless, &error)) << error;
  EXPECT_FALSE(endless_reader.Next(&fields, &line, &error));
  EXPECT_EQ(error,
            endless + ":2: line longer than 1 MiB (is this a CSV file?)");
}

TEST_F(IoTest, MeasurementsOutsideTheirPlausibleRangeAreRefused) {
  Network network;
  network.radars = {{"A"}, {"B"}};
  std::vector<Measurement> m;
  std::string error;
  const std::string header = "time_s,radar_id,range_m,azimuth_deg\n";
  const std::string good = "0,A,100,1\n1,B,100,2\n";
  EXPECT_FALSE(ReadMeasurements(
      Write("t.csv", header + good + "1e11,A,100,1\n"), network, &m, &error));
  EXPECT_NE(error.find(":4: time_s must lie in [-1e+10, 1e+10]"),
            std::string::npos)
      << error;
  EXPECT_FALSE(ReadMeasurements(
      Write("r.csv", header + good + "2,A,1000001,1\n"), network, &m, &error));
  EXPECT_NE(error.find(":4: range_m must lie in"), std::string::npos) << error;
  // UNIX stamps are fine; mixing them with relative stamps is not.
  EXPECT_TRUE(ReadMeasurements(
      Write("unix.csv", header + "1765680000.25,A,100,1\n1765680001,B,100,2\n"),
      network, &m, &error))
      << error;
  EXPECT_FALSE(ReadMeasurements(
      Write("mixed.csv", header + good + "1765680000.25,A,100,1\n"), network,
      &m, &error));
  EXPECT_NE(error.find(":4: time_s 1765680000.25 is "), std::string::npos)
      << error;
  EXPECT_NE(error.find("(line 2); one log may span at most 366 days"),
            std::string::npos)
      << error;
}

TEST_F(IoTest, MeasurementsAreSortedInPlaceKeepingTiesInFileOrder) {
  Network network;
  network.radars = {{"A"}, {"B"}};
  std::vector<Measurement> m;
  std::string error;
  ASSERT_TRUE(ReadMeasurements(
      Write("u.csv",
            "time_s,radar_id,range_m,azimuth_deg\n5,A,1,0\n1,B,2,0\n5,B,3,0\n"
            "0,A,4,0\n1,A,5,0\n"),
      network, &m, &error))
      << error;
  std::vector<double> ranges;
  for (const Measurement& row : m) ranges.push_back(row.range_m);
  EXPECT_EQ(ranges, (std::vector<double>{4, 2, 5, 1, 3}));
  EXPECT_EQ(m[1].line, 3);
}

// The in-memory readers (the fuzz harnesses' entry points, tests/fuzz/) give
// what the file readers give, name the input as told, and keep the limits.
TEST_F(IoTest, TextReadersAgreeWithFileReaders) {
  std::string error;
  Network from_file, from_text;
  ASSERT_TRUE(ReadNetwork(Write("n.json", kNetwork), &from_file, &error));
  ASSERT_TRUE(ParseNetwork(kNetwork, "text", &from_text, &error)) << error;
  ASSERT_EQ(from_text.radars.size(), 2u);
  EXPECT_EQ(from_text.radars[1].position_enu_m,
            from_file.radars[1].position_enu_m);
  EXPECT_FALSE(ParseNetwork("{\"radars\": [}", "text", &from_text, &error));
  EXPECT_EQ(error.rfind("text:1: invalid JSON", 0), 0u) << error;
  EXPECT_FALSE(
      ParseNetwork(std::string(65u << 20, ' '), "big", &from_text, &error));
  EXPECT_EQ(error, "big:0: larger than the 64 MiB this input may have");

  // Rows spanning several 64 KiB read chunks, one row cut at a chunk edge.
  std::string csv = "time_s,radar_id,range_m,azimuth_deg\n";
  for (int i = 0; i < 5000; ++i)
    csv += std::to_string(5000 - i) + ".25,R" + std::to_string(1 + i % 2) +
           ",1000.5,12.25\n";
  std::vector<Measurement> rows_file, rows_text;
  ASSERT_TRUE(
      ReadMeasurements(Write("m.csv", csv), from_file, &rows_file, &error))
      << error;
  ASSERT_TRUE(ParseMeasurements(csv, "m", from_file, &rows_text, &error))
      << error;
  ASSERT_EQ(rows_text.size(), 5000u);
  for (size_t i = 0; i < rows_text.size(); ++i) {
    EXPECT_EQ(rows_text[i].time_s, rows_file[i].time_s);
    EXPECT_EQ(rows_text[i].radar, rows_file[i].radar);
  }
  EXPECT_FALSE(ParseMeasurements(csv + "1,R3,5,5\n", "m", from_file, &rows_text,
                                 &error));
  EXPECT_EQ(error.rfind("m:5002: unknown radar id 'R3'", 0), 0u) << error;
  EXPECT_FALSE(ParseMeasurements(
      "time_s,radar_id,range_m,azimuth_deg\n1," + std::string(3 << 20, '7'),
      "m", from_file, &rows_text, &error));
  EXPECT_EQ(error, "m:2: line longer than 1 MiB (is this a CSV file?)");
  EXPECT_FALSE(ParseMeasurements("", "m", from_file, &rows_text, &error));
  EXPECT_EQ(error.rfind("m:0: empty file", 0), 0u) << error;

  Calibration c;
  c.estimator = "batch";
  c.status = CalibrationStatus::kConverged;
  RadarCalibration r;
  r.id = "R1";
  r.azimuth_correction_rad = DegToRad(-5.0);
  c.radars.push_back(r);
  std::vector<Calibration> results;
  ASSERT_TRUE(ParseCalibrations(CalibrationsToJson(Network(), {c}), "c",
                                &results, &error))
      << error;
  ASSERT_EQ(results.size(), 1u);
  EXPECT_NEAR(RadToDeg(results[0].radars[0].azimuth_correction_rad), -5.0,
              1e-9);
  EXPECT_FALSE(ParseCalibrations("{}", "c", &results, &error));
  EXPECT_EQ(error, "c:/results: required list is missing");
}

}  // namespace
}  // namespace radarcal

namespace radarcal {
namespace {

// Free text in an output table (a study's model columns, "harmonic,range")
// is quoted as RFC 4180 has it, so that pandas reads one cell; plain text is
// left as it is.
TEST(CsvLineTest, QuotedCellsHoldCommasAndQuotes) {
  std::string csv;
  CsvLine line;
  line.Quoted("harmonic,range").Quoted("auto: constant").Quoted("a \"b\"");
  line.Quoted("").Text("1");
  line.AppendTo(&csv);
  EXPECT_EQ(csv, "\"harmonic,range\",auto: constant,\"a \"\"b\"\"\",,1\n");
}

// FormatFixed rounds by integer arithmetic where it can; it must print what
// std::to_chars prints (the exact binary value rounded, ties to even), less
// the sign of a value that rounds to zero.
std::string ToCharsFixed(double value, int decimals) {
  char buffer[400];
  const auto [end, status] =
      std::to_chars(buffer, buffer + sizeof(buffer), value,
                    std::chars_format::fixed, decimals);
  std::string text(buffer, status == std::errc() ? end : buffer);
  if (!text.empty() && text[0] == '-' &&
      text.find_first_not_of("-0.") == std::string::npos)
    text.erase(0, 1);
  return text;
}

TEST(FormatFixed, PrintsWhatToCharsPrints) {
  std::mt19937_64 random(18);
  std::uniform_int_distribution<int> decimals(0, 19);
  std::uniform_real_distribution<double> exponent(-12.0, 19.0);
  int checked = 0;
  const auto check = [&](double value, int d) {
    ASSERT_EQ(FormatFixed(value, d), ToCharsFixed(value, d))
        << std::hexfloat << value << " with " << d << " decimals";
    std::string csv;
    CsvLine().Fixed(value, d).AppendTo(&csv);
    ASSERT_EQ(csv, ToCharsFixed(value, d) + "\n");
    ++checked;
  };
  for (int i = 0; i < 300000; ++i) {
    // Values over 31 decades, both signs; and any bit pattern that is finite.
    const double magnitude = std::pow(10.0, exponent(random));
    check(random() % 2 ? magnitude : -magnitude, decimals(random));
    uint64_t bits = random();
    double any;
    std::memcpy(&any, &bits, sizeof(any));
    if (std::isfinite(any)) check(any, decimals(random));
  }
  // Exact ties (k / 2^j has j binary digits, so a tie at fewer decimals),
  // their neighbours, and values next to the limits of the integer path.
  for (int j = 1; j <= 24; ++j) {
    for (int k = -64; k <= 64; ++k) {
      const double tie = std::ldexp(k, -j);
      for (int d = 0; d <= j && d <= 19; ++d) {
        check(tie, d);
        check(std::nextafter(tie, 1e300), d);
        check(std::nextafter(tie, -1e300), d);
      }
    }
  }
  for (int d = 0; d <= 19; ++d) {
    const double limit = std::ldexp(1.0, 63) / std::pow(10.0, d);
    for (double v : {limit, std::nextafter(limit, 0.0), limit * 0.5,
                     limit * 2.0, -limit, 0.0, -0.0, 5e-324, -5e-324, 1e308,
                     -1e308, 0.5, 1.5, 2.5, -2.5, 9.5, 0.125, 0.375})
      check(v, d);
  }
  for (int d : {20, 25, 60}) check(0.1, d), check(-123.456, d);
  EXPECT_EQ(FormatFixed(-0.0004, 3), "0.000");
  EXPECT_EQ(FormatFixed(2.5, 0), "2");
  EXPECT_EQ(FormatFixed(0.125, 2), "0.12");
  EXPECT_EQ(FormatFixed(-1.25, 1), "-1.2");
  EXPECT_EQ(FormatFixed(std::nan(""), 3), "nan");
  EXPECT_EQ(FormatFixed(-INFINITY, 3), "-inf");
  EXPECT_GT(checked, 400000);
}

}  // namespace
}  // namespace radarcal
