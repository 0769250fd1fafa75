// The paper's baseline: Eq. (25) interpolation (including 0/360 and gaps), one
// Gauss-Newton epoch against a hand-computed answer, exactness on a noise-free
// synchronous flight, and accuracy over 200 simulated paper flights.
#include "radarcal/estimators/epoch_average.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/radar_series.h"
#include "radarcal/sim/simulator.h"
#include "test_util.h"

namespace radarcal {
namespace {

FlightLog TwoRowLog(
    const std::vector<std::pair<double, double>>& time_azimuth_deg) {
  FlightLog log;
  log.network.radars = {{"A"}, {"B"}};
  for (const auto& [t, azimuth_deg] : time_azimuth_deg) {
    Measurement m;
    m.time_s = t;
    m.radar = 0;
    m.range_m = 1000.0 + 10.0 * t;
    m.azimuth_rad = DegToRad(azimuth_deg);
    log.measurements.push_back(m);
  }
  return log;
}

TEST(Interpolation, LinearBetweenNeighboursEq25) {
  const FlightLog log = TwoRowLog({{0.0, 10.0}, {2.0, 20.0}, {3.0, 40.0}});
  const RadarSeries s = RadarSeries::FromLog(log)[0];
  InterpolatedReading r;
  ASSERT_TRUE(s.InterpolateAt(0.5, 5.0, &r));
  EXPECT_NEAR(r.range_m, 1005.0, 1e-12);
  EXPECT_NEAR(RadToDeg(r.azimuth_rad), 12.5, 1e-12);
  EXPECT_EQ(r.before, 0);
  EXPECT_EQ(r.after, 1);
  ASSERT_TRUE(s.InterpolateAt(2.0, 5.0, &r));  // a measurement's own time
  EXPECT_NEAR(RadToDeg(r.azimuth_rad), 20.0, 1e-12);
  EXPECT_FALSE(s.InterpolateAt(-0.1, 5.0, &r));  // before the first
  EXPECT_FALSE(s.InterpolateAt(3.1, 5.0, &r));   // after the last
}

TEST(Interpolation, AzimuthCrossingNorthIsUnwrapped) {
  // 359 deg then 3 deg: halfway is 1 deg, not 181 deg.
  const RadarSeries s =
      RadarSeries::FromLog(TwoRowLog({{0.0, 359.0}, {1.0, 3.0}}))[0];
  InterpolatedReading r;
  ASSERT_TRUE(s.InterpolateAt(0.5, 5.0, &r));
  EXPECT_NEAR(RadToDeg(WrapToPi(r.azimuth_rad)), 1.0, 1e-12);
  ASSERT_TRUE(s.InterpolateAt(0.25, 5.0, &r));
  EXPECT_NEAR(RadToDeg(WrapToPi(r.azimuth_rad)), 0.0, 1e-12);
  // And the other way, 2 deg then 358 deg.
  const RadarSeries back =
      RadarSeries::FromLog(TwoRowLog({{0.0, 2.0}, {1.0, 358.0}}))[0];
  ASSERT_TRUE(back.InterpolateAt(0.5, 5.0, &r));
  EXPECT_NEAR(RadToDeg(WrapToPi(r.azimuth_rad)), 0.0, 1e-12);
}

TEST(Interpolation, GapLongerThanTheMaximumIsRefused) {
  const RadarSeries s =
      RadarSeries::FromLog(TwoRowLog({{0.0, 10.0}, {4.0, 20.0}}))[0];
  InterpolatedReading r;
  EXPECT_FALSE(s.InterpolateAt(2.0, 3.9, &r));
  EXPECT_TRUE(s.InterpolateAt(2.0, 4.0, &r));
}

// Hand-computed epoch: radars at (0, 0) and (1000, 0), drone at (500, 500).
// True azimuths are 45 and 315 deg, horizontal ranges 500 sqrt(2). The radars
// read their azimuths with errors +2 and -3 deg; the start comes from radar A's
// reading.
TEST(SolveEpoch, HandComputedTwoRadarEpoch) {
  const std::vector<Eigen::Vector2d> antennas = {{0.0, 0.0}, {1000.0, 0.0}};
  const double d = 500.0 * std::sqrt(2.0);
  const std::vector<double> horizontal = {d, d};
  const std::vector<double> azimuth = {DegToRad(45.0 + 2.0),
                                       DegToRad(315.0 - 3.0)};
  EpochAverageOptions options;
  options.convergence_m = 1e-6;  // iterate to the exact solution
  EpochSolution solution;
  ASSERT_TRUE(SolveEpoch(antennas, horizontal, azimuth, options, &solution));
  EXPECT_NEAR(solution.position_en_m.x(), 500.0, 1e-6);
  EXPECT_NEAR(solution.position_en_m.y(), 500.0, 1e-6);
  EXPECT_NEAR(RadToDeg(solution.delta_rad[0]), 2.0, 1e-8);
  EXPECT_NEAR(RadToDeg(solution.delta_rad[1]), -3.0, 1e-8);
  EXPECT_GE(solution.iterations, 2);
}

TEST(SolveEpoch, StopsAtTheIterationCap) {
  const std::vector<Eigen::Vector2d> antennas = {{0.0, 0.0}, {1000.0, 0.0}};
  const std::vector<double> horizontal = {707.1, 707.1};
  const std::vector<double> azimuth = {DegToRad(60.0), DegToRad(300.0)};
  EpochAverageOptions options;
  options.max_iterations = 1;
  EpochSolution solution;
  EXPECT_FALSE(SolveEpoch(antennas, horizontal, azimuth, options, &solution));
}

// Eq. (20)'s normal matrix at a point `p` seen by radars at `antennas`, as
// SolveEpoch builds it.
Eigen::MatrixXd NormalMatrix(const std::vector<Eigen::Vector2d>& antennas,
                             const Eigen::Vector2d& p,
                             std::vector<double>* ranges,
                             double* range_min_eigenvalue) {
  const int n = static_cast<int>(antennas.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, n + 2);
  Eigen::Matrix2d range_information = Eigen::Matrix2d::Zero();
  ranges->clear();
  for (int r = 0; r < n; ++r) {
    const double dx = p.x() - antennas[r].x(), dy = p.y() - antennas[r].y();
    const double d0 = std::hypot(dx, dy);
    a(2 * r, 0) = dx / d0;
    a(2 * r, 1) = dy / d0;
    a(2 * r + 1, 0) = dy / (d0 * d0);
    a(2 * r + 1, 1) = -dx / (d0 * d0);
    a(2 * r + 1, 2 + r) = 1.0;
    const Eigen::Vector2d u(dx / d0, dy / d0);
    range_information += u * u.transpose();
    ranges->push_back(d0);
  }
  *range_min_eigenvalue =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(range_information)
          .eigenvalues()(0);
  return a.transpose() * a;
}

// SolveEpoch skips the LDLT's condition estimate where NormalConditionBound
// shows it would pass: the bound must hold over the true 1-norm condition and
// over the estimate's reciprocal, on good and on nearly degenerate geometry
// (a point next to a radar, radars almost in a line, up to 64 radars).
TEST(SolveEpoch, ConditionBoundHoldsOverTheEstimate) {
  std::mt19937 random(3);
  std::uniform_real_distribution<double> coordinate(-3000.0, 3000.0);
  int tight = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 2 + trial % 63;
    std::vector<Eigen::Vector2d> antennas;
    const bool in_a_line = trial % 5 == 1;
    for (int r = 0; r < n; ++r) {
      antennas.emplace_back(coordinate(random), in_a_line
                                                    ? 1e-3 * coordinate(random)
                                                    : coordinate(random));
    }
    Eigen::Vector2d p(coordinate(random), coordinate(random));
    if (trial % 7 == 2) {  // next to a radar
      p = antennas[0] +
          Eigen::Vector2d(1.0, 1.0) * std::pow(10.0, -(trial % 9));
    }
    std::vector<double> ranges;
    double lambda = 0.0;
    const Eigen::MatrixXd normal = NormalMatrix(antennas, p, &ranges, &lambda);
    if (!(lambda >= 1e-6)) continue;  // refused before the condition test
    const double bound = NormalConditionBound(ranges, lambda);
    const Eigen::MatrixXd inverse = normal.inverse();
    const double condition = normal.cwiseAbs().colwise().sum().maxCoeff() *
                             inverse.cwiseAbs().colwise().sum().maxCoeff();
    EXPECT_LE(condition, bound * (1.0 + 1e-9)) << "trial " << trial;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
    EXPECT_GE(ldlt.rcond(), (1.0 - 1e-9) / bound) << "trial " << trial;
    tight += bound < 100.0 * condition;
  }
  EXPECT_GT(tight, 100);  // the bound is not vacuous
}

// All radars scan at the same instants (no interpolation error) and the drone
// height is known (Eq. 5 exact): the paper's method is then exact.
TEST(EpochAverage, NoiseFreeSynchronousFlightIsExact) {
  Route route;
  route.waypoints_enu_m = {
      {-600.0, -600.0}, {600.0, -500.0}, {500.0, 600.0}, {-500.0, 400.0}};
  route.height_m = 20.0;
  FlightPath path;
  std::string error;
  ASSERT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  FlightLog log;
  const std::vector<double> bias_deg = {14.0, -9.5, 3.25, -15.0};
  const std::vector<Eigen::Vector3d> antennas = {
      {-1000, -1000, 2}, {1000, -1000, 2}, {1000, 1000, 3}, {-1000, 1000, 2}};
  for (int r = 0; r < 4; ++r)
    log.network.radars.push_back({"R" + std::to_string(r), antennas[r]});
  for (double t = 0.0; t <= path.duration_s(); t += 1.0) {
    for (int r = 0; r < 4; ++r) {
      const Eigen::Vector3d d = path.Position(t) - antennas[r];
      log.measurements.push_back(
          {t, r, d.norm(),
           WrapToTwoPi(std::atan2(d.x(), d.y()) + DegToRad(bias_deg[r]))});
    }
  }
  EpochAverageOptions options;
  options.height_model = BaselineHeightModel::kKnownHeight;
  options.target_height_m = 20.0;
  const EpochAverageResult result = CalibrateEpochAverage(log, options);
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_GT(result.calibration.epochs_used, 300);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(RadToDeg(result.calibration.radars[r].azimuth_correction_rad),
                -bias_deg[r], 1e-6)
        << r;
  }
}

