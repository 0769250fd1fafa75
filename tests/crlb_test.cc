// The Cramer-Rao bound: a closed-form case (ranges so precise that the track is
// known: the bound is sigma_a / sqrt(N)), the sparse Schur complement against a
// dense inverse, and the bound against the empirical spread of the batch
// estimate over a Monte Carlo.
#include "radarcal/estimators/crlb.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/batch_problem.h"
#include "radarcal/estimators/grouped_cost.h"
#include "radarcal/estimators/information.h"
#include "radarcal/estimators/terms.h"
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

// A short flight (22 s) of FixedSensorProblem and its knot grid under `model`.
SimulatedFlight ShortFlight(uint64_t seed, const BatchModel& model,
                            KnotGrid* grid) {
  Problem problem = FixedSensorProblem(1.0);
  problem.route.waypoints_enu_m = {{-300.0, -200.0}, {-100.0, -100.0}};
  const SimulatedFlight flight = SimulateOrFail(problem, seed);
  std::string why;
  EXPECT_TRUE(BatchGrid(flight.log, model, grid, &why)) << why;
  return flight;
}

// Knots on the flown path moved by `offset` (east, north), the height 20 m.
BatchParameters KnotsOnPath(const SimulatedFlight& flight, const KnotGrid& grid,
                            Eigen::Vector2d offset) {
  BatchParameters parameters(grid.count, 2, 4);
  for (int k = 0; k < grid.count; ++k) {
    const Eigen::Vector3d p = flight.path.Position(grid.Time(k));
    parameters.knot(k)[0] = p.x() + offset.x();
    parameters.knot(k)[1] = p.y() + offset.y();
  }
  *parameters.height() = 20.0;
  return parameters;
}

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
  BatchModel model;
  model.estimate_range_bias = true;
  KnotGrid grid;
  const SimulatedFlight flight = ShortFlight(2, model, &grid);
  BatchParameters parameters = KnotsOnPath(flight, grid, {0.0, 0.0});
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

// One short flight's terms built twice over the same parameters, off the
// truth (nonzero residuals, so that the loss weighs them): into a
// ceres::Problem and into a TermList.
struct TwoBuilds {
  TwoBuilds(const BatchModel& model, uint64_t seed, ceres::LossFunction* loss)
      : flight(ShortFlight(seed, model, &grid)),
        parameters(KnotsOnPath(flight, grid, {3.0, -2.0})),
        sigmas(4),
        losses(4, loss),
        problem(BatchProblemOptions()) {
    *parameters.height() = 25.0;
    BuildBatchProblem(flight.log, model, sigmas, grid, losses, &parameters,
                      &problem, &problem_blocks);
    BuildBatchProblem(flight.log, model, sigmas, grid, losses, &parameters,
                      &list, &list_blocks);
  }

  KnotGrid grid;
  SimulatedFlight flight;
  BatchParameters parameters;
  std::vector<NoiseSigmas> sigmas;
  std::vector<ceres::LossFunction*> losses;
  ceres::Problem problem;
  TermList list;
  BatchBlocks problem_blocks, list_blocks;
};

