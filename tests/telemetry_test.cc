// The drone log: the reader refuses bad input with path:line, the batch
// problem recovers the log's clock offset, a log of another flight is refused
// with a warning, the fixes' sigma is estimated when the log states none, and
// one radar with a log is calibrated (exactly on a noise-free flight) and
// bounded, while one radar without a log is a clear error.
#include "radarcal/estimators/telemetry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/io/telemetry.h"
#include "radarcal/sim/telemetry_sim.h"
#include "radarcal/study/simulated_crlb.h"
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
  // The fuzzer's: a fix at 86 deg south, 15,000 km from the origin.
  EXPECT_EQ(ReadError(head + "0,54.35,18.64,30\n1,-86,18.7,26\n"),
            "drone_log.csv:3: fix too far from the network origin (ENU beyond "
            "1,000 km, or up beyond 20 km)");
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

// One radar (R1 of the paper's square) and a straight leg, linear in time as
// the knots model it, flown with a drone log whose clock is 10 s late; radar
// and log noise-free unless `sigma` says otherwise.
SimulatedFlight OneRadarFlight(double bias_deg, double log_sigma_m = 0.0) {
  Problem problem = testing::SquareNetworkProblem("one_radar");
  problem.radars.resize(1);
  SensorModel& sensor = problem.radars[0].sensor;
  sensor.range_sigma_m = Distribution::Fixed(0.0);
  sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
  sensor.azimuth_bias_deg = Distribution::Fixed(bias_deg);
  problem.route.waypoints_enu_m = {{-700.0, -500.0}, {500.0, 650.0}};
  problem.route.height_m = 20.0;
  TelemetrySimOptions log;
  log.sigma_h_m = log.sigma_v_m = log_sigma_m;
  log.clock_offset_s = 10.0;
  log.write_sigmas = false;
  problem.drone_log = log;
  return SimulateOrFail(problem, 3);
}

TEST(Telemetry, OneRadarWithANoiseFreeLogIsExact) {
  for (double bias_deg : {14.9, -175.0, 180.0}) {
    const SimulatedFlight flight = OneRadarFlight(bias_deg);
    ASSERT_EQ(flight.log.RadarsSeen(), 1);
    BatchOptions options;
    options.model.target_height_m = 20.0;
    const BatchResult result = CalibrateBatch(flight.log, options);
    ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    const double error_deg =
        RadToDeg(WrapToPi(result.calibration.radars[0].azimuth_correction_rad +
                          flight.truth.radars[0].azimuth_bias_rad));
    EXPECT_NEAR(error_deg, 0.0, 1e-6) << "bias " << bias_deg;
    EXPECT_NEAR(result.calibration.telemetry_clock_offset_s, 10.0, 1e-6);
    EXPECT_EQ(result.calibration.radars[0].outliers, 0);
  }
}

// The batch calibration of `log` fails with a message containing `text`.
void ExpectFailureSaying(const FlightLog& log, const std::string& text) {
  const BatchResult result = CalibrateBatch(log, BatchOptions());
  EXPECT_FALSE(result.calibration.IsUsable());
  EXPECT_NE(result.calibration.message.find(text), std::string::npos)
      << result.calibration.message;
}

TEST(Telemetry, OneRadarWithoutALogIsAClearError) {
  SimulatedFlight flight = OneRadarFlight(5.0);
  flight.log.telemetry = DroneTelemetry();
  ExpectFailureSaying(flight.log, "--drone_log");
}

// The single-radar problem's log moved 125 m: at a clock offset of 17 s it
// still explains a third of the radar's ranges, but not those it covers.
TEST(Telemetry, OneRadarWithALogOfAnotherFlightFailsSayingSo) {
  SimulatedFlight flight = SimulateOrFail(LoadProblem("single_radar_log"), 5);
  for (TelemetryFix& fix : flight.log.telemetry.fixes)
    fix.position_enu_m += Eigen::Vector3d(100.0, -75.0, 0.0);
  const TelemetryCheck check = CheckTelemetry(flight.log, TelemetryModel());
  EXPECT_GT(check.range_share, 0.3);
  EXPECT_FALSE(check.usable);
  ExpectFailureSaying(flight.log, "not usable");
}