TEST(EpochAverage, FailsWithoutCommonEpochs) {
  FlightLog log;
  log.network.radars = {{"A", {0, 0, 0}}, {"B", {1000, 0, 0}}};
  for (int i = 0; i < 10; ++i) {
    log.measurements.push_back({1.0 * i, 0, 500.0, 0.5});
    log.measurements.push_back({100.0 + i, 1, 500.0, 0.5});
  }
  const EpochAverageResult result =
      CalibrateEpochAverage(log, EpochAverageOptions());
  EXPECT_FALSE(result.calibration.IsUsable());
  EXPECT_EQ(result.calibration.epochs_used, 0);
  EXPECT_NE(result.calibration.message.find("no common epochs"),
            std::string::npos);
}

// 200 simulated flights of the paper's 4-radar setup (the paper's own
// assumptions: 2D radars, assumed elevation 5 deg). The bound is a few
// hundredths of a degree.
TEST(EpochAverage, PaperFourRadarErrorRmsWithinTenthOfADegree) {
  const Problem problem = testing::LoadProblem("paper_4radar");
  std::vector<double> sum2(4, 0.0);
  const int runs = 200;
  for (int seed = 1; seed <= runs; ++seed) {
    const SimulatedFlight flight = testing::SimulateOrFail(problem, seed);
    const EpochAverageResult result =
        CalibrateEpochAverage(flight.log, EpochAverageOptions());
    ASSERT_TRUE(result.calibration.IsUsable())
        << seed << ": " << result.calibration.message;
    for (int r = 0; r < 4; ++r) {
      const double e =
          WrapToPi(result.calibration.radars[r].azimuth_correction_rad +
                   flight.truth.radars[r].azimuth_bias_rad);
      sum2[r] += RadToDeg(e) * RadToDeg(e);
    }
  }
  for (int r = 0; r < 4; ++r) {
    const double rms = std::sqrt(sum2[r] / runs);
    EXPECT_LE(rms, 0.1) << "radar " << r;
    std::printf("epoch_average radar R%d: error RMS %.4f deg over %d flights\n",
                r + 1, rms, runs);
  }
}

}  // namespace
}  // namespace radarcal

