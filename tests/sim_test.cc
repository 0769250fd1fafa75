// The simulator against analytic geometry: exact noise-free measurements, drawn
// noise statistics, fault gating, clock offset and range bias, route geometry,
// durations of the shipped paper problems, and determinism; the model
// deviations (Student-t noise, bearing harmonics, range slope, tilt, height
// profiles, stated sigmas), their pairing with paper_4radar, and the problem
// reader's errors for their keys.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "radarcal/core/angles.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/tables_io.h"
#include "radarcal/sim/simulator.h"
#include "test_util.h"

namespace radarcal {
namespace {

// Two radars and a straight, analytic route: p(t) = (-1500 + 10 t, 300, 20).
Problem StraightProblem() {
  Problem problem;
  problem.name = "straight";
  for (int i = 0; i < 2; ++i) {
    ProblemRadar radar;
    radar.id = i == 0 ? "A" : "B";
    radar.position_enu_m = i == 0 ? Eigen::Vector3d(0.0, 0.0, 2.0)
                                  : Eigen::Vector3d(800.0, -600.0, 5.0);
    radar.sensor.range_sigma_m = Distribution::Fixed(0.0);
    radar.sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
    radar.sensor.scan_rate_hz = Distribution::Fixed(i == 0 ? 1.0 : 0.7);
    radar.sensor.azimuth_bias_deg = Distribution::Fixed(i == 0 ? 7.5 : -170.0);
    problem.radars.push_back(radar);
  }
  problem.route.waypoints_enu_m = {{-1500.0, 300.0}, {1500.0, 300.0}};
  problem.route.speed_mps = 10.0;
  problem.route.height_m = 20.0;
  return problem;
}

Eigen::Vector3d StraightPosition(double t) {
  return {-1500.0 + 10.0 * t, 300.0, 20.0};
}

using testing::LoadProblem;
using testing::SimulateOrFail;

TEST(Simulator, NoiseFreeMatchesAnalyticRangeAndAzimuth) {
  const Problem problem = StraightProblem();
  const SimulatedFlight flight = SimulateOrFail(problem, 3);
  ASSERT_GT(flight.log.measurements.size(), 400u);
  for (const Measurement& m : flight.log.measurements) {
    const ProblemRadar& radar = problem.radars[m.radar];
    const Eigen::Vector3d d = StraightPosition(m.time_s) - radar.position_enu_m;
    EXPECT_NEAR(m.range_m, d.norm(), 1e-9);
    const double expected = std::atan2(d.x(), d.y()) +
                            flight.truth.radars[m.radar].azimuth_bias_rad;
    EXPECT_NEAR(WrapToPi(m.azimuth_rad - expected), 0.0, 1e-9);
    EXPECT_GE(m.azimuth_rad, 0.0);
    EXPECT_LT(m.azimuth_rad, 2.0 * kPi);
  }
  EXPECT_NEAR(flight.truth.flight_duration_s, 300.0, 1e-9);
  EXPECT_NEAR(RadToDeg(flight.truth.radars[1].azimuth_bias_rad), -170.0, 1e-9);
}

TEST(Simulator, ThreeDimensionalRadarMeasuresElevation) {
  Problem problem = StraightProblem();
  problem.radars[0].sensor.measures_elevation = true;
  problem.radars[0].sensor.elevation_sigma_deg = Distribution::Fixed(0.0);
  const SimulatedFlight flight = SimulateOrFail(problem, 4);
  int with_elevation = 0;
  for (const Measurement& m : flight.log.measurements) {
    if (m.radar != 0) {
      EXPECT_FALSE(m.HasElevation());
      continue;
    }
    const Eigen::Vector3d d =
        StraightPosition(m.time_s) - problem.radars[0].position_enu_m;
    EXPECT_NEAR(m.elevation_rad, std::atan2(d.z(), d.head<2>().norm()), 1e-9);
    ++with_elevation;
  }
  EXPECT_GT(with_elevation, 250);
}

TEST(Simulator, DrawnNoiseHasTheRequestedSigma) {
  Problem problem = StraightProblem();
  problem.route.waypoints_enu_m = {{-1500.0, 300.0}, {1500.0, 300.0}};
  problem.route.speed_mps =
      0.1;  // 30,000 s: over 10,000 scans per radar at 1 Hz
  problem.radars[0].sensor.range_sigma_m = Distribution::Fixed(1.2);
  problem.radars[0].sensor.azimuth_sigma_deg = Distribution::Fixed(0.8);
  const SimulatedFlight flight = SimulateOrFail(problem, 11);
  double sum_r = 0.0, sum_r2 = 0.0, sum_a = 0.0, sum_a2 = 0.0;
  int n = 0;
  for (const Measurement& m : flight.log.measurements) {
    if (m.radar != 0) continue;
    const Eigen::Vector3d d =
        flight.path.Position(m.time_s) - problem.radars[0].position_enu_m;
    const double er = m.range_m - d.norm();
    const double ea = WrapToPi(m.azimuth_rad - std::atan2(d.x(), d.y()) -
                               flight.truth.radars[0].azimuth_bias_rad);
    sum_r += er;
    sum_r2 += er * er;
    sum_a += ea;
    sum_a2 += ea * ea;
    ++n;
  }
  ASSERT_GE(n, 10000);
  const double sigma_r = std::sqrt(sum_r2 / n - std::pow(sum_r / n, 2));
  const double sigma_a =
      RadToDeg(std::sqrt(sum_a2 / n - std::pow(sum_a / n, 2)));
  EXPECT_NEAR(sigma_r / 1.2, 1.0, 0.05);
  EXPECT_NEAR(sigma_a / 0.8, 1.0, 0.05);
  EXPECT_NEAR(sum_r / n, 0.0, 0.05);
}

// Keys of (radar, time) for comparing two simulations of the same seed.
std::set<std::pair<int, double>> Keys(const SimulatedFlight& flight) {
  std::set<std::pair<int, double>> keys;
  for (const Measurement& m : flight.log.measurements)
    keys.insert({m.radar, m.time_s});
  return keys;
}

TEST(Simulator, DetectionRangeRemovesExactlyTheFarSamples) {
  Problem problem = StraightProblem();
  const SimulatedFlight all = SimulateOrFail(problem, 5);
  problem.faults.detection_range_m = 1000.0;
  const SimulatedFlight gated = SimulateOrFail(problem, 5);
  std::set<std::pair<int, double>> expected;
  for (const Measurement& m : all.log.measurements) {
    const double slant =
        (StraightPosition(m.time_s) - problem.radars[m.radar].position_enu_m)
            .norm();
    if (slant <= 1000.0) expected.insert({m.radar, m.time_s});
  }
  EXPECT_EQ(Keys(gated), expected);
  EXPECT_LT(expected.size(), all.log.measurements.size());
  EXPECT_GT(expected.size(), 0u);
}

TEST(Simulator, RadialSpeedGatingRemovesExactlyTheSlowSamples) {
  Problem problem = StraightProblem();
  const SimulatedFlight all = SimulateOrFail(problem, 6);
  problem.faults.min_radial_speed_mps = 2.0;
  const SimulatedFlight gated = SimulateOrFail(problem, 6);
  std::set<std::pair<int, double>> expected;
  for (const Measurement& m : all.log.measurements) {
    const Eigen::Vector3d d =
        StraightPosition(m.time_s) - problem.radars[m.radar].position_enu_m;
    const double radial = Eigen::Vector3d(10.0, 0.0, 0.0).dot(d) / d.norm();
    if (std::abs(radial) >= 2.0) expected.insert({m.radar, m.time_s});
  }
  EXPECT_EQ(Keys(gated), expected);
  EXPECT_LT(expected.size(), all.log.measurements.size());
  // The values of the surviving samples are unchanged: the same random numbers.
  EXPECT_DOUBLE_EQ(gated.log.measurements.back().range_m,
                   all.log.measurements.back().range_m);
}

TEST(Simulator, DetectionProbabilityAndClutterRates) {
  Problem problem = StraightProblem();
  problem.route.speed_mps = 1.0;  // 3,000 s
  problem.faults.detection_probability = 0.8;
  problem.faults.clutter_rate = 0.1;
  problem.faults.clutter_range_m = 100.0;
  const SimulatedFlight flight = SimulateOrFail(problem, 7);
  const double scans = 3000.0 * (1.0 + 0.7);
  EXPECT_NEAR(flight.log.measurements.size() / scans, 0.8, 0.03);
  int clutter = 0;
  for (bool c : flight.clutter) clutter += c;
  EXPECT_NEAR(static_cast<double>(clutter) / flight.clutter.size(), 0.1, 0.02);
  ASSERT_EQ(flight.clutter.size(), flight.log.measurements.size());
}

TEST(Simulator, ClockOffsetAndRangeBiasAppearAsSpecified) {
  Problem problem = StraightProblem();
  problem.radars[1].sensor.time_offset_s = Distribution::Fixed(0.4);
  problem.radars[1].sensor.range_bias_m = Distribution::Fixed(-3.0);
  const SimulatedFlight flight = SimulateOrFail(problem, 8);
  EXPECT_DOUBLE_EQ(flight.truth.radars[1].time_offset_s, 0.4);
  EXPECT_DOUBLE_EQ(flight.truth.radars[1].range_bias_m, -3.0);
  for (const Measurement& m : flight.log.measurements) {
    if (m.radar != 1) continue;
    // Stamped 0.4 s late, ranges 3 m short of the position at the true time.
    const double true_time = m.time_s - 0.4;
    const double slant =
        (StraightPosition(true_time) - problem.radars[1].position_enu_m).norm();
    EXPECT_NEAR(m.range_m, slant - 3.0, 1e-9);
    // Scan times are phase + k / rate in true time.
    const double k = (true_time - flight.truth.radars[1].scan_phase_s) * 0.7;
    EXPECT_NEAR(k, std::round(k), 1e-9);
  }
}

TEST(FlightPath, RoundedCornerLengthAndContinuity) {
  Route route;
  route.waypoints_enu_m = {{0.0, 0.0}, {1000.0, 0.0}, {1000.0, 1000.0}};
  route.turn_radius_m = 50.0;
  route.speed_mps = 10.0;
  route.height_m = 20.0;
  FlightPath path;
  std::string error;
  ASSERT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  // A 90 degree arc of radius R replaces 2 R of corner: 2000 - 2R + pi R / 2.
  EXPECT_NEAR(path.length_m(), 2000.0 - 100.0 + kPi * 25.0, 1e-9);
  for (double t = 0.0; t < path.duration_s(); t += 0.05) {
    EXPECT_LT((path.Position(t + 0.05) - path.Position(t)).norm(), 0.5 + 1e-9);
    EXPECT_NEAR(path.Velocity(t).norm(), 10.0, 1e-9);
  }
  EXPECT_LT(
      (path.Position(path.duration_s()) - Eigen::Vector3d(1000.0, 1000.0, 20.0))
          .norm(),
      1e-9);
}

TEST(FlightPath, RejectsReversalsAndArcsThatDoNotFit) {
  Route route;
  FlightPath path;
  std::string error;
  route.waypoints_enu_m = {{0.0, 0.0}, {100.0, 0.0}, {0.0, 0.0}};
  EXPECT_FALSE(FlightPath::FromRoute(route, &path, &error));
  route.waypoints_enu_m = {{0.0, 0.0}, {60.0, 0.0}, {60.0, 60.0}, {0.0, 60.0}};
  route.turn_radius_m = 50.0;
  EXPECT_FALSE(FlightPath::FromRoute(route, &path, &error));
  // A NaN waypoint (a route reader once let one through, and crlb then never
  // finished) is refused.
  route.waypoints_enu_m = {{0.0, 0.0}, {std::nan(""), 0.0}, {500.0, 0.0}};
  EXPECT_FALSE(FlightPath::FromRoute(route, &path, &error));
  EXPECT_EQ(error, "route: waypoint 1 is not finite");
}

TEST(Problems, PaperFlightDurations) {
  for (const auto& [name, seconds] :
       std::vector<std::pair<std::string, double>>{{"paper_3radar", 670.0},
                                                   {"paper_4radar", 640.0}}) {
    const Problem problem = LoadProblem(name);
    const SimulatedFlight flight = SimulateOrFail(problem, 1);
    EXPECT_NEAR(flight.truth.flight_duration_s, seconds, 1.0) << name;
  }
}

TEST(Simulator, SameSeedSameBytesDifferentSeedsDiffer) {
  const Problem problem = LoadProblem("paper_4radar");
  const std::string a = MeasurementsToCsv(SimulateOrFail(problem, 42).log);
  const std::string b = MeasurementsToCsv(SimulateOrFail(problem, 42).log);
  const std::string c = MeasurementsToCsv(SimulateOrFail(problem, 43).log);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// 64-bit FNV-1a of a text: a stable fingerprint of simulated output.
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// The output of today's problems is pinned: new simulator features draw from
// their own stream and must not move a byte of the existing ones. The hashes
// were recorded from `radarcal simulate --seed=1` before those features;
// truth.json's again for output schema 2 (schema_version, radar_id), which
// changed its keys, not its numbers.
TEST(Simulator, ShippedProblemsKeepTheirBytes) {
  struct Pinned {
    const char* problem;
    bool write_sigmas;
    std::uint64_t measurements, truth, network, trajectory;
  };
  for (const Pinned& p : std::vector<Pinned>{
           {"paper_4radar", false, 0xe7d21f5fb451b788ULL, 0x8466658ee990a328ULL,
            0x2a0f26ddc252399aULL, 0x3a331fedf7330d87ULL},
           {"paper_4radar", true, 0xe7d21f5fb451b788ULL, 0x8466658ee990a328ULL,
            0xa63d2cc5ccda76faULL, 0x3a331fedf7330d87ULL},
           {"paper_3radar", false, 0x7703f82909d55a9bULL, 0x48244e3952ed9a7aULL,
            0x3a54574bdc63c4c1ULL, 0x3f6cebb46a775111ULL},
           {"stress_3d", false, 0x77752a188a2acc54ULL, 0x475171f420d0e931ULL,
            0x2a0f26ddc252399aULL, 0x3a331fedf7330d87ULL},
           {"stress_clutter", false, 0x9adb07eafb2a2667ULL,
            0xa0b8f18098b1942fULL, 0x2a0f26ddc252399aULL,
            0x3a331fedf7330d87ULL}}) {
    SimulateOptions options;
    options.write_sigmas = p.write_sigmas;
    SimulatedFlight flight;
    std::string error;
    ASSERT_TRUE(Simulate(LoadProblem(p.problem), 1, options, &flight, &error))
        << error;
    SCOPED_TRACE(std::string(p.problem) +
                 (p.write_sigmas ? " --write_sigmas" : ""));
    EXPECT_EQ(Fnv1a(MeasurementsToCsv(flight.log)), p.measurements);
    EXPECT_EQ(Fnv1a(TruthToJson(flight.truth)), p.truth);
    EXPECT_EQ(Fnv1a(NetworkToJson(flight.log.network)), p.network);
    EXPECT_EQ(Fnv1a(TrajectoryToCsv(SampleTruePath(flight.path, 1.0))),
              p.trajectory);
  }
}

// ---------------------------------------------------------------------------
// Deviations from the estimators' model (Student-t noise, bearing harmonics,
// range slope, tilt, height profiles, stated sigmas).

// The noise-free azimuth error of radar `r` at one measurement: measured minus
// true bearing minus the constant bias.
double AzimuthError(const SimulatedFlight& flight, const Problem& problem,
                    const Measurement& m) {
  const RadarTruth& t = flight.truth.radars[m.radar];
  const Eigen::Vector3d d = flight.path.Position(m.time_s - t.time_offset_s) -
                            problem.radars[m.radar].position_enu_m;
  return WrapToPi(m.azimuth_rad - std::atan2(d.x(), d.y()) -
                  t.azimuth_bias_rad);
}

TEST(Simulator, BearingHarmonicsAndRangeSlopeAppearExactly) {
  Problem problem = StraightProblem();
  SensorModel& s = problem.radars[0].sensor;
  s.azimuth_harmonic1_cos_deg = Distribution::Fixed(0.3);
  s.azimuth_harmonic1_sin_deg = Distribution::Fixed(0.4);
  s.azimuth_harmonic2_cos_deg = Distribution::Fixed(-0.2);
  s.azimuth_harmonic2_sin_deg = Distribution::Fixed(0.1);
  s.azimuth_range_slope_deg_per_km = Distribution::Fixed(0.25);
  problem.radars[1].sensor.azimuth_range_slope_deg_per_km =
      Distribution::Fixed(-0.5);
  const SimulatedFlight flight = SimulateOrFail(problem, 3);
  ASSERT_GT(flight.log.measurements.size(), 400u);
  for (const Measurement& m : flight.log.measurements) {
    const Eigen::Vector3d d =
        StraightPosition(m.time_s) - problem.radars[m.radar].position_enu_m;
    const double b = std::atan2(d.x(), d.y());
    const double km = d.norm() / 1000.0;
    const double expected_deg = m.radar == 0
                                    ? 0.3 * std::cos(b) + 0.4 * std::sin(b) -
                                          0.2 * std::cos(2.0 * b) +
                                          0.1 * std::sin(2.0 * b) + 0.25 * km
                                    : -0.5 * km;
    EXPECT_NEAR(AzimuthError(flight, problem, m), DegToRad(expected_deg), 1e-9);
    EXPECT_NEAR(m.range_m, d.norm(), 1e-9);  // ranges are untouched
  }
  const RadarTruth& t = flight.truth.radars[0];
  EXPECT_NEAR(RadToDeg(t.azimuth_harmonic1_sin_rad), 0.4, 1e-12);
  EXPECT_NEAR(RadToDeg(t.azimuth_range_slope_rad_per_m) * 1000.0, 0.25, 1e-12);
}

// The antenna frame built independently: ENU turned by `tilt` about the
// horizontal axis that is perpendicular to the lean direction.
Eigen::Matrix3d TiltRotation(double tilt_rad, double direction_rad) {
  const Eigen::Vector3d axis(-std::cos(direction_rad), std::sin(direction_rad),
                             0.0);
  return Eigen::AngleAxisd(tilt_rad, axis).toRotationMatrix();
}

TEST(Tilt, ZeroTiltIsTheIdentity) {
  for (const Eigen::Vector3d& v :
       {Eigen::Vector3d(300.0, -1200.0, 18.0), Eigen::Vector3d(-0.5, 2.0, -7.0),
        Eigen::Vector3d(-1e3, -1e-3, 40.0)}) {
    for (double direction : {0.0, 1.0, -2.5}) {
      double azimuth = 0.0, elevation = 0.0;
      TiltedAzimuthElevation(v, 0.0, direction, &azimuth, &elevation);
      EXPECT_EQ(azimuth, std::atan2(v.x(), v.y()));
      EXPECT_EQ(elevation, std::atan2(v.z(), v.head<2>().norm()));
    }
  }
}

TEST(Tilt, IsTheExactFrameRotation) {
  const double tilt = DegToRad(3.0), direction = DegToRad(45.0);
  const Eigen::Matrix3d r = TiltRotation(tilt, direction);
  // The convention: the antenna's up axis leans toward `direction`.
  const Eigen::Vector3d up = r * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(up.z(), std::cos(tilt), 1e-15);
  EXPECT_NEAR(std::atan2(up.x(), up.y()), direction, 1e-12);
  double azimuth = 0.0, elevation = 0.0;
  // A target along the up axis is at the antenna's zenith; one on the horizon
  // in the lean direction is `tilt` above the antenna's horizon (it dips on
  // that side), at the same azimuth; one on the rotation axis is unmoved.
  TiltedAzimuthElevation(up * 500.0, tilt, direction, &azimuth, &elevation);
  EXPECT_NEAR(elevation, kPi / 2.0, 1e-7);
  const Eigen::Vector3d lean(std::sin(direction), std::cos(direction), 0.0);
  TiltedAzimuthElevation(lean * 800.0, tilt, direction, &azimuth, &elevation);
  EXPECT_NEAR(azimuth, direction, 1e-12);
  EXPECT_NEAR(elevation, tilt, 1e-12);
  const Eigen::Vector3d side(std::sin(direction + kPi / 2.0),
                             std::cos(direction + kPi / 2.0), 0.0);
  TiltedAzimuthElevation(side * 800.0, tilt, direction, &azimuth, &elevation);
  EXPECT_NEAR(azimuth, direction + kPi / 2.0, 1e-12);
  EXPECT_NEAR(elevation, 0.0, 1e-12);
  for (const Eigen::Vector3d& v : {Eigen::Vector3d(300.0, -1200.0, 18.0),
                                   Eigen::Vector3d(-900.0, 40.0, -60.0),
                                   Eigen::Vector3d(-100.0, -700.0, 300.0)}) {
    const Eigen::Vector3d a = r.transpose() * v;
    TiltedAzimuthElevation(v, tilt, direction, &azimuth, &elevation);
    EXPECT_NEAR(WrapToPi(azimuth - std::atan2(a.x(), a.y())), 0.0, 1e-12);
    EXPECT_NEAR(elevation, std::atan2(a.z(), a.head<2>().norm()), 1e-12);
  }
}

TEST(Tilt, SmallAngleFormulaHoldsToSecondOrder) {
  // azimuth error ~ +tilt tan(E) sin(b - d), elevation error ~ +tilt cos(b - d)
  const double direction = DegToRad(45.0);
  for (double bearing_deg : {10.0, 100.0, 200.0, 300.0}) {
    for (double elevation_deg : {-20.0, 5.0, 40.0}) {
      const double b = DegToRad(bearing_deg), e = DegToRad(elevation_deg);
      const Eigen::Vector3d v(std::cos(e) * std::sin(b),
                              std::cos(e) * std::cos(b), std::sin(e));
      double residual[2][2];  // [tilt 1 or 2 mrad][azimuth, elevation]
      for (int k = 0; k < 2; ++k) {
        const double tilt = 1e-3 * (k + 1);
        double azimuth = 0.0, elevation = 0.0;
        TiltedAzimuthElevation(v, tilt, direction, &azimuth, &elevation);
        residual[k][0] = WrapToPi(azimuth - b) -
                         tilt * std::tan(e) * std::sin(b - direction);
        residual[k][1] = elevation - e - tilt * std::cos(b - direction);
        // The first-order term explains the error up to O(tilt^2).
        for (int c = 0; c < 2; ++c) {
          EXPECT_LT(std::abs(residual[k][c]),
                    tilt * tilt * (1.0 + std::pow(std::tan(e), 2)))
              << bearing_deg << " " << elevation_deg;
        }
      }
      for (int c = 0; c < 2; ++c) {
        // Doubling the tilt quadruples the remainder: it is second order.
        if (std::abs(residual[0][c]) > 1e-10) {
          EXPECT_NEAR(residual[1][c] / residual[0][c], 4.0, 0.05)
              << bearing_deg << " " << elevation_deg << " " << c;
        }
      }
    }
  }
}

TEST(Simulator, TiltAppearsExactlyInNoiseFreeSamples) {
  Problem problem = StraightProblem();
  ProblemRadar& radar = problem.radars[1];
  radar.sensor.measures_elevation = true;
  radar.sensor.elevation_sigma_deg = Distribution::Fixed(0.0);
  radar.sensor.tilt_deg = Distribution::Fixed(2.0);
  radar.sensor.tilt_direction_deg = Distribution::Fixed(30.0);
  const SimulatedFlight flight = SimulateOrFail(problem, 9);
  const Eigen::Matrix3d r = TiltRotation(DegToRad(2.0), DegToRad(30.0));
  int tilted = 0;
  for (const Measurement& m : flight.log.measurements) {
    if (m.radar != 1) continue;
    const Eigen::Vector3d d = StraightPosition(m.time_s) - radar.position_enu_m;
    const Eigen::Vector3d a = r.transpose() * d;
    EXPECT_NEAR(WrapToPi(m.azimuth_rad - std::atan2(a.x(), a.y()) -
                         flight.truth.radars[1].azimuth_bias_rad),
                0.0, 1e-9);
    EXPECT_NEAR(m.elevation_rad, std::atan2(a.z(), a.head<2>().norm()), 1e-9);
    EXPECT_NEAR(m.range_m, d.norm(), 1e-9);
    ++tilted;
  }
  EXPECT_GT(tilted, 150);
  EXPECT_NEAR(RadToDeg(flight.truth.radars[1].tilt_rad), 2.0, 1e-12);
  EXPECT_NEAR(RadToDeg(flight.truth.radars[1].tilt_direction_rad), 30.0, 1e-12);
}

TEST(Simulator, StudentTNoiseHasTheTDistribution) {
  Problem problem = StraightProblem();
  problem.route.speed_mps = 0.1;  // 30,000 s: 30,000 scans of radar A
  SensorModel& s = problem.radars[0].sensor;
  s.azimuth_sigma_deg = Distribution::Fixed(0.8);
  s.range_sigma_m = Distribution::Fixed(1.2);
  s.azimuth_noise_dof = 5.0;
  s.range_noise_dof = 5.0;
  const SimulatedFlight flight = SimulateOrFail(problem, 12);
  std::vector<double> azimuth, range;  // noise in units of the t scale
  for (const Measurement& m : flight.log.measurements) {
    if (m.radar != 0) continue;
    const Eigen::Vector3d d =
        flight.path.Position(m.time_s) - problem.radars[0].position_enu_m;
    azimuth.push_back(AzimuthError(flight, problem, m) / DegToRad(0.8));
    range.push_back((m.range_m - d.norm()) / 1.2);
  }
  ASSERT_GE(azimuth.size(), 20000u);
  for (std::vector<double>* x : {&azimuth, &range}) {
    double sum = 0.0, sum2 = 0.0;
    for (double v : *x) {
      sum += v;
      sum2 += v * v;
    }
    const double n = static_cast<double>(x->size());
    const double variance = sum2 / n - std::pow(sum / n, 2);
    EXPECT_NEAR(variance / (5.0 / 3.0), 1.0, 0.05);  // nu / (nu - 2)
    std::vector<double> magnitude;
    for (double v : *x) magnitude.push_back(std::abs(v));
    std::nth_element(magnitude.begin(),
                     magnitude.begin() + magnitude.size() / 2, magnitude.end());
    // Median |T_5| is the t_5 distribution's 75th percentile, 0.72669 (a
    // normal's is 0.67449).
    EXPECT_NEAR(magnitude[magnitude.size() / 2], 0.72669, 0.015);
  }
}

TEST(Simulator, StudentTFlightPairsWithTheGaussianFlight) {
  const Problem gaussian_problem = LoadProblem("paper_4radar");
  const Problem t_problem = LoadProblem("stress_student_t3");
  const SimulatedFlight gaussian = SimulateOrFail(gaussian_problem, 1);
  const SimulatedFlight t = SimulateOrFail(t_problem, 1);
  ASSERT_EQ(t.log.measurements.size(), gaussian.log.measurements.size());
  int scaled = 0;
  for (size_t k = 0; k < t.log.measurements.size(); ++k) {
    const Measurement& a = gaussian.log.measurements[k];
    const Measurement& b = t.log.measurements[k];
    ASSERT_EQ(a.radar, b.radar);
    ASSERT_EQ(a.time_s, b.time_s);
    EXPECT_EQ(a.range_m, b.range_m);  // range noise stays Gaussian
    // The same normal draw, scaled by 1 / sqrt(V / nu) > 0.
    const double za = AzimuthError(gaussian, gaussian_problem, a);
    const double zb = AzimuthError(t, t_problem, b);
    EXPECT_GT(za * zb, 0.0) << k;
    if (std::abs(zb / za - 1.0) > 0.1) ++scaled;
  }
  EXPECT_GT(scaled, 1000);
  for (size_t r = 0; r < t.truth.radars.size(); ++r) {
    EXPECT_EQ(t.truth.radars[r].azimuth_noise_dof, 3.0);
    EXPECT_EQ(gaussian.truth.radars[r].azimuth_noise_dof, 0.0);
  }
}

// Every shipped problem made for the model-deviation studies pairs run by run
// with the problem it varies: same biases, sigmas, scan rates and phases, and
// (inside the 2500 m detection range) the same detections per radar.
TEST(Problems, StressProblemsPairWithTheirBase) {
  const std::vector<std::string> names = {"stress_student_t3",
                                          "stress_student_t5",
                                          "stress_clutter10",
                                          "stress_clutter25",
                                          "stress_clutter_azimuth10",
                                          "stress_clutter_azimuth25",
                                          "stress_mixture",
                                          "stress_bearing_harmonic",
                                          "stress_bearing_harmonic_small",
                                          "stress_range_slope",
                                          "stress_range_slope_small",
                                          "stress_tilt",
                                          "stress_clock_offset_large",
                                          "stress_clock_offset_small",
                                          "stress_range_bias_small",
                                          "stress_climb",
                                          "stress_climb_small",
                                          "stress_terrain",
                                          "stress_sigma_misfit"};
  for (const std::string& name : names) {
    const Problem problem = LoadProblem(name);
    EXPECT_EQ(problem.name, name);
    const Problem base =
        LoadProblem(name == "stress_tilt" ? "stress_3d" : "paper_4radar");
    for (std::uint64_t seed : {1, 2}) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const SimulatedFlight a = SimulateOrFail(base, seed);
      const SimulatedFlight b = SimulateOrFail(problem, seed);
      ASSERT_EQ(a.truth.radars.size(), b.truth.radars.size());
      EXPECT_NEAR(b.truth.flight_duration_s, a.truth.flight_duration_s, 1e-6);
      for (size_t r = 0; r < a.truth.radars.size(); ++r) {
        const RadarTruth &x = a.truth.radars[r], &y = b.truth.radars[r];
        EXPECT_EQ(x.azimuth_bias_rad, y.azimuth_bias_rad);
        EXPECT_EQ(x.range_sigma_m, y.range_sigma_m);
        EXPECT_EQ(x.azimuth_sigma_rad, y.azimuth_sigma_rad);
        EXPECT_EQ(x.scan_rate_hz, y.scan_rate_hz);
        EXPECT_EQ(x.scan_phase_s, y.scan_phase_s);
      }
      EXPECT_EQ(a.log.CountPerRadar(), b.log.CountPerRadar());
    }
  }
}

TEST(Problems, StressProblemsCarryTheirDeviations) {
  const SimulatedFlight harmonic =
      SimulateOrFail(LoadProblem("stress_bearing_harmonic"), 1);
  EXPECT_NEAR(std::hypot(harmonic.truth.radars[0].azimuth_harmonic1_cos_rad,
                         harmonic.truth.radars[0].azimuth_harmonic1_sin_rad),
              DegToRad(0.5), 1e-12);
  EXPECT_EQ(harmonic.truth.radars[1].azimuth_harmonic1_cos_rad, 0.0);
  const SimulatedFlight small =
      SimulateOrFail(LoadProblem("stress_bearing_harmonic_small"), 1);
  EXPECT_NEAR(std::hypot(small.truth.radars[0].azimuth_harmonic1_cos_rad,
                         small.truth.radars[0].azimuth_harmonic1_sin_rad),
              DegToRad(0.2), 1e-12);
  const SimulatedFlight slope =
      SimulateOrFail(LoadProblem("stress_range_slope"), 1);
  EXPECT_NEAR(slope.truth.radars[1].azimuth_range_slope_rad_per_m,
              DegToRad(0.3) / 1000.0, 1e-15);
  EXPECT_EQ(slope.truth.radars[0].azimuth_range_slope_rad_per_m, 0.0);
  const SimulatedFlight tilt = SimulateOrFail(LoadProblem("stress_tilt"), 1);
  EXPECT_NEAR(tilt.truth.radars[2].tilt_rad, DegToRad(1.0), 1e-15);
  EXPECT_NEAR(tilt.truth.radars[2].tilt_direction_rad, DegToRad(45.0), 1e-15);
  EXPECT_TRUE(tilt.log.HasElevation());
  const SimulatedFlight clock =
      SimulateOrFail(LoadProblem("stress_clock_offset_small"), 1);
  EXPECT_EQ(clock.truth.radars[0].time_offset_s, 0.03);
  EXPECT_EQ(clock.truth.radars[1].time_offset_s, 0.0);
  const SimulatedFlight large =
      SimulateOrFail(LoadProblem("stress_clock_offset_large"), 1);
  double largest = 0.0;
  for (const RadarTruth& r : large.truth.radars) {
    EXPECT_LE(std::abs(r.time_offset_s), 1.5);
    largest = std::max(largest, std::abs(r.time_offset_s));
  }
  EXPECT_GT(largest, 0.0);
  const SimulatedFlight bias =
      SimulateOrFail(LoadProblem("stress_range_bias_small"), 1);
  EXPECT_EQ(bias.truth.radars[0].range_bias_m, 0.45);
  EXPECT_EQ(bias.truth.radars[3].range_bias_m, 0.0);
  const Problem terrain = LoadProblem("stress_terrain");
  EXPECT_EQ(terrain.radars[2].position_enu_m.z(), 80.0);
  EXPECT_EQ(terrain.route.height_m, 50.0);
}

TEST(Simulator, ClutterUpToAQuarterAndThirtyDegrees) {
  const SimulatedFlight clean = SimulateOrFail(LoadProblem("paper_4radar"), 1);
  const SimulatedFlight full =
      SimulateOrFail(LoadProblem("stress_clutter25"), 1);
  const SimulatedFlight azimuth_only =
      SimulateOrFail(LoadProblem("stress_clutter_azimuth25"), 1);
  const size_t n = clean.log.measurements.size();
  ASSERT_EQ(full.log.measurements.size(), n);
  ASSERT_EQ(azimuth_only.log.measurements.size(), n);
  EXPECT_EQ(full.clutter, azimuth_only.clutter);  // the same draws
  int outliers = 0;
  double largest_azimuth = 0.0, largest_range = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const Measurement& c = clean.log.measurements[k];
    const Measurement& f = full.log.measurements[k];
    const Measurement& a = azimuth_only.log.measurements[k];
    EXPECT_EQ(a.range_m, c.range_m);  // azimuth-only clutter keeps the range
    const double da = WrapToPi(f.azimuth_rad - c.azimuth_rad);
    EXPECT_NEAR(WrapToPi(a.azimuth_rad - c.azimuth_rad), da, 1e-12);
    if (!full.clutter[k]) {
      EXPECT_EQ(f.azimuth_rad, c.azimuth_rad);
      EXPECT_EQ(f.range_m, c.range_m);
      continue;
    }
    ++outliers;
    EXPECT_LE(std::abs(da), DegToRad(30.0) + 1e-12);
    EXPECT_LE(std::abs(f.range_m - c.range_m), 300.0 + 1e-9);
    largest_azimuth = std::max(largest_azimuth, std::abs(da));
    largest_range = std::max(largest_range, std::abs(f.range_m - c.range_m));
  }
  EXPECT_NEAR(static_cast<double>(outliers) / n, 0.25, 0.02);
  EXPECT_GT(largest_azimuth, DegToRad(29.0));
  EXPECT_GT(largest_range, 290.0);
}

TEST(FlightPath, HeightsAreLinearInPathDistanceBetweenAnchors) {
  Route route;
  route.waypoints_enu_m = {{0.0, 0.0}, {1000.0, 0.0}, {1000.0, 1000.0}};
  route.heights_m = {20.0, 120.0, 60.0};
  route.turn_radius_m = 50.0;
  route.speed_mps = 10.0;
  FlightPath path;
  std::string error;
  ASSERT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  // The corner's anchor is the middle of its 90 degree arc (950 m of leg, then
  // half of 25 pi m of arc), the path point nearest to the waypoint.
  const double arc = kPi * 25.0, anchor = 950.0 + arc / 2.0;
  const double length = 1900.0 + arc;
  ASSERT_EQ(path.waypoint_distances_m().size(), 3u);
  EXPECT_NEAR(path.waypoint_distances_m()[1], anchor, 1e-9);
  EXPECT_NEAR(path.waypoint_distances_m()[2], length, 1e-9);
  const Eigen::Vector3d middle = path.Position(anchor / 10.0);
  EXPECT_NEAR(middle.z(), 120.0, 1e-9);
  double nearest = 1e9;
  for (double t = 0.0; t <= path.duration_s(); t += 0.01) {
    nearest = std::min(
        nearest,
        (path.Position(t).head<2>() - Eigen::Vector2d(1000.0, 0.0)).norm());
  }
  EXPECT_NEAR((middle.head<2>() - Eigen::Vector2d(1000.0, 0.0)).norm(),
              50.0 * std::sqrt(2.0) - 50.0, 1e-9);
  EXPECT_GE(nearest + 1e-9,
            (middle.head<2>() - Eigen::Vector2d(1000.0, 0.0)).norm());
  const double climb = 100.0 / anchor * 10.0,
               descent = -60.0 / (length - anchor) * 10.0;
  for (double t = 0.0; t <= path.duration_s(); t += 1.7) {
    const double s = 10.0 * t;
    const double expected =
        s <= anchor ? 20.0 + 100.0 * s / anchor
                    : 120.0 - 60.0 * (s - anchor) / (length - anchor);
    EXPECT_NEAR(path.Position(t).z(), expected, 1e-9) << t;
    const Eigen::Vector3d v = path.Velocity(t);
    EXPECT_NEAR(v.z(), s < anchor ? climb : descent, 1e-12) << t;
    EXPECT_NEAR(v.head<2>().norm(), 10.0, 1e-9);  // ground speed unchanged
    if (std::abs(s - anchor) > 1.0 && t + 0.01 < path.duration_s()) {
      // Velocity is the derivative of Position, vertical part included.
      const Eigen::Vector3d step =
          (path.Position(t + 0.005) - path.Position(t - 0.005)) / 0.01;
      if (t > 0.01) EXPECT_NEAR((step - v).norm(), 0.0, 1e-3) << t;
    }
  }
  EXPECT_NEAR(path.Position(path.duration_s()).z(), 60.0, 1e-9);
  EXPECT_NEAR(path.mean_height_m(),
              (70.0 * anchor + 90.0 * (length - anchor)) / length, 1e-9);
  // Without heights the height is constant and the drone does not climb.
  route.heights_m.clear();
  route.height_m = 35.0;
  ASSERT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  EXPECT_EQ(path.Position(77.0).z(), 35.0);
  EXPECT_EQ(path.Velocity(77.0).z(), 0.0);
  EXPECT_EQ(path.mean_height_m(), 35.0);
  route.heights_m = {20.0, 30.0};
  EXPECT_FALSE(FlightPath::FromRoute(route, &path, &error));
  EXPECT_NE(error.find("one height per waypoint"), std::string::npos) << error;
}

TEST(Simulator, ClimbEntersRangesAndRadialSpeedGating) {
  Problem problem = StraightProblem();
  problem.route.heights_m = {20.0, 620.0};  // 2 m/s climb at 10 m/s
  const SimulatedFlight all = SimulateOrFail(problem, 6);
  auto position = [](double t) {
    return Eigen::Vector3d(-1500.0 + 10.0 * t, 300.0, 20.0 + 2.0 * t);
  };
  for (const Measurement& m : all.log.measurements) {
    EXPECT_NEAR(
        m.range_m,
        (position(m.time_s) - problem.radars[m.radar].position_enu_m).norm(),
        1e-9);
  }
  EXPECT_NEAR(all.truth.target_height_m, 320.0, 1e-9);  // the mean height
  problem.faults.min_radial_speed_mps = 2.0;
  const SimulatedFlight gated = SimulateOrFail(problem, 6);
  std::set<std::pair<int, double>> expected, horizontal_only;
  for (const Measurement& m : all.log.measurements) {
    const Eigen::Vector3d d =
        position(m.time_s) - problem.radars[m.radar].position_enu_m;
    if (std::abs(Eigen::Vector3d(10.0, 0.0, 2.0).dot(d) / d.norm()) >= 2.0) {
      expected.insert({m.radar, m.time_s});
    }
    if (std::abs(10.0 * d.x() / d.norm()) >= 2.0) {
      horizontal_only.insert({m.radar, m.time_s});
    }
  }
  EXPECT_EQ(Keys(gated), expected);
  EXPECT_NE(expected, horizontal_only);  // the climb matters here
}

TEST(Problems, ClimbProfileOfTheShippedProblem) {
  const Problem problem = LoadProblem("stress_climb");
  ASSERT_EQ(problem.route.heights_m.size(),
            problem.route.waypoints_enu_m.size());
  const SimulatedFlight flight = SimulateOrFail(problem, 1);
  const FlightPath& path = flight.path;
  const double half = path.duration_s() / 2.0;
  EXPECT_NEAR(path.Position(0.0).z(), 20.0, 1e-9);
  EXPECT_NEAR(path.Position(half).z(), 120.0, 0.01);
  EXPECT_NEAR(path.Position(half / 2.0).z(), 70.0, 0.01);
  EXPECT_NEAR(path.Position(path.duration_s()).z(), 20.0, 1e-9);
  EXPECT_NEAR(path.Velocity(half / 2.0).z(), 100.0 / half, 1e-3);
  EXPECT_NEAR(path.Velocity(1.5 * half).z(), -100.0 / half, 1e-3);
  // ReadProblem gives tools that need one height the mean; truth carries it.
  EXPECT_NEAR(problem.route.height_m, 70.0, 0.01);
  EXPECT_EQ(flight.truth.target_height_m, problem.route.height_m);
  // The route is paper_4radar's: the same horizontal path.
  const SimulatedFlight paper = SimulateOrFail(LoadProblem("paper_4radar"), 1);
  for (double t = 0.0; t <= 640.0; t += 3.3) {
    EXPECT_NEAR(
        (path.Position(t).head<2>() - paper.path.Position(t).head<2>()).norm(),
        0.0, 1e-9);
  }
}

TEST(Simulator, StatedSigmaScaleIsWrittenToTheNetwork) {
  Problem problem = LoadProblem("stress_sigma_misfit");
  ASSERT_TRUE(problem.faults.stated_sigma_scale.has_value());
  for (ProblemRadar& radar : problem.radars) {
    radar.sensor.measures_elevation = true;
  }
  problem.radars[3].sensor.measures_elevation = false;
  const SimulatedFlight flight = SimulateOrFail(problem, 1);
  EXPECT_EQ(flight.truth.stated_sigma_scale, 0.77);
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    const RadarSite& site = flight.log.network.radars[r];
    const RadarTruth& t = flight.truth.radars[r];
    EXPECT_DOUBLE_EQ(site.range_sigma_m, 0.77 * t.range_sigma_m);
    EXPECT_DOUBLE_EQ(site.azimuth_sigma_rad, 0.77 * t.azimuth_sigma_rad);
    if (r < 3) {
      EXPECT_DOUBLE_EQ(site.elevation_sigma_rad, 0.77 * t.elevation_sigma_rad);
    } else {
      EXPECT_TRUE(std::isnan(site.elevation_sigma_rad));
    }
  }
  EXPECT_NE(TruthToJson(flight.truth).find("\"stated_sigma_scale\": 0.77"),
            std::string::npos);
  // write_sigmas writes the true sigmas whatever the problem states.
  SimulateOptions options;
  options.write_sigmas = true;
  SimulatedFlight oracle;
  std::string error;
  ASSERT_TRUE(Simulate(problem, 1, options, &oracle, &error)) << error;
  EXPECT_TRUE(std::isnan(oracle.truth.stated_sigma_scale));
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    EXPECT_EQ(oracle.log.network.radars[r].range_sigma_m,
              oracle.truth.radars[r].range_sigma_m);
    EXPECT_EQ(oracle.log.network.radars[r].azimuth_sigma_rad,
              oracle.truth.radars[r].azimuth_sigma_rad);
  }
  // The measurements do not depend on what is stated.
  EXPECT_EQ(MeasurementsToCsv(oracle.log), MeasurementsToCsv(flight.log));
  // Without the fault the network states no sigma.
  problem.faults.stated_sigma_scale.reset();
  const SimulatedFlight silent = SimulateOrFail(problem, 1);
  EXPECT_TRUE(std::isnan(silent.log.network.radars[0].range_sigma_m));
  EXPECT_TRUE(std::isnan(silent.truth.stated_sigma_scale));
}

