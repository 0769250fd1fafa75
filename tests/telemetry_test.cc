// The drone log: the reader refuses bad input with path:line, the batch
// problem recovers the log's clock offset, and a log of another flight is
// refused with a warning.
#include "radarcal/estimators/telemetry.h"

#include <gtest/gtest.h>

#include <fstream>

#include "radarcal/estimators/batch.h"
#include "radarcal/io/telemetry.h"
#include "radarcal/sim/telemetry_sim.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;
using testing::SimulateOrFail;

Network WithOrigin() {
  Network network;
  network.origin = GeodeticPoint{54.352, 18.6466, 10.0};
  network.radars.push_back({"R1"});
  return network;
}

std::string ReadError(const std::string& text,
                      const std::string& mapping = "") {
  const std::string path = ::testing::TempDir() + "/drone_log.csv";
  std::ofstream(path) << text;
  TelemetryColumns columns;
  std::string error;
  EXPECT_TRUE(columns.Parse(mapping, &error)) << error;
  DroneTelemetry log;
  EXPECT_FALSE(ReadDroneLog(path, columns, WithOrigin(), &log, &error));
  return error.substr(error.find("drone_log.csv"));
}

TEST(DroneLogReader, RefusesBadInputWithItsLine) {
  const std::string head = "time_s,lat_deg,lon_deg,height_ellipsoid_m\n";
  EXPECT_EQ(ReadError(head + "0,54.35,18.64,30\n1,54.35,x,30\n"),
            "drone_log.csv:3: lon_deg 'x' is not a finite number");
  EXPECT_EQ(ReadError(head + "0,94.35,18.64,30\n1,54.35,18.64,30\n"),
            "drone_log.csv:2: time, lat_deg (|.| <= 90), lon_deg (|.| <= 180) "
            "or height out of range");
  EXPECT_EQ(ReadError(head + "1,54.35,18.64,30\n1,54.35,18.64,30\n"),
            "drone_log.csv:3: time does not increase");
  EXPECT_EQ(ReadError(head + "1,54.35,18.64,30\n"),
            "drone_log.csv:2: a drone log needs at least 2 fixes");
  EXPECT_NE(ReadError("time_s,lat_deg,lon_deg\n0,54,18\n")
                .find(":1: the header needs exactly one of height_ellipsoid_m "
                      "and height_above_origin_m"),
            std::string::npos);
  EXPECT_NE(
      ReadError("t,Lat,Lng,h\n0,54,18,1\n", "time_s=t,lat_deg=Lat,lon_deg=Lng")
          .find("needs exactly one of height_ellipsoid_m"),
      std::string::npos);
  EXPECT_NE(ReadError(head + "0,54.35,18.64,30,\n").find("drone_log.csv:2:"),
            std::string::npos);
  TelemetryColumns columns;
  std::string why;
  EXPECT_FALSE(columns.Parse("latitude=Lat", &why));
}

TEST(DroneLogReader, MapsColumnsAndHeights) {
  const std::string path = ::testing::TempDir() + "/mapped_log.csv";
  std::ofstream(path) << "# PX4 export\nT,Lat,Lng,Rel,hacc\n"
                         "0,54.352,18.6466,25,2\n0.2,54.3521,18.6466,26,2\n";
  TelemetryColumns columns;
  std::string error;
  ASSERT_TRUE(columns.Parse(
      "time_s=T,lat_deg=Lat,lon_deg=Lng,height_above_origin_m=Rel,sigma_h_m="
      "hacc",
      &error));
  DroneTelemetry log;
  ASSERT_TRUE(ReadDroneLog(path, columns, WithOrigin(), &log, &error)) << error;
  ASSERT_EQ(log.fixes.size(), 2u);
  EXPECT_NEAR(log.fixes[0].position_enu_m.norm() - 25.0, 0.0, 1e-6);
  EXPECT_NEAR(log.fixes[1].position_enu_m.y(), 11.13, 0.05);
  EXPECT_EQ(log.fixes[1].position_enu_m.z(), 26.0);
  EXPECT_EQ(log.fixes[1].sigma_enu_m.x(), 2.0);
  EXPECT_TRUE(std::isnan(log.fixes[1].sigma_enu_m.z()));
  EXPECT_EQ(log.fixes[1].line, 4);
}