// The terms alone (TermList, what the bound at the truth uses) and a
// ceres::Problem built from them give the same marginal to the last bit, with
// losses, the sandwich and the nuisance variances.
TEST(Crlb, TermListGivesTheProblemsMarginalBitwise) {
  BatchModel model;
  model.estimate_range_bias = true;
  model.estimate_time_offset = true;
  ceres::CauchyLoss loss(2.0);
  TwoBuilds built(model, 3, &loss);
  ceres::Problem& ceres_problem = built.problem;
  const TermList& terms = built.list;
  const BatchBlocks& problem_blocks = built.problem_blocks;
  const BatchBlocks& term_blocks = built.list_blocks;
  const BatchParameters& parameters = built.parameters;
  ASSERT_EQ(problem_blocks.variable_parameters,
            term_blocks.variable_parameters);
  ASSERT_EQ(problem_blocks.measurements.size(),
            term_blocks.measurements.size());
  ASSERT_EQ(problem_blocks.priors.size(), term_blocks.priors.size());
  const auto is_knot = [&](const double* block) {
    return parameters.IsKnot(block);
  };
  const auto all = [](const BatchBlocks& blocks) {
    std::vector<ceres::ResidualBlockId> ids = blocks.measurements;
    ids.insert(ids.end(), blocks.priors.begin(), blocks.priors.end());
    return ids;
  };
  MarginalOptions options;
  options.apply_loss = true;
  options.clamp_curvature = true;
  options.sandwich = true;
  options.nuisance_variance = true;
  ReducedInformation from_problem, from_terms;
  ASSERT_TRUE(from_problem.Compute(&ceres_problem, all(problem_blocks),
                                   problem_blocks.variable_parameters, is_knot,
                                   options));
  ASSERT_TRUE(from_terms.Compute(terms, all(term_blocks),
                                 term_blocks.variable_parameters, is_knot,
                                 options));
  const MarginalInformation& a = from_problem.marginal();
  const MarginalInformation& b = from_terms.marginal();
  ASSERT_FALSE(a.singular);
  EXPECT_GT(a.covariance.rows(), 8);  // biases, range biases, clock offsets
  EXPECT_TRUE(a.information == b.information);
  EXPECT_TRUE(a.covariance == b.covariance);
  EXPECT_TRUE(a.sandwich_covariance == b.sandwich_covariance);
  EXPECT_TRUE(a.nuisance_variance == b.nuisance_variance);
  EXPECT_EQ(a.min_scaled_eigenvalue, b.min_scaled_eigenvalue);
}

// What the banded solver reads of a TermList is what it would read of the
// Problem built directly (the residual blocks in order, their parameter
// blocks, cost functions and losses, each block's size, constancy and
// bounds), and a Problem replayed from the list is that Problem: the same
// parameter blocks in the same order, with the same sizes, constancy and
// bounds, and the same residual blocks over them. Held constant here: the
// range biases (not estimated); bounded: the height.
TEST(Crlb, TermListReplaysIntoTheProblemBuiltDirectly) {
  BatchModel model;
  model.estimate_time_offset = true;
  ceres::HuberLoss loss(1.0);
  TwoBuilds built(model, 4, &loss);
  ceres::Problem& direct = built.problem;
  const TermList& list = built.list;
  ceres::Problem replayed(ReplayedProblemOptions());
  ProblemTerms replay_sink(&replayed);
  list.Replay(&replay_sink);

  const ProblemTerms direct_terms(&direct);
  std::vector<ceres::ResidualBlockId> direct_ids, list_ids, replayed_ids;
  direct_terms.ResidualBlocks(&direct_ids);
  list.ResidualBlocks(&list_ids);
  replay_sink.ResidualBlocks(&replayed_ids);
  ASSERT_EQ(direct_ids.size(), list_ids.size());
  ASSERT_EQ(direct_ids.size(), replayed_ids.size());
  EXPECT_EQ(list.NumResidualBlocks(), direct.NumResidualBlocks());
  EXPECT_EQ(replayed.NumResiduals(), direct.NumResiduals());
  std::vector<double*> a, b, c;
  for (size_t i = 0; i < direct_ids.size(); ++i) {
    direct_terms.ParameterBlocks(direct_ids[i], &a);
    list.ParameterBlocks(list_ids[i], &b);
    replay_sink.ParameterBlocks(replayed_ids[i], &c);
    ASSERT_EQ(a, b) << i;
    ASSERT_EQ(a, c) << i;
    ASSERT_EQ(direct_terms.Loss(direct_ids[i]), list.Loss(list_ids[i])) << i;
    ASSERT_EQ(list.Cost(list_ids[i]), replay_sink.Cost(replayed_ids[i])) << i;
    ASSERT_EQ(direct_terms.Cost(direct_ids[i])->num_residuals(),
              list.Cost(list_ids[i])->num_residuals());
  }
  std::vector<double*> direct_parameters, replayed_parameters;
  direct.GetParameterBlocks(&direct_parameters);
  replayed.GetParameterBlocks(&replayed_parameters);
  ASSERT_EQ(direct_parameters, replayed_parameters);
  int constant = 0, bounded = 0;
  for (double* block : direct_parameters) {
    const int size = direct.ParameterBlockSize(block);
    EXPECT_EQ(replayed.ParameterBlockSize(block), size);
    EXPECT_EQ(list.TangentSize(block), size);
    const bool fixed = direct.IsParameterBlockConstant(block);
    constant += fixed;
    EXPECT_EQ(list.IsConstant(block), fixed);
    EXPECT_EQ(replayed.IsParameterBlockConstant(block), fixed);
    for (int i = 0; i < size; ++i) {
      const double low = direct.GetParameterLowerBound(block, i);
      bounded += low > -std::numeric_limits<double>::max();
      EXPECT_EQ(list.LowerBound(block, i), low);
      EXPECT_EQ(replayed.GetParameterLowerBound(block, i), low);
      EXPECT_EQ(list.UpperBound(block, i),
                direct.GetParameterUpperBound(block, i));
      EXPECT_EQ(replayed.GetParameterUpperBound(block, i),
                direct.GetParameterUpperBound(block, i));
    }
  }
  EXPECT_GE(constant, 4);  // the range biases
  EXPECT_GE(bounded, 1);   // the height
}