// Problem files with one bad new key each, derived from paper_4radar.
class ProblemFileTest : public testing::TempDirTest {
 protected:
  // Writes paper_4radar changed by `edit` and returns ReadProblem's error.
  std::string ErrorOf(const std::function<void(nlohmann::json*)>& edit) {
    nlohmann::json j = nlohmann::json::parse(
        testing::Slurp(testing::kSourceDir + "/problems/paper_4radar.json"));
    edit(&j);
    path_ = Dir("problem.json");
    std::ofstream(path_) << j.dump(2);
    Problem problem;
    std::string error;
    EXPECT_FALSE(ReadProblem(path_, &problem, &error));
    return error;
  }
  // "path:pointer: " + the start of the reason.
  std::string Expect(const std::string& pointer, const std::string& reason) {
    return path_ + ":" + pointer + ": " + reason;
  }
  std::string path_;
};

#define EXPECT_STARTS_WITH(text, prefix) \
  EXPECT_EQ((text).substr(0, std::string(prefix).size()), prefix)

TEST_F(ProblemFileTest, RejectsBadHeights) {
  std::string e = ErrorOf([](nlohmann::json* j) {
    (*j)["route"].erase("height_m");
    (*j)["route"]["heights_m"] = {20, 30, 40};
  });
  EXPECT_STARTS_WITH(e, Expect("/route/heights_m",
                               "needs one height per waypoint: 3 heights for "
                               "18 waypoints"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["route"]["heights_m"] = std::vector<double>(18, 30.0);
  });
  EXPECT_STARTS_WITH(e, Expect("/route/heights_m", "give either height_m"));
  e = ErrorOf([](nlohmann::json* j) { (*j)["route"].erase("height_m"); });
  EXPECT_STARTS_WITH(e, Expect("/route/height_m", "required"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["route"].erase("height_m");
    (*j)["route"]["heights_m"] = 20;
  });
  EXPECT_STARTS_WITH(e, Expect("/route/heights_m", "must be a JSON list"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["route"].erase("height_m");
    std::vector<nlohmann::json> h(18, 30.0);
    h[4] = "high";
    (*j)["route"]["heights_m"] = h;
  });
  EXPECT_STARTS_WITH(e, Expect("/route/heights_m", "must hold only numbers"));
}

