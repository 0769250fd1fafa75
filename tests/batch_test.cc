// The batch estimator end to end: exact on noise-free flights for biases
// anywhere in
// (-180, 180], nuisances recovered, failures reported, observability warnings,
// and accuracy against the Cramer-Rao bound over Monte Carlo flights of the
// paper setup and of the 5% clutter problem.
#include "radarcal/estimators/batch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/estimators/initialization.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "test_util.h"

namespace radarcal {
namespace {

// Four radars on the paper's square and a straight 1.2 km leg across it: the
// true path is linear in time, so the knot interpolation models it exactly.
Problem NoiseFreeProblem(const std::vector<double>& bias_deg) {
  Problem problem = testing::SquareNetworkProblem("noise_free", 4.0);
  for (size_t i = 0; i < problem.radars.size(); ++i) {
    SensorModel& sensor = problem.radars[i].sensor;
    sensor.range_sigma_m = Distribution::Fixed(0.0);
    sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
    sensor.elevation_sigma_deg = Distribution::Fixed(0.0);
    sensor.azimuth_bias_deg = Distribution::Fixed(bias_deg[i]);
  }
  problem.route.waypoints_enu_m = {{-700.0, -500.0}, {500.0, 650.0}};
  problem.route.height_m = 20.0;
  return problem;
}

using testing::SimulateOrFail;

double ErrorDeg(const Calibration& c, const SimulationTruth& truth, int r) {
  return RadToDeg(WrapToPi(c.radars[r].azimuth_correction_rad +
                           truth.radars[r].azimuth_bias_rad));
}

TEST(Batch, NoiseFreeFlightIsExactForBiasesAnywhere) {
  const std::vector<std::vector<double>> cases = {{0.0, 0.0, 0.0, 0.0},
                                                  {14.9, -15.0, 7.25, -3.5},
                                                  {179.9, -179.9, 90.0, -120.0},
                                                  {180.0, 45.0, -45.0, 135.0},
                                                  {-100.0, 170.0, -60.0, 0.5}};
  for (const std::vector<double>& bias_deg : cases) {
    const SimulatedFlight flight =
        SimulateOrFail(NoiseFreeProblem(bias_deg), 1);
    BatchOptions options;
    options.model.target_height_m = 20.0;
    const BatchResult result = CalibrateBatch(flight.log, options);
    ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-6)
          << "radar " << r << " bias " << bias_deg[r];
      EXPECT_EQ(result.calibration.radars[r].outliers, 0);
    }
  }
}

TEST(Batch, NoiseFreeHeightEstimateAndThreeDimensionalRadars) {
  Problem problem = NoiseFreeProblem({-30.0, 12.0, 170.0, -175.0});
  // Height unknown: it is estimated with the rest.
  SimulatedFlight flight = SimulateOrFail(problem, 2);
  BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_NEAR(result.calibration.target_height_m, 20.0, 1e-3);
  for (int r = 0; r < 4; ++r)
    EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-6);
  // 3D radars: 3D knots from range, azimuth and elevation.
  for (ProblemRadar& radar : problem.radars)
    radar.sensor.measures_elevation = true;
  flight = SimulateOrFail(problem, 2);
  result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  for (int r = 0; r < 4; ++r)
    EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-6);
  EXPECT_NEAR(result.trajectory[100].position_enu_m.z(), 20.0, 1e-4);
}