// rho(s) = s + s^2 / 10: rho'' > 0 everywhere, so that Ceres's corrector takes
// its rank-one branch (the batch's own losses are concave).
class ConvexLoss : public ceres::LossFunction {
 public:
  void Evaluate(double s, double rho[3]) const override {
    rho[0] = s + 0.1 * s * s;
    rho[1] = 1.0 + 0.2 * s;
    rho[2] = 0.2;
  }
};

// J^T J of a Jacobian as Ceres::Problem::Evaluate gives it.
Eigen::MatrixXd Normal(const ceres::CRSMatrix& j) {
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(j.num_rows, j.num_cols);
  for (int r = 0; r < j.num_rows; ++r) {
    for (int k = j.rows[r]; k < j.rows[r + 1]; ++k)
      dense(r, j.cols[k]) = j.values[k];
  }
  return dense.transpose() * dense;
}

// The Problem replayed with each knot interval's residual blocks as one
// (ReplayGrouped, what Ceres solves) has the cost, gradient and J^T J of the
// one replayed block by block, at a point off the truth, in far fewer blocks.
void ExpectGroupedAsPerBlock(ceres::LossFunction* loss) {
  BatchModel model;
  model.estimate_time_offset = true;
  TwoBuilds built(model, 5, loss);
  ceres::Problem per_block(ReplayedProblemOptions());
  ceres::Problem grouped(ReplayedProblemOptions());
  ProblemTerms per_block_sink(&per_block), grouped_sink(&grouped);
  built.list.Replay(&per_block_sink);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  built.list.ReplayGrouped(
      &grouped_sink,
      [&](const double* b) { return built.parameters.IsKnot(b); }, &costs);
  EXPECT_FALSE(costs.empty());
  EXPECT_LT(grouped.NumResidualBlocks(), per_block.NumResidualBlocks() / 2);

  ceres::Problem::EvaluateOptions options;  // the same columns in both
  per_block.GetParameterBlocks(&options.parameter_blocks);
  std::vector<double*> grouped_blocks;
  grouped.GetParameterBlocks(&grouped_blocks);
  ASSERT_EQ(grouped_blocks.size(), options.parameter_blocks.size());
  double cost_a = 0.0, cost_b = 0.0;
  std::vector<double> gradient_a, gradient_b;
  ceres::CRSMatrix jacobian_a, jacobian_b;
  ASSERT_TRUE(
      per_block.Evaluate(options, &cost_a, nullptr, &gradient_a, &jacobian_a));
  ASSERT_TRUE(
      grouped.Evaluate(options, &cost_b, nullptr, &gradient_b, &jacobian_b));
  EXPECT_GT(cost_a, 0.0);
  EXPECT_NEAR(cost_b, cost_a, 1e-12 * cost_a);
  const Eigen::Map<const Eigen::VectorXd> ga(gradient_a.data(),
                                             gradient_a.size());
  const Eigen::Map<const Eigen::VectorXd> gb(gradient_b.data(),
                                             gradient_b.size());
  ASSERT_EQ(ga.size(), gb.size());
  EXPECT_LE((ga - gb).lpNorm<Eigen::Infinity>(),
            1e-12 * ga.lpNorm<Eigen::Infinity>());
  const Eigen::MatrixXd ha = Normal(jacobian_a), hb = Normal(jacobian_b);
  EXPECT_LE((ha - hb).lpNorm<Eigen::Infinity>(),
            1e-12 * ha.lpNorm<Eigen::Infinity>());
}