TEST_F(ProblemFileTest, RejectsBadDeviationKeys) {
  std::string e = ErrorOf(
      [](nlohmann::json* j) { (*j)["sensor"]["azimuth_noise_dof"] = -3; });
  EXPECT_STARTS_WITH(e, Expect("/sensor/azimuth_noise_dof", "must be >= 0"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["radars"][1]["sensor"] = {{"range_noise_dof", -1}};
  });
  EXPECT_STARTS_WITH(
      e, Expect("/radars/1/sensor/range_noise_dof", "must be >= 0"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["sensor"]["azimuth_noise_dof"] = {{"choice", {3, 5}}};
  });
  EXPECT_STARTS_WITH(e,
                     Expect("/sensor/azimuth_noise_dof", "must be a number"));
  e = ErrorOf([](nlohmann::json* j) { (*j)["sensor"]["tilt_deg"] = -1; });
  EXPECT_STARTS_WITH(
      e, Expect("/sensor/tilt_deg", "values must lie in [0, 45], got -1"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["sensor"]["azimuth_harmonic2_sin_deg"] = {{"uniform", {-100, 0}}};
  });
  EXPECT_STARTS_WITH(e, Expect("/sensor/azimuth_harmonic2_sin_deg",
                               "values must lie in [-90, 90]"));
  e = ErrorOf([](nlohmann::json* j) {
    (*j)["sensor"]["azimuth_range_slope_deg_per_km"] = "0.3";
  });
  EXPECT_STARTS_WITH(e, Expect("/sensor/azimuth_range_slope_deg_per_km",
                               "must be a number or"));
  e = ErrorOf(
      [](nlohmann::json* j) { (*j)["faults"]["stated_sigma_scale"] = 0; });
  EXPECT_STARTS_WITH(
      e, Expect("/faults/stated_sigma_scale", "must lie in (0, 100]"));
  e = ErrorOf([](nlohmann::json* j) { (*j)["stated_sigma_scale"] = 0.77; });
  EXPECT_STARTS_WITH(e, Expect("/stated_sigma_scale", "unknown key"));
}