TEST(Batch, NoiseFreeRangeBiasAndClockOffsetAreRecovered) {
  Problem problem = NoiseFreeProblem({5.0, -8.0, 11.0, 2.0});
  const std::vector<double> range_bias = {3.0, -4.0, 1.5, -2.5},
                            offset = {0.2, -0.3, 0.0, 0.45};
  for (int r = 0; r < 4; ++r) {
    problem.radars[r].sensor.range_bias_m = Distribution::Fixed(range_bias[r]);
    problem.radars[r].sensor.time_offset_s = Distribution::Fixed(offset[r]);
  }
  const SimulatedFlight flight = SimulateOrFail(problem, 3);
  BatchOptions options;
  options.model.target_height_m = 20.0;
  options.model.estimate_range_bias = true;
  options.model.estimate_time_offset = true;
  const BatchResult result = CalibrateBatch(flight.log, options);
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  // A clock offset common to all radars shifts the whole track in time and is
  // not observable: offsets are recovered relative to their mean (the prior
  // sets it to 0).
  double mean_estimate = 0.0, mean_truth = 0.0;
  for (int r = 0; r < 4; ++r) {
    mean_estimate += result.calibration.radars[r].time_offset_s / 4.0;
    mean_truth += offset[r] / 4.0;
  }
  EXPECT_NEAR(mean_estimate, 0.0, 1e-3);
  for (int r = 0; r < 4; ++r) {
    const RadarCalibration& rc = result.calibration.radars[r];
    EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-5) << r;
    EXPECT_NEAR(rc.range_bias_m, range_bias[r], 1e-4) << r;
    EXPECT_NEAR(rc.time_offset_s - mean_estimate, offset[r] - mean_truth, 1e-5)
        << r;
  }
  bool noted = false;
  for (const std::string& w : result.calibration.warnings) {
    noted |= w.find("common") != std::string::npos;
  }
  EXPECT_TRUE(noted);
}

TEST(Batch, FailsCleanlyWhenNoTwoRadarsOverlap) {
  FlightLog log;
  log.network.radars = {{"A", {0, 0, 2}}, {"B", {1000, 0, 2}}};
  for (int i = 0; i < 30; ++i) {
    log.measurements.push_back({1.0 * i, 0, 800.0 + i, 0.3});
    log.measurements.push_back({100.0 + i, 1, 700.0 + i, 1.3});
  }
  const BatchResult result = CalibrateBatch(log, BatchOptions());
  EXPECT_FALSE(result.calibration.IsUsable());
  EXPECT_NE(result.calibration.message.find("initialisation failed"),
            std::string::npos)
      << result.calibration.message;
  for (const RadarCalibration& r : result.calibration.radars) {
    EXPECT_TRUE(std::isnan(r.azimuth_correction_rad));
  }
}

