// The Cramer-Rao bound: a closed-form case (ranges so precise that the track is
// known: the bound is sigma_a / sqrt(N)), the sparse Schur complement against a
// dense inverse, and the bound against the empirical spread of the batch
// estimate over a Monte Carlo.
#include "radarcal/estimators/crlb.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/information.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "test_util.h"

namespace radarcal {
namespace {

// Four radars on the paper's square, fixed sensors, a 150 s route with two
// legs.
Problem FixedSensorProblem(double range_sigma_m) {
  Problem problem = testing::SquareNetworkProblem("fixed_sensor");
  for (ProblemRadar& radar : problem.radars) {
    radar.sensor.range_sigma_m = Distribution::Fixed(range_sigma_m);
    radar.sensor.azimuth_sigma_deg = Distribution::Fixed(1.0);
    radar.sensor.azimuth_bias_deg = {Distribution::Kind::kUniform,
                                     {-15.0, 15.0}};
  }
  problem.route.waypoints_enu_m = {
      {-600.0, -500.0}, {500.0, -300.0}, {-200.0, 600.0}};
  problem.route.height_m = 20.0;
  return problem;
}

using testing::SimulateOrFail;

TEST(Crlb, KnownTrackGivesSigmaOverRootN) {
  const SimulatedFlight flight = SimulateOrFail(FixedSensorProblem(1e-5), 1);
  BatchModel model;
  model.target_height_m = 20.0;
  const CrlbResult bound = CrlbAtTruth(flight, model);
  const std::vector<int> counts = flight.log.CountPerRadar();
  for (int r = 0; r < 4; ++r) {
    const double closed_form = DegToRad(1.0) / std::sqrt(counts[r]);
    EXPECT_NEAR(bound.azimuth_bias_sigma_rad[r] / closed_form, 1.0, 1e-3) << r;
  }
  EXPECT_FALSE(bound.singular);
}

TEST(Crlb, SchurComplementEqualsDenseInverse) {
  Problem problem = FixedSensorProblem(1.0);
  problem.route.waypoints_enu_m = {{-300.0, -200.0}, {-100.0, -100.0}};  // 22 s
  const SimulatedFlight flight = SimulateOrFail(problem, 2);
  BatchModel model;
  model.estimate_range_bias = true;
  KnotGrid grid;
  std::string why;
  ASSERT_TRUE(BatchGrid(flight.log, model, &grid, &why)) << why;
  BatchParameters parameters(grid.count, 2, 4);
  for (int k = 0; k < grid.count; ++k) {
    const Eigen::Vector3d p = flight.path.Position(grid.Time(k));
    parameters.knot(k)[0] = p.x();
    parameters.knot(k)[1] = p.y();
  }
  *parameters.height() = 20.0;
  std::vector<NoiseSigmas> sigmas(4);
  ceres::Problem ceres_problem(BatchProblemOptions());
  BatchBlocks blocks;
  BuildBatchProblem(flight.log, model, sigmas, grid, {}, &parameters,
                    &ceres_problem, &blocks);
  std::vector<double*> nuisance, interest;
  for (double* block : blocks.variable_parameters) {
    (block <= parameters.knot(grid.count - 1) ? nuisance : interest)
        .push_back(block);
  }
  std::vector<ceres::ResidualBlockId> all = blocks.measurements;
  all.insert(all.end(), blocks.priors.begin(), blocks.priors.end());
  MarginalInformation marginal;
  ASSERT_TRUE(
      MarginalizeOnto(&ceres_problem, all, nuisance, interest, &marginal));

  ceres::Problem::EvaluateOptions options;
  options.parameter_blocks = nuisance;
  options.parameter_blocks.insert(options.parameter_blocks.end(),
                                  interest.begin(), interest.end());
  options.residual_blocks = all;
  ceres::CRSMatrix crs;
  ASSERT_TRUE(ceres_problem.Evaluate(options, nullptr, nullptr, nullptr, &crs));
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row) {
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k)
      j(row, crs.cols[k]) = crs.values[k];
  }
  const Eigen::MatrixXd covariance = (j.transpose() * j).inverse();
  const int n = static_cast<int>(interest.size());
  const Eigen::MatrixXd expected = covariance.bottomRightCorner(n, n);
  EXPECT_LT((marginal.covariance - expected).norm(), 1e-9 * expected.norm());
}

// Fixed sensors, so every run has the same bound: the batch's empirical RMS
// error over 200 flights must match it (within the Monte Carlo's own +-10% at 3
// sigma).
TEST(Crlb, MatchesTheEmpiricalSpreadOfTheBatchEstimate) {
  const Problem problem = FixedSensorProblem(1.0);
  BatchOptions options;
  const int runs = 200;
  std::vector<double> sum2(4, 0.0), bound2(4, 0.0);
  for (int seed = 1; seed <= runs; ++seed) {
    const SimulatedFlight flight = SimulateOrFail(problem, seed);
    const BatchResult result = CalibrateBatch(flight.log, options);
    ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    const CrlbResult bound = CrlbAtTruth(flight, options.model);
    for (int r = 0; r < 4; ++r) {
      sum2[r] += std::pow(
          WrapToPi(result.calibration.radars[r].azimuth_correction_rad +
                   flight.truth.radars[r].azimuth_bias_rad),
          2);
      bound2[r] += std::pow(bound.azimuth_bias_sigma_rad[r], 2);
    }
  }
  for (int r = 0; r < 4; ++r) {
    const double ratio = std::sqrt(sum2[r] / bound2[r]);
    std::printf("fixed sensor R%d: RMS error / CRLB = %.3f (CRLB %.4f deg)\n",
                r + 1, ratio, RadToDeg(std::sqrt(bound2[r] / runs)));
    EXPECT_GT(ratio, 0.85) << r;
    EXPECT_LT(ratio, 1.15) << r;
  }
}

}  // namespace
}  // namespace radarcal
