// Route planning: the expected bound of a route against the bound at the truth
// of simulated flights of it, the floor sigma_A / sqrt(N) in the known-track
// case, the route files (route.csv, mission.plan) and the planner.
#include <gtest/gtest.h>

#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/plan/expected_bound.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;
using testing::SimulateOrFail;

// The paper's 3-radar problem with every radar's sensor fixed: sigmas 1 m and
// 1 deg, the rates of the square network's helper (2, 1, 1.5 Hz).
Problem FixedPaperProblem(double range_sigma_m) {
  Problem problem = LoadProblem("paper_3radar");
  const double rates[] = {2.0, 1.0, 1.5};
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    SensorModel& s = problem.radars[r].sensor;
    s.range_sigma_m = Distribution::Fixed(range_sigma_m);
    s.azimuth_sigma_deg = Distribution::Fixed(1.0);
    s.scan_rate_hz = Distribution::Fixed(rates[r]);
  }
  return problem;
}

FlightPath PathOf(const Route& route) {
  FlightPath path;
  std::string error;
  EXPECT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  return path;
}

TEST(ExpectedBound, MatchesTheBoundAtTheTruthOverSeeds) {
  const Problem problem = FixedPaperProblem(1.0);
  const FlightPath path = PathOf(problem.route);
  const BatchModel model;
  const ExpectedBound expected = ComputeExpectedBound(
      NetworkOfProblem(problem), NominalFromProblem(problem), path, model);
  ASSERT_FALSE(expected.singular);
  constexpr int kSeeds = 6;
  std::vector<double> mean_square(problem.radars.size(), 0.0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const CrlbResult truth = CrlbAtTruth(SimulateOrFail(problem, seed), model);
    for (size_t r = 0; r < mean_square.size(); ++r)
      mean_square[r] += std::pow(truth.azimuth_bias_sigma_rad[r], 2) / kSeeds;
  }
  for (size_t r = 0; r < mean_square.size(); ++r) {
    const double ratio =
        expected.radars[r].azimuth_bias_sigma_rad / std::sqrt(mean_square[r]);
    EXPECT_NEAR(ratio, 1.0, 0.02) << problem.radars[r].id;
    // Inside the common coverage the whole flight: the bound is near the
    // floor, never below it.
    EXPECT_GE(expected.radars[r].azimuth_bias_sigma_rad,
              expected.radars[r].floor_rad);
    EXPECT_LT(expected.radars[r].azimuth_bias_sigma_rad,
              1.2 * expected.radars[r].floor_rad);
  }
}

TEST(ExpectedBound, KnownTrackReachesTheFloor) {
  // Ranges of a micrometre fix the track: the bound is sigma_A / sqrt(N), and
  // N is the rate times the flight time.
  const Problem problem = FixedPaperProblem(1e-6);
  const FlightPath path = PathOf(problem.route);
  BatchModel model;
  model.target_height_m = 20.0;
  const std::vector<NominalRadar> nominal = NominalFromProblem(problem);
  const ExpectedBound expected =
      ComputeExpectedBound(NetworkOfProblem(problem), nominal, path, model);
  for (size_t r = 0; r < nominal.size(); ++r) {
    const ExpectedRadarBound& b = expected.radars[r];
    EXPECT_EQ(b.detections,
              static_cast<int>(std::floor(
                  path.duration_s() * nominal[r].scan_rate_hz + 0.5)));
    EXPECT_NEAR(b.floor_rad, DegToRad(1.0) / std::sqrt(b.detections), 1e-15);
    EXPECT_NEAR(b.azimuth_bias_sigma_rad / b.floor_rad, 1.0, 1e-3);
  }
}

TEST(ExpectedBound, NominalOfDrawnSensorsIsTheirRootMeanSquare) {
  const Problem problem = LoadProblem("paper_3radar");
  const NominalRadar n = NominalFromProblem(problem)[0];
  // choice{0.8, 1.0, 1.2, 1.4} deg, {0.6, 0.8, 1.0, 1.2} m, {2, 1, 1.5, 0.5}
  EXPECT_NEAR(RadToDeg(n.azimuth_sigma_rad), std::sqrt(5.04 / 4.0), 1e-9);
  EXPECT_NEAR(n.range_sigma_m, std::sqrt(3.44 / 4.0), 1e-9);
  EXPECT_NEAR(n.scan_rate_hz, 4.0 / (0.5 + 1.0 + 1.0 / 1.5 + 2.0), 1e-9);
  EXPECT_EQ(n.detection_range_m, 2500.0);
}

TEST(ExpectedBound, OutOfRangeRadarHasNoDetections) {
  Problem problem = FixedPaperProblem(1.0);
  problem.faults.detection_range_m = 1300.0;
  problem.radars[2].position_enu_m = {0.0, 5000.0, 2.0};
  const ExpectedBound expected = ComputeExpectedBound(
      NetworkOfProblem(problem), NominalFromProblem(problem),
      PathOf(problem.route), BatchModel());
  EXPECT_EQ(expected.radars[2].detections, 0);
  EXPECT_TRUE(std::isnan(expected.radars[2].floor_rad));
  EXPECT_GT(expected.radars[0].detections, 0);
  EXPECT_LT(expected.radars[0].coverage_s, PathOf(problem.route).duration_s());
}

}  // namespace
}  // namespace radarcal