TEST(Batch, WarnsAboutARadarThatNeverSeesTheDroneWithOthers) {
  const Problem problem = testing::LoadProblem("paper_4radar");
  SimulatedFlight flight = SimulateOrFail(problem, 4);
  // Keep radar R4 only in the last 100 s and the others only before that.
  const double cut = flight.truth.flight_duration_s - 100.0;
  std::vector<Measurement> kept;
  for (const Measurement& m : flight.log.measurements) {
    if ((m.radar == 3) == (m.time_s > cut)) kept.push_back(m);
  }
  flight.log.measurements = kept;
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  bool warned = false;
  for (const std::string& w : result.calibration.warnings) {
    warned |= w.find("radar R4") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

Problem ThreeRadarProblem(const std::vector<Eigen::Vector3d>& antennas,
                          const std::vector<Eigen::Vector2d>& route) {
  Problem problem;
  problem.name = "geometry";
  for (size_t i = 0; i < antennas.size(); ++i) {
    ProblemRadar radar;
    radar.id = "C" + std::to_string(i + 1);
    radar.position_enu_m = antennas[i];
    radar.sensor.scan_rate_hz = Distribution::Fixed(1.0);
    radar.sensor.azimuth_bias_deg = Distribution::Fixed(4.0 * (i + 1));
    problem.radars.push_back(radar);
  }
  problem.route.waypoints_enu_m = route;
  return problem;
}

int ObservabilityWarnings(const Calibration& c) {
  int warnings = 0;
  for (const std::string& w : c.warnings) {
    warnings += w.find("observable") != std::string::npos ||
                w.find("near-singular") != std::string::npos;
  }
  return warnings;
}

// Radars on one line, the drone flying along it: ranges cannot tell the side,
// but the changing ranges and the motion prior still separate the biases, so
// the reported sigma rises to the (larger) bound and no false alarm is raised.
TEST(Batch, RouteAlongTheRadarLineIsWeakButObservable) {
  const SimulatedFlight flight =
      SimulateOrFail(ThreeRadarProblem({{-1500, 0, 2}, {0, 0, 2}, {1500, 0, 2}},
                                       {{-1200, 0}, {1200, 0}}),
                     6);
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  const CrlbResult bound = CrlbAtTruth(flight, BatchOptions().model);
  for (int r = 0; r < 3; ++r) {
    const double sigma =
        result.calibration.radars[r].azimuth_correction_sigma_rad;
    EXPECT_NEAR(sigma / bound.azimuth_bias_sigma_rad[r], 1.0, 0.15) << r;
    EXPECT_GT(RadToDeg(sigma), 0.05) << r;
    EXPECT_LT(std::abs(ErrorDeg(result.calibration, flight.truth, r)),
              4.0 * RadToDeg(sigma));
  }
  EXPECT_EQ(ObservabilityWarnings(result.calibration), 0);
}

// Radars a few metres apart: ranges fix only the distance, and a rotation of
// the whole track trades against all biases. Each radar is named in a warning.
TEST(Batch, WarnsWhenTheRadarsAreNearlyColocated) {
  const SimulatedFlight flight =
      SimulateOrFail(ThreeRadarProblem({{0, 0, 2}, {3, 0, 2}, {6, 0, 2}},
                                       {{-1200, 600}, {1200, 900}}),
                     6);
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_EQ(ObservabilityWarnings(result.calibration), 3);
  // The warning follows the model's sigma (the geometry's): here the sandwich,
  // from few effectively informative residuals, reads ~13% lower.
  for (int r = 0; r < 3; ++r) {
    EXPECT_GT(
        RadToDeg(
            result.calibration.radars[r].azimuth_correction_model_sigma_rad),
        1.0);
    EXPECT_GT(
        RadToDeg(result.calibration.radars[r].azimuth_correction_sigma_rad),
        0.8);
  }
}

TEST(KnotGrid, SegmentsOnlyWhereThereIsData) {
  KnotGrid grid;
  std::string why;
  ASSERT_TRUE(KnotGrid::ForTimes({0.0, 0.4, 2.5, 1e7, 1e7 + 3.2}, 1.0, 30.0,
                                 &grid, &why))
      << why;
  ASSERT_EQ(grid.segments.size(), 2u);
  EXPECT_EQ(grid.segments[0].count, 4);  // 0, 1, 2, 3 s
  EXPECT_EQ(grid.segments[0].measurements, 3);
  EXPECT_EQ(grid.segments[1].first_knot, 4);
  EXPECT_EQ(grid.segments[1].count, 5);
  EXPECT_EQ(grid.count, 9);
  EXPECT_DOUBLE_EQ(grid.Time(5), 1e7 + 1.0);
  EXPECT_TRUE(grid.EndsSegment(3));
  EXPECT_FALSE(grid.EndsSegment(4));
  EXPECT_EQ(grid.Bracket(2.5), 2);
  EXPECT_EQ(grid.Bracket(3.0), 2);  // the last pair of its segment
  EXPECT_EQ(grid.Bracket(1e7 + 3.2), 7);
  EXPECT_EQ(grid.Bracket(5e6), 2);  // in the gap: the earlier segment
  EXPECT_EQ(grid.Bracket(-1e300), 0);
  EXPECT_EQ(grid.Bracket(1e300), 7);
  // Sizes are checked before they become integers.
  EXPECT_FALSE(KnotGrid::ForTimes({0.0, 1e12}, 1e-3, 1e13, &grid, &why));
  EXPECT_NE(why.find("more than 10000000 trajectory knots"), std::string::npos)
      << why;
}

// Two flights 1e7 s apart (the second the first replayed): two independent
// trajectories, shared biases, exact, in the memory of two short flights.
TEST(Batch, NoiseFreeFlightsFarApartAreSegmentsOfOneCalibration) {
  const SimulatedFlight flight =
      SimulateOrFail(NoiseFreeProblem({14.9, -15.0, 7.25, -3.5}), 1);
  FlightLog log = flight.log;
  for (Measurement m : flight.log.measurements) {
    m.time_s += 1e7;
    log.measurements.push_back(m);
  }
  BatchOptions options;
  options.model.target_height_m = 20.0;
  const BatchResult result = CalibrateBatch(log, options);
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  ASSERT_EQ(result.calibration.segments.size(), 2u);
  EXPECT_EQ(result.calibration.segments[1].measurements,
            static_cast<int>(flight.log.measurements.size()));
  EXPECT_EQ(result.calibration.knots, 2 * result.calibration.segments[0].knots);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-6) << r;
  }
}