// The reader on a text in memory (the fuzz harness's entry) gives what it
// gives on the file, and names the text by the name it is given.
TEST(DroneLogReader, TextAndFileReadAlike) {
  const std::string text =
      "time_s,lat_deg,lon_deg,height_ellipsoid_m,sigma_h_m\n"
      "0,54.352,18.6466,25,2\n0.2,54.3521,18.6466,26,\n";
  const std::string path = ::testing::TempDir() + "/text_log.csv";
  std::ofstream(path) << text;
  const TelemetryColumns columns;
  DroneTelemetry from_file, from_text;
  std::string error;
  ASSERT_TRUE(ReadDroneLog(path, columns, WithOrigin(), &from_file, &error))
      << error;
  ASSERT_TRUE(
      ParseDroneLog(text, "log", columns, WithOrigin(), &from_text, &error))
      << error;
  ASSERT_EQ(from_text.fixes.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(from_text.fixes[i].position_enu_m,
              from_file.fixes[i].position_enu_m);
    EXPECT_EQ(from_text.fixes[i].line, from_file.fixes[i].line);
  }
  EXPECT_EQ(from_text.fixes[0].sigma_enu_m.x(), 2.0);
  EXPECT_FALSE(ParseDroneLog(text + "0.1,54.35,18.64,30,\n", "log", columns,
                             WithOrigin(), &from_text, &error));
  EXPECT_EQ(error, "log:4: time does not increase");
  EXPECT_FALSE(
      ParseDroneLog(text, "log", columns, Network(), &from_text, &error));
  EXPECT_EQ(error.rfind("log: ", 0), 0u) << error;
}

// A paper flight with almost noise-free radars and a noise-free log whose
// clock is 10 s late.
FlightLog FlightWithLog(double clock_offset_s, double log_start_s,
                        SimulatedFlight* flight) {
  Problem problem = LoadProblem("paper_4radar");
  for (ProblemRadar& r : problem.radars) {
    r.sensor.range_sigma_m = Distribution::Fixed(1e-3);
    r.sensor.azimuth_sigma_deg = Distribution::Fixed(1e-4);
  }
  *flight = SimulateOrFail(problem, 7);
  TelemetrySimOptions options;
  options.sigma_h_m = options.sigma_v_m = 0.0;
  options.clock_offset_s = clock_offset_s;
  options.start_s = log_start_s;
  options.write_sigmas = false;
  FlightLog log = flight->log;
  log.telemetry = SimulateTelemetry(flight->path, 7, options);
  return log;
}

TEST(Telemetry, RecoversATenSecondClockOffsetOnANoiseFreeFlight) {
  SimulatedFlight flight;
  const FlightLog log = FlightWithLog(10.0, 0.0, &flight);
  const TelemetryCheck check = CheckTelemetry(log, TelemetryModel());
  EXPECT_TRUE(check.usable);
  EXPECT_NEAR(check.clock_offset_s, 10.0, 0.25);
  BatchOptions options;
  options.model.target_height_m = 20.0;
  options.model.telemetry.default_sigma_m = 0.5;
  const BatchResult result = CalibrateBatch(log, options);
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_GT(result.calibration.telemetry_fixes, 3000);
  EXPECT_NEAR(result.calibration.telemetry_clock_offset_s, 10.0, 0.01);
  for (size_t r = 0; r < flight.truth.radars.size(); ++r) {
    EXPECT_NEAR(result.calibration.radars[r].azimuth_correction_rad,
                -flight.truth.radars[r].azimuth_bias_rad, 1e-4);
  }
}

TEST(Telemetry, ALogOfAnotherFlightIsRefusedWithAWarning) {
  SimulatedFlight flight;
  FlightLog log = FlightWithLog(0.0, 0.0, &flight);
  for (TelemetryFix& fix : log.telemetry.fixes)
    fix.position_enu_m += Eigen::Vector3d(400.0, -300.0, 0.0);
  const TelemetryCheck check = CheckTelemetry(log, TelemetryModel());
  EXPECT_FALSE(check.usable);
  ASSERT_EQ(check.warnings.size(), 1u);
  EXPECT_NE(check.warnings[0].find("not used"), std::string::npos);
  const BatchResult result = CalibrateBatch(log, BatchOptions());
  EXPECT_TRUE(result.calibration.IsUsable());
  EXPECT_EQ(result.calibration.telemetry_fixes, 0);
}

TEST(Telemetry, ALateLogIsUsedWithAWarning) {
  SimulatedFlight flight;
  const FlightLog log = FlightWithLog(0.0, 400.0, &flight);
  const TelemetryCheck check = CheckTelemetry(log, TelemetryModel());
  EXPECT_TRUE(check.usable);
  ASSERT_EQ(check.warnings.size(), 1u);
  EXPECT_NE(check.warnings[0].find("covers only"), std::string::npos);
}

}  // namespace
}  // namespace radarcal