TEST(Telemetry, OneRadarWithALateLogIsCalibratedWithWarnings) {
  SimulatedFlight flight = SimulateOrFail(LoadProblem("single_radar_log"), 5);
  std::vector<TelemetryFix>& fixes = flight.log.telemetry.fixes;
  fixes.erase(fixes.begin(), fixes.begin() + fixes.size() / 2);
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  const std::vector<std::string>& w = result.calibration.warnings;
  auto warns = [&](const std::string& text) {
    return std::any_of(w.begin(), w.end(), [&](const std::string& s) {
      return s.find(text) != std::string::npos;
    });
  };
  EXPECT_TRUE(warns("covers only"));
  EXPECT_TRUE(warns("clock is off by about 10"));
  // Half the log still fixes the bias to a few of its sigmas.
  const RadarCalibration& r = result.calibration.radars[0];
  EXPECT_LT(std::abs(WrapToPi(r.azimuth_correction_rad +
                              flight.truth.radars[0].azimuth_bias_rad)),
            4.0 * r.azimuth_correction_sigma_rad);
}

// A 5 Hz log of the paper's route (its turns included) without sigmas.
TEST(Telemetry, EstimatesTheFixSigmaTheLogDoesNotState) {
  const SimulatedFlight flight =
      SimulateOrFail(LoadProblem("paper_4radar"), 11);
  TelemetrySimOptions options;
  options.sigma_h_m = 3.0;
  options.sigma_v_m = 1.5;
  options.write_sigmas = false;
  const DroneTelemetry log = SimulateTelemetry(flight.path, 11, options);
  double sigma_h = 0.0, sigma_v = 0.0;
  ASSERT_TRUE(EstimateFixSigma(log, &sigma_h, &sigma_v));
  // About 6400 (3200) second differences: sd of the estimate ~1.5%.
  EXPECT_NEAR(sigma_h, 3.0, 0.15);
  EXPECT_NEAR(sigma_v, 1.5, 0.075);
  DroneTelemetry few;
  few.fixes.assign(log.fixes.begin(), log.fixes.begin() + kMinFixTriples);
  EXPECT_FALSE(EstimateFixSigma(few, &sigma_h, &sigma_v));

  FlightLog with_log = flight.log;
  with_log.telemetry = log;
  const BatchResult result = CalibrateBatch(with_log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_TRUE(result.calibration.telemetry_fix_sigma_estimated);
  EXPECT_NEAR(result.calibration.telemetry_fix_sigma_m.x(), 3.0, 0.15);
  EXPECT_NEAR(result.calibration.telemetry_fix_sigma_m.y(), 1.5, 0.075);
  BatchOptions stated;
  stated.model.telemetry.estimate_sigma = false;
  const BatchResult by_default = CalibrateBatch(with_log, stated);
  EXPECT_FALSE(by_default.calibration.telemetry_fix_sigma_estimated);
  EXPECT_EQ(by_default.calibration.telemetry_fix_sigma_m.x(),
            stated.model.telemetry.default_sigma_m);
}

// The bound of the single-radar problem at its truth: with the log near the
// azimuth-only floor sigma_A / sqrt(N) (the log's 3 m fixes cost a little);
// without it the bias turns the whole path about the radar, held only by the
// motion and height priors: ~94 floors on this flight.
TEST(Telemetry, TheBoundKnowsOneRadarWithALog) {
  SimulatedFlight flight = SimulateOrFail(LoadProblem("single_radar_log"), 5);
  const double floor_rad = flight.truth.radars[0].azimuth_sigma_rad /
                           std::sqrt(flight.log.measurements.size());
  const CrlbResult with_log = CrlbAtTruth(flight, BatchModel());
  ASSERT_FALSE(with_log.singular);
  EXPECT_GE(with_log.azimuth_bias_sigma_rad[0], 0.999 * floor_rad);
  EXPECT_LE(with_log.azimuth_bias_sigma_rad[0], 1.2 * floor_rad);
  flight.log.telemetry = DroneTelemetry();
  const CrlbResult without = CrlbAtTruth(flight, BatchModel());
  EXPECT_TRUE(without.singular ||
              !(without.azimuth_bias_sigma_rad[0] < 20 * floor_rad))
      << without.azimuth_bias_sigma_rad[0] / floor_rad;
}

}  // namespace
}  // namespace radarcal
