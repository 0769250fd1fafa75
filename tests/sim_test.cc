// The simulator against analytic geometry: exact noise-free measurements, drawn
// noise statistics, fault gating, clock offset and range bias, route geometry,
// durations of the shipped paper problems, and determinism.
#include <gtest/gtest.h>

#include <cmath>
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
// were recorded from `radarcal simulate --seed=1` before those features.
TEST(Simulator, ShippedProblemsKeepTheirBytes) {
  struct Pinned {
    const char* problem;
    bool write_sigmas;
    std::uint64_t measurements, truth, network, trajectory;
  };
  for (const Pinned& p : std::vector<Pinned>{
           {"paper_4radar", false, 0xe7d21f5fb451b788ULL, 0x53fa880ec0f993aaULL,
            0x2a0f26ddc252399aULL, 0x3a331fedf7330d87ULL},
           {"paper_4radar", true, 0xe7d21f5fb451b788ULL, 0x53fa880ec0f993aaULL,
            0xa63d2cc5ccda76faULL, 0x3a331fedf7330d87ULL},
           {"paper_3radar", false, 0x7703f82909d55a9bULL, 0x3977141511fff911ULL,
            0x3a54574bdc63c4c1ULL, 0x3f6cebb46a775111ULL},
           {"stress_3d", false, 0x77752a188a2acc54ULL, 0xfa123961b4dd54afULL,
            0x2a0f26ddc252399aULL, 0x3a331fedf7330d87ULL},
           {"stress_clutter", false, 0x9adb07eafb2a2667ULL,
            0xb50e7ae4460a93cdULL, 0x2a0f26ddc252399aULL,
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