TEST(Random, ChiSquareHasItsMeanAndVariance) {
  for (double dof : {0.5, 3.0, 5.0}) {
    Rng rng(DeriveSeed(5, static_cast<std::uint64_t>(dof * 10)));
    const int n = 200000;
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double v = rng.ChiSquare(dof);
      ASSERT_GE(v, 0.0);
      sum += v;
      sum2 += v * v;
    }
    const double mean = sum / n, variance = sum2 / n - mean * mean;
    EXPECT_NEAR(mean / dof, 1.0, 0.02) << dof;
    EXPECT_NEAR(variance / (2.0 * dof), 1.0, 0.05) << dof;
  }
}

TEST(Random, StreamsAreReproducibleAndDistinct) {
  Rng a(DeriveSeed(7, 1)), b(DeriveSeed(7, 1)), c(DeriveSeed(7, 2));
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.NextBits();
    EXPECT_EQ(x, b.NextBits());
    EXPECT_NE(x, c.NextBits());
  }
  Rng u(1);
  for (int i = 0; i < 10000; ++i) {
    const double v = u.Uniform();
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    const int k = u.Index(4);
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 4);
  }
}

TEST(Distribution, DrawsStayInTheirSupport) {
  Rng rng(3);
  const Distribution choice{Distribution::Kind::kChoice, {0.6, 0.8, 1.0, 1.2}};
  const Distribution uniform{Distribution::Kind::kUniform, {-15.0, 15.0}};
  std::set<double> seen;
  for (int i = 0; i < 1000; ++i) {
    seen.insert(choice.Draw(&rng));
    const double u = uniform.Draw(&rng);
    ASSERT_GE(u, -15.0);
    ASSERT_LT(u, 15.0);
  }
  EXPECT_EQ(seen, (std::set<double>{0.6, 0.8, 1.0, 1.2}));
}

}  // namespace
}  // namespace radarcal