// One stray row far from the flight cannot fix a trajectory of its own: it is
// left out, counted as an outlier, and named in a warning.
TEST(Batch, AnIsolatedRowIsLeftOutWithAWarning) {
  const SimulatedFlight flight =
      SimulateOrFail(NoiseFreeProblem({1.0, 2.0, 3.0, 4.0}), 1);
  FlightLog log = flight.log;
  Measurement stray = log.measurements[10];
  stray.time_s += 1e7;
  log.measurements.insert(log.measurements.begin() + 20, stray);  // unsorted
  BatchOptions options;
  options.model.target_height_m = 20.0;
  const BatchResult result = CalibrateBatch(log, options);
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_EQ(result.calibration.excluded, 1);
  EXPECT_EQ(result.calibration.segments.size(), 1u);
  ASSERT_EQ(result.residuals.size(), log.measurements.size());
  EXPECT_TRUE(result.residuals[20].excluded);
  EXPECT_TRUE(result.residuals[20].outlier);
  EXPECT_FALSE(result.residuals[21].excluded);
  EXPECT_EQ(result.calibration.radars[stray.radar].outliers, 1);
  bool warned = false;
  for (const std::string& w : result.calibration.warnings)
    warned |= w.find("1 measurement(s) left out") != std::string::npos;
  EXPECT_TRUE(warned);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(ErrorDeg(result.calibration, flight.truth, r), 0.0, 1e-6) << r;
  }
}

// Co-located radars: the ranges cannot place the drone, whatever the compass
// says; both estimators fail and say why, instead of returning numbers.
TEST(Batch, CoLocatedRadarsFailInBothEstimators) {
  Problem problem = NoiseFreeProblem({1.0, 2.0, 3.0, 4.0});
  for (ProblemRadar& radar : problem.radars)
    radar.position_enu_m = Eigen::Vector3d(0.0, 0.0, 2.0);
  problem.radars[0].sensor.range_sigma_m = Distribution::Fixed(0.5);
  const SimulatedFlight flight = SimulateOrFail(problem, 3);
  const BatchResult batch = CalibrateBatch(flight.log, BatchOptions());
  EXPECT_FALSE(batch.calibration.IsUsable());
  EXPECT_NE(batch.calibration.message.find("lines of sight do not cross"),
            std::string::npos)
      << batch.calibration.message;
  const EpochAverageResult baseline =
      CalibrateEpochAverage(flight.log, EpochAverageOptions());
  EXPECT_FALSE(baseline.calibration.IsUsable());
  EXPECT_NE(baseline.calibration.message.find("do not cross"),
            std::string::npos)
      << baseline.calibration.message;
  EXPECT_GT(baseline.calibration.epochs_singular, 0);
}

TEST(Multilaterate, UniqueFixWithThreeRadarsMirrorPairWithTwo) {
  const std::vector<Eigen::Vector3d> antennas = {
      {0, 0, 2}, {1000, 0, 2}, {0, 1000, 5}};
  const Eigen::Vector3d drone(400.0, 300.0, 20.0);
  std::vector<double> slant;
  for (const auto& a : antennas) slant.push_back((drone - a).norm());
  const std::vector<MultilaterationFix> three =
      Multilaterate(antennas, slant, 20.0);
  ASSERT_EQ(three.size(), 1u);
  EXPECT_LT((three[0].position_en_m - drone.head<2>()).norm(), 1e-6);
  const std::vector<MultilaterationFix> two =
      Multilaterate({antennas[0], antennas[1]}, {slant[0], slant[1]}, 20.0);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_LT(std::min((two[0].position_en_m - drone.head<2>()).norm(),
                     (two[1].position_en_m - drone.head<2>()).norm()),
            1e-6);
  EXPECT_NEAR(two[0].position_en_m.y(), -two[1].position_en_m.y(),
              1e-6);  // mirror images
}

