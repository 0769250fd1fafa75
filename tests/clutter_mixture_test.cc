// The clutter-mixture loss, its EM fit, and the sandwich covariance, each
// against a case whose answer is known in closed form.
#include "radarcal/estimators/clutter_mixture.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/information.h"
#include "radarcal/estimators/robust_loss.h"
#include "radarcal/sim/random.h"

namespace radarcal {
namespace {

TEST(MixtureLoss, LeastSquaresWithoutClutter) {
  MixtureLoss loss;
  loss.Set(0.0, 0.3);
  for (double s : {0.0, 1.0, 9.0, 100.0}) {
    double rho[3];
    loss.Evaluate(s, rho);
    EXPECT_NEAR(rho[0], s, 1e-12);
    EXPECT_NEAR(rho[1], 1.0, 1e-12);
    EXPECT_NEAR(rho[2], 0.0, 1e-12);
  }
}

TEST(MixtureLoss, DerivativesMatchFiniteDifferencesAndNeverOverflow) {
  MixtureLoss loss;
  loss.Set(0.2, 0.05);
  const double h = 1e-6;
  for (double s : {0.0, 0.5, 4.0, 9.0, 16.0, 30.0}) {
    double rho[3], up[3], down[3];
    loss.Evaluate(s, rho);
    loss.Evaluate(s + h, up);
    loss.Evaluate(std::max(0.0, s - h), down);
    const double step = s + h - std::max(0.0, s - h);
    EXPECT_NEAR(rho[1], (up[0] - down[0]) / step, 1e-6) << s;
    EXPECT_NEAR(rho[2], (up[1] - down[1]) / step, 1e-6) << s;
    // The weight is the posterior inlier probability.
    EXPECT_NEAR(rho[1], loss.InlierProbability(s), 1e-12);
  }
  EXPECT_NEAR(loss.InlierProbability(0.0), 0.8 / (0.8 + 0.2 * 0.05), 1e-12);
  double rho[3];
  loss.Evaluate(1e8, rho);
  EXPECT_TRUE(std::isfinite(rho[0]));
  EXPECT_EQ(rho[1], 0.0);
  // Beyond the crossover the cost grows no more: clutter costs a constant.
  double far[3];
  loss.Evaluate(1e4, far);
  EXPECT_NEAR(rho[0], far[0], 1e-9);
}

// Residual records of one radar: inliers N(0, sigma) in range and azimuth, and
// a `share` of clutter uniform in +-spread_deg of azimuth (range correct).
std::vector<ResidualRecord> Residuals(int n, double share, double sigma_deg,
                                      double spread_deg, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<ResidualRecord> records(n);
  for (ResidualRecord& r : records) {
    r.radar = 0;
    r.range_residual_m = rng.Normal();
    r.azimuth_residual_rad =
        rng.Uniform() < share ? DegToRad(rng.Uniform(-spread_deg, spread_deg))
                              : DegToRad(sigma_deg) * rng.Normal();
  }
  return records;
}

TEST(ClutterMixture, EstimatesShareAndInlierSigmaAtAQuarterClutter) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    std::vector<NoiseSigmas> sigmas(1);
    // A fit-free sigma inflated by the clutter, as noise.cc gives it.
    sigmas[0].azimuth_rad = DegToRad(6.0);
    std::vector<ClutterMixture> mixtures;
    FitClutterMixtures(Residuals(20000, 0.25, 1.0, 30.0, seed), &sigmas,
                       &mixtures);
    EXPECT_NEAR(mixtures[0].clutter_share, 0.25, 0.015) << seed;
    EXPECT_NEAR(RadToDeg(sigmas[0].azimuth_rad), 1.0, 0.03) << seed;
    EXPECT_NEAR(RadToDeg(mixtures[0].azimuth_spread_rad), 30.0, 2.0) << seed;
  }
}

TEST(ClutterMixture, CleanDataGiveNoClutterAndTheSampleSigma) {
  std::vector<NoiseSigmas> sigmas(1);
  sigmas[0].azimuth_rad = DegToRad(1.2);
  std::vector<ClutterMixture> mixtures;
  FitClutterMixtures(Residuals(20000, 0.0, 1.0, 30.0, 7), &sigmas, &mixtures);
  EXPECT_LT(mixtures[0].clutter_share, 0.01);
  EXPECT_NEAR(RadToDeg(sigmas[0].azimuth_rad), 1.0, 0.02);
}

// y_i = c + e_i with e_i ~ N(0, true_sigma) whitened by a stated sigma of 1.
class OffsetCost : public ceres::SizedCostFunction<1, 1> {
 public:
  explicit OffsetCost(double y) : y_(y) {}
  bool Evaluate(double const* const* x, double* r,
                double** jacobians) const override {
    r[0] = x[0][0] - y_;
    if (jacobians != nullptr && jacobians[0] != nullptr) jacobians[0][0] = 1.0;
    return true;
  }

 private:
  double y_;
};

TEST(Sandwich, FollowsTheActualNoiseWhenTheStatedSigmaIsWrong) {
  const int n = 20000;
  const double true_sigma = 2.0;
  Rng rng(11);
  double c = 0.0;
  ceres::Problem problem;
  std::vector<ceres::ResidualBlockId> blocks;
  double mean = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = true_sigma * rng.Normal();
    mean += y / n;
    blocks.push_back(problem.AddResidualBlock(new OffsetCost(y), nullptr, &c));
  }
  c = mean;  // the least-squares solution
  MarginalOptions options;
  options.sandwich = true;
  MarginalInformation result;
  ASSERT_TRUE(MarginalizeOnto(&problem, blocks, {}, {&c}, options, &result));
  EXPECT_NEAR(std::sqrt(result.covariance(0, 0)), 1.0 / std::sqrt(n), 1e-12);
  EXPECT_NEAR(std::sqrt(result.sandwich_covariance(0, 0)) * std::sqrt(n),
              true_sigma, 0.03);
  EXPECT_EQ(result.clusters, n);
  // One cluster per 100 blocks: the same answer for independent noise.
  options.clusters.resize(n);
  for (int i = 0; i < n; ++i) options.clusters[i] = i / 100;
  ASSERT_TRUE(MarginalizeOnto(&problem, blocks, {}, {&c}, options, &result));
  EXPECT_EQ(result.clusters, n / 100);
  EXPECT_NEAR(std::sqrt(result.sandwich_covariance(0, 0)) * std::sqrt(n),
              true_sigma, 0.25);
}

}  // namespace
}  // namespace radarcal