TEST(Crlb, GroupedReplayEvaluatesAsPerBlockWithAConcaveLoss) {
  ceres::CauchyLoss loss(2.0);  // rho'' < 0: Ceres drops the curvature
  ExpectGroupedAsPerBlock(&loss);
}

TEST(Crlb, GroupedReplayEvaluatesAsPerBlockWithAConvexLoss) {
  ConvexLoss loss;
  ExpectGroupedAsPerBlock(&loss);
}

TEST(Crlb, GroupedReplayEvaluatesAsPerBlockWithoutALoss) {
  ExpectGroupedAsPerBlock(nullptr);
}

// Residual blocks on the same two knots and one border block each, as many
// radars on a knot interval: grouped while the group spans at most
// GroupedCost::kMaxGroupBlocks variable blocks, block by block beyond.
struct KnotsAndBorder {
  template <typename T>
  bool operator()(const T* a, const T* b, const T* border, T* residual) const {
    residual[0] = a[0] + b[0] + border[0] - 1.0;
    return true;
  }
};

int ResidualBlocksOfGroupedReplay(int border_blocks) {
  std::vector<double> knots(2, 0.5), border(border_blocks, 0.1);
  TermList list;
  for (double& k : knots) list.AddParameterBlock(&k, 1);
  for (double& b : border) {
    list.AddParameterBlock(&b, 1);
    list.AddResidualBlock(
        new ceres::AutoDiffCostFunction<KnotsAndBorder, 1, 1, 1, 1>(
            new KnotsAndBorder),
        nullptr, {&knots[0], &knots[1], &b});
  }
  ceres::Problem grouped(ReplayedProblemOptions());
  ProblemTerms sink(&grouped);
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  list.ReplayGrouped(
      &sink, [&](const double* b) { return b == &knots[0] || b == &knots[1]; },
      &costs);
  return grouped.NumResidualBlocks();
}

TEST(Crlb, GroupedReplayLeavesWideGroupsBlockByBlock) {
  const int widest = GroupedCost::kMaxGroupBlocks - 2;  // with the two knots
  EXPECT_EQ(ResidualBlocksOfGroupedReplay(widest), 1);
  EXPECT_EQ(ResidualBlocksOfGroupedReplay(widest + 1), widest + 1);
}

// A block that only a residual names has the size that residual declares, in
// the list as in the Problem replayed from it (Ceres's implicit add).
struct SumOfThree {
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = x[0] + x[1] + x[2];
    return true;
  }
};

TEST(Crlb, TermListSizesABlockOnlyAResidualNames) {
  double x[3] = {1.0, 2.0, 3.0}, y = 0.0;
  TermList list;
  list.AddParameterBlock(&y, 1);
  list.AddResidualBlock(
      new ceres::AutoDiffCostFunction<SumOfThree, 1, 3>(new SumOfThree),
      nullptr, {x});
  EXPECT_EQ(list.TangentSize(x), 3);
  EXPECT_EQ(list.TangentSize(&y), 1);
  ceres::Problem replayed(ReplayedProblemOptions());
  ProblemTerms sink(&replayed);
  list.Replay(&sink);
  EXPECT_EQ(replayed.ParameterBlockSize(x), 3);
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