struct MonteCarlo {
  std::vector<double> batch_sum2, crlb_sum2, baseline_sum2;
  double nees_sum = 0.0;
  int samples = 0;
};

MonteCarlo RunMonteCarlo(const std::string& problem_name, int runs) {
  const Problem problem = testing::LoadProblem(problem_name);
  const int n = static_cast<int>(problem.radars.size());
  MonteCarlo mc{std::vector<double>(n), std::vector<double>(n),
                std::vector<double>(n)};
  const BatchOptions options;
  for (int seed = 1; seed <= runs; ++seed) {
    const SimulatedFlight flight = SimulateOrFail(problem, seed);
    const BatchResult batch = CalibrateBatch(flight.log, options);
    const EpochAverageResult baseline =
        CalibrateEpochAverage(flight.log, EpochAverageOptions());
    const CrlbResult bound = CrlbAtTruth(flight, options.model);
    EXPECT_TRUE(batch.calibration.IsUsable())
        << seed << ": " << batch.calibration.message;
    if (!batch.calibration.IsUsable() || !baseline.calibration.IsUsable())
      continue;
    for (int r = 0; r < n; ++r) {
      const double e = ErrorDeg(batch.calibration, flight.truth, r);
      const double sigma =
          RadToDeg(batch.calibration.radars[r].azimuth_correction_sigma_rad);
      mc.batch_sum2[r] += e * e;
      mc.crlb_sum2[r] += std::pow(RadToDeg(bound.azimuth_bias_sigma_rad[r]), 2);
      mc.baseline_sum2[r] +=
          std::pow(ErrorDeg(baseline.calibration, flight.truth, r), 2);
      mc.nees_sum += (e / sigma) * (e / sigma);
      ++mc.samples;
    }
  }
  return mc;
}

// The paper's 4-radar setup over 100 flights. The absolute bar (0.045
// deg) sits at the physical limit for this setup: with scan rates drawn from
// {2, 1, 1.5, 0.5} Hz a radar makes ~320-1280 detections in 640 s, so its own
// bound sigma_a / sqrt(N) has an RMS over the draws of 0.043-0.047 deg (the
// CRLB computed here). An estimator cannot beat it on average, so the test
// holds the batch to the bound itself: per-radar RMS error <= 1.15 x RMS CRLB,
// and reported sigmas consistent (NEES).
TEST(BatchMonteCarlo, PaperFourRadarAtTheCramerRaoBound) {
  const int runs = 100;
  const MonteCarlo mc = RunMonteCarlo("paper_4radar", runs);
  for (size_t r = 0; r < mc.batch_sum2.size(); ++r) {
    const double rms = std::sqrt(mc.batch_sum2[r] / runs);
    const double crlb = std::sqrt(mc.crlb_sum2[r] / runs);
    const double baseline = std::sqrt(mc.baseline_sum2[r] / runs);
    std::printf(
        "paper_4radar R%zu: batch RMS %.4f deg, CRLB RMS %.4f, efficiency "
        "%.3f, "
        "epoch_average RMS %.4f\n",
        r + 1, rms, crlb, rms / crlb, baseline);
    EXPECT_LE(rms, 1.15 * crlb) << "radar " << r;
    EXPECT_LE(rms, 0.05) << "radar " << r;
  }
  const double nees = mc.nees_sum / mc.samples;
  std::printf("paper_4radar: NEES %.3f over %d radar-runs\n", nees, mc.samples);
  EXPECT_GE(nees, 0.7);
  EXPECT_LE(nees, 1.4);
}