namespace radarcal {
namespace {

struct VariantResult {
  double rms_deg = 0.0, worst_deg = 0.0, worse_share = 0.0;
};

VariantResult RunVariant(const Problem& problem,
                         const EpochAverageOptions& options, int runs) {
  VariantResult v;
  double sum2 = 0.0;
  int samples = 0, worse = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    const SimulatedFlight flight = testing::SimulateOrFail(problem, seed);
    const EpochAverageResult result =
        CalibrateEpochAverage(flight.log, options);
    EXPECT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    for (size_t r = 0; r < flight.truth.radars.size(); ++r) {
      const double bias = flight.truth.radars[r].azimuth_bias_rad;
      const double after = RadToDeg(
          WrapToPi(result.calibration.radars[r].azimuth_correction_rad + bias));
      sum2 += after * after;
      v.worst_deg = std::max(v.worst_deg, std::abs(after));
      worse += std::abs(after) > std::abs(RadToDeg(bias));
      ++samples;
    }
  }
  v.rms_deg = std::sqrt(sum2 / samples);
  v.worse_share = static_cast<double>(worse) / samples;
  return v;
}

// The paper's printed accuracy (sigma 3.1-3.8 deg, worst ~10 deg, radars that
// get worse) is not what Eqs. (12)-(25) give; it appears only when Gauss-Newton
// is cut to a single linearised step, most strongly from Eq. (14) as printed.
// This test keeps that evidence (README, "The paper's method") reproducible.
TEST(EpochAverage, PaperSymptomsNeedATruncatedGaussNewton) {
  const Problem problem = testing::LoadProblem("paper_4radar");
  const int runs = 60;
  EpochAverageOptions faithful;
  EpochAverageOptions printed = faithful;
  printed.eq14_as_printed = true;
  EpochAverageOptions one_step = faithful;
  one_step.max_iterations = 1;
  one_step.keep_capped_epochs = true;
  EpochAverageOptions printed_one_step = one_step;
  printed_one_step.eq14_as_printed = true;
  const VariantResult a = RunVariant(problem, faithful, runs);
  const VariantResult b = RunVariant(problem, printed, runs);
  const VariantResult c = RunVariant(problem, one_step, runs);
  const VariantResult d = RunVariant(problem, printed_one_step, runs);
  for (const auto& [name, v] :
       std::vector<std::pair<const char*, VariantResult>>{
           {"as written (Eq. 1 start, iterate to 1 m)", a},
           {"Eq. 14 as printed, iterate to 1 m", b},
           {"one linearised step", c},
           {"Eq. 14 as printed, one step", d}}) {
    std::printf(
        "%-42s RMS %6.3f deg, worst %6.2f deg, worse than before %5.1f%%\n",
        name, v.rms_deg, v.worst_deg, 100.0 * v.worse_share);
  }
  EXPECT_LT(a.rms_deg, 0.1);
  EXPECT_LT(b.rms_deg, 0.1);  // the start does not matter once iterated
  EXPECT_GT(c.rms_deg, 0.3);
  EXPECT_GT(d.rms_deg, 2.0);  // degrees, as printed in the paper
  EXPECT_GT(d.worst_deg, 6.0);
  EXPECT_GT(d.worse_share, 0.05);
  EXPECT_EQ(a.worse_share, 0.0);
}

}  // namespace
}  // namespace radarcal
