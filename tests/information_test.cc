// The per-knot variances of the information reduction (estimators/
// information.h): on a small banded problem, the diagonal of the full inverse
// computed densely equals MarginalizeOnto's nuisance_variance, and
// ReducedInformation::NuisanceSigma finds each block's columns.
#include "radarcal/estimators/information.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <vector>

namespace radarcal {
namespace {

// r = a . x_k + b . x_{k+1} + c * bias - y: two 2-vectors of neighbouring
// knots and one scalar of interest, like a measurement between two knots.
struct LinearTerm {
  LinearTerm(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double c,
             double y)
      : a_(a), b_(b), c_(c), y_(y) {}
  template <typename T>
  bool operator()(const T* const knot_a, const T* const knot_b,
                  const T* const bias, T* residual) const {
    residual[0] = T(a_.x()) * knot_a[0] + T(a_.y()) * knot_a[1] +
                  T(b_.x()) * knot_b[0] + T(b_.y()) * knot_b[1] +
                  T(c_) * bias[0] - T(y_);
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Vector2d& a,
                                     const Eigen::Vector2d& b, double c,
                                     double y) {
    return new ceres::AutoDiffCostFunction<LinearTerm, 1, 2, 2, 1>(
        new LinearTerm(a, b, c, y));
  }
  const Eigen::Vector2d a_, b_;
  const double c_, y_;
};

TEST(Information, NuisanceVarianceIsTheDiagonalOfTheFullInverse) {
  constexpr int kKnots = 12;
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::vector<double> knots(2 * kKnots, 0.0);
  double biases[2] = {0.0, 0.0};
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> blocks;
  for (int k = 0; k + 1 < kKnots; ++k) {
    for (int m = 0; m < 4; ++m) {
      const Eigen::Vector2d a(normal(rng), normal(rng)),
          b(normal(rng), normal(rng));
      blocks.push_back(problem.AddResidualBlock(
          LinearTerm::Create(a, b, 0.5 + normal(rng), normal(rng)), nullptr,
          &knots[2 * k], &knots[2 * k + 2], &biases[m % 2]));
    }
  }
  std::vector<double*> nuisance, interest = {&biases[0], &biases[1]};
  for (int k = 0; k < kKnots; ++k) nuisance.push_back(&knots[2 * k]);
  MarginalOptions options;
  options.nuisance_variance = true;
  MarginalInformation result;
  ASSERT_TRUE(
      MarginalizeOnto(&problem, blocks, nuisance, interest, options, &result));
  ASSERT_FALSE(result.singular);
  ASSERT_EQ(result.nuisance_variance.size(), 2 * kKnots);

  // The same densely: H = J^T J in the order knots, then biases.
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = nuisance;
  evaluate.parameter_blocks.insert(evaluate.parameter_blocks.end(),
                                   interest.begin(), interest.end());
  evaluate.residual_blocks = blocks;
  ceres::CRSMatrix crs;
  ASSERT_TRUE(problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &crs));
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i)
      j(r, crs.cols[i]) = crs.values[i];
  }
  const Eigen::MatrixXd h = j.transpose() * j;
  const Eigen::MatrixXd inverse =
      h.ldlt().solve(Eigen::MatrixXd::Identity(h.rows(), h.cols()));
  for (int i = 0; i < 2 * kKnots; ++i) {
    EXPECT_NEAR(result.nuisance_variance(i) / inverse(i, i), 1.0, 1e-9) << i;
  }
  // The biases' covariance is the same inverse's corner.
  EXPECT_NEAR(result.covariance(1, 1) / inverse(2 * kKnots + 1, 2 * kKnots + 1),
              1.0, 1e-9);

  // ReducedInformation: per block and component, and NaN for a block that
  // is not a nuisance or when not asked for.
  ReducedInformation reduced;
  std::vector<double*> all = nuisance;
  all.insert(all.end(), interest.begin(), interest.end());
  const auto is_knot = [&](const double* b) {
    return b >= knots.data() && b < knots.data() + knots.size();
  };
  ASSERT_TRUE(reduced.Compute(&problem, blocks, all, is_knot, options));
  EXPECT_NEAR(reduced.NuisanceSigma(&knots[10], 1), std::sqrt(inverse(11, 11)),
              1e-9);
  EXPECT_TRUE(std::isnan(reduced.NuisanceSigma(&biases[0], 0)));
  ASSERT_TRUE(reduced.Compute(&problem, blocks, all, is_knot));
  EXPECT_TRUE(std::isnan(reduced.NuisanceSigma(&knots[10], 1)));
}

}  // namespace
}  // namespace radarcal