TEST(BatchMonteCarlo, FivePercentClutterWithinBarAndHalfTheBaseline) {
  const int runs = 100;
  const MonteCarlo mc = RunMonteCarlo("stress_clutter", runs);
  for (size_t r = 0; r < mc.batch_sum2.size(); ++r) {
    const double rms = std::sqrt(mc.batch_sum2[r] / runs);
    const double baseline = std::sqrt(mc.baseline_sum2[r] / runs);
    std::printf(
        "stress_clutter R%zu: batch RMS %.4f deg, epoch_average RMS %.4f "
        "(ratio %.2f)\n",
        r + 1, rms, baseline, rms / baseline);
    EXPECT_LE(rms, 0.05) << "radar " << r;
    EXPECT_LE(rms, 0.5 * baseline) << "radar " << r;
  }
  const double nees = mc.nees_sum / mc.samples;
  std::printf("stress_clutter: NEES %.3f\n", nees);
  EXPECT_GE(nees, 0.7);
  EXPECT_LE(nees, 1.4);
}

// 25% of the detections with a gross azimuth error (uniform in +-30 deg) and a
// correct range: the clutter mixture keeps the batch near the bound of the
// inliers alone with an honest sigma (quad_log was at ~4x the bound, NEES ~16).
TEST(BatchMonteCarlo, QuarterAzimuthClutterNearTheInliersBound) {
  const int runs = 30;
  const MonteCarlo mc = RunMonteCarlo("stress_clutter_azimuth25", runs);
  double batch = 0.0, crlb = 0.0;
  for (size_t r = 0; r < mc.batch_sum2.size(); ++r) {
    batch += mc.batch_sum2[r];
    crlb += mc.crlb_sum2[r];
  }
  const double efficiency = std::sqrt(batch / crlb);
  const double nees = mc.nees_sum / mc.samples;
  std::printf("stress_clutter_azimuth25: efficiency %.3f, NEES %.3f\n",
              efficiency, nees);
  EXPECT_LE(efficiency, 1.25);
  EXPECT_GE(nees, 0.6);
  EXPECT_LE(nees, 1.5);
}

TEST(Batch, ReportsEachRadarsClutterShareAndBothSigmas) {
  const Problem problem = testing::LoadProblem("stress_clutter_azimuth25");
  const SimulatedFlight flight = SimulateOrFail(problem, 3);
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  for (const RadarCalibration& rc : result.calibration.radars) {
    EXPECT_NEAR(rc.clutter_share, 0.25, 0.04) << rc.id;
    EXPECT_NEAR(RadToDeg(rc.clutter_azimuth_spread_rad), 30.0, 4.0) << rc.id;
    EXPECT_GT(rc.azimuth_correction_sandwich_sigma_rad, 0.0) << rc.id;
    EXPECT_GT(rc.azimuth_correction_model_sigma_rad, 0.0) << rc.id;
  }
}

// A drone climbing 20 -> 120 m seen by 2D radars (a height the model holds
// constant): its range residuals look like dense clutter near the track, and
// on this flight the mixture's solve does not converge. The calibration falls
// back to quad_log and says so instead of failing (the constant model:
// --model=auto fits the climb's profile instead).
TEST(Batch, FallsBackToQuadLogWhenTheMixtureDoesNotSettle) {
  const Problem problem = testing::LoadProblem("stress_climb");
  const SimulatedFlight flight =
      SimulateOrFail(problem, 17797511264756998531ULL);
  const BatchResult result =
      CalibrateBatch(flight.log, testing::ConstantModelOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  bool warned = false;
  for (const std::string& w : result.calibration.warnings)
    warned |= w.find("fell back to --loss=quad_log") != std::string::npos;
  EXPECT_TRUE(warned);
  for (int r = 0; r < 4; ++r) {
    EXPECT_LT(std::abs(ErrorDeg(result.calibration, flight.truth, r)), 0.5);
    EXPECT_TRUE(std::isnan(result.calibration.radars[r].clutter_share));
  }
}

}  // namespace
}  // namespace radarcal
