// Cost functions of the batch problem: exact residuals at hand-picked values
// (azimuths near 0/360 and +-180), Jacobians checked with
// ceres::GradientChecker, the analytic Jacobian against autodiff, the Jet-safe
// angle wrap, and the robust losses.
#include "radarcal/estimators/cost_functions.h"

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <memory>

#include "radarcal/core/angles.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/robust_loss.h"

namespace radarcal {
namespace {

// The sigmas every test sample is whitened with.
const NoiseSigmas& TestSigmas() {
  static const NoiseSigmas sigmas{0.8, DegToRad(1.2), DegToRad(0.5), false};
  return sigmas;
}

MeasurementSample Sample(double azimuth_deg, double elevation_deg = kNaN) {
  MeasurementSample s;
  s.antenna_enu_m = Eigen::Vector3d(100.0, -50.0, 2.0);
  s.stamp_s = 10.25;
  s.knot_a_time_s = 10.0;
  s.knot_interval_s = 1.0;
  s.range_m = 1000.0;
  s.azimuth_rad = DegToRad(azimuth_deg);
  s.elevation_rad = DegToRad(elevation_deg);
  s.sigma = &TestSigmas();
  return s;
}

TEST(NormalizeAngle, WrapsDoublesAndJets) {
  EXPECT_NEAR(NormalizeAngle(DegToRad(359.0)), DegToRad(-1.0), 1e-12);
  EXPECT_NEAR(NormalizeAngle(DegToRad(-181.0)), DegToRad(179.0), 1e-12);
  EXPECT_NEAR(NormalizeAngle(DegToRad(540.0)), -kPi, 1e-12);
  const ceres::Jet<double, 1> jet(DegToRad(725.0), 0);
  const ceres::Jet<double, 1> wrapped = NormalizeAngle(jet);
  EXPECT_NEAR(wrapped.a, DegToRad(5.0), 1e-12);
  EXPECT_DOUBLE_EQ(wrapped.v[0], 1.0);  // the derivative passes unchanged
}

// The drone due north of the antenna at 1000 m horizontal: azimuth 0.
TEST(RangeAzimuthError, ExactResidualsAcrossTheNorthSeam) {
  const double knot[2] = {100.0,
                          950.0};  // knot_a = knot_b: alpha does not matter
  const double height = 2.0 + 30.0, range_bias = 0.5, time_offset = 0.0;
  const double expected_range = std::sqrt(1000.0 * 1000.0 + 30.0 * 30.0) + 0.5;
  for (double measured_deg : {359.5, 0.5, 1.0}) {
    for (double bias_deg : {-0.25, 0.0, 0.25}) {
      MeasurementSample s = Sample(measured_deg);
      const double bias = DegToRad(bias_deg);
      double residual[2];
      RangeAzimuthError error(s);
      ASSERT_TRUE(error(knot, knot, &height, &bias, &range_bias, &time_offset,
                        residual));
      EXPECT_NEAR(residual[0], (expected_range - 1000.0) / 0.8, 1e-9);
      const double wrapped_deg =
          RadToDeg(WrapToPi(DegToRad(bias_deg - measured_deg)));
      EXPECT_NEAR(residual[1], wrapped_deg / 1.2, 1e-9)
          << measured_deg << " " << bias_deg;
    }
  }
}

// The residuals read the radar's sigmas at every evaluation: a sigma changed
// in place rewhitens them (the batch fit refines sigmas without a rebuild),
// for the autodiff and the hand-written functor alike.
TEST(RangeAzimuthError, SigmaChangedInPlaceRewhitens) {
  NoiseSigmas sigmas{2.0, DegToRad(1.0), DegToRad(1.0), false};
  MeasurementSample s = Sample(0.5);
  s.sigma = &sigmas;
  const double knot[2] = {100.0, 950.0};
  const double height = 32.0, bias = 0.0, zero = 0.0;
  const double* parameters[] = {knot, knot, &height, &bias, &zero, &zero};
  RangeAzimuthError error(s);
  RangeAzimuthAnalyticCost analytic(s);
  double before[2], after[2], analytic_after[2];
  ASSERT_TRUE(error(knot, knot, &height, &bias, &zero, &zero, before));
  sigmas.range_m = 0.5;
  sigmas.azimuth_rad = DegToRad(0.25);
  ASSERT_TRUE(error(knot, knot, &height, &bias, &zero, &zero, after));
  ASSERT_TRUE(analytic.Evaluate(parameters, analytic_after, nullptr));
  EXPECT_NEAR(after[0], 4.0 * before[0], 1e-12 * std::abs(after[0]));
  EXPECT_NEAR(after[1], 4.0 * before[1], 1e-12 * std::abs(after[1]));
  EXPECT_NEAR(analytic_after[0], after[0], 1e-9);
  EXPECT_NEAR(analytic_after[1], after[1], 1e-9);
}

// Due south: the model azimuth is +-180 deg; residuals must not jump by 360
// deg.
TEST(RangeAzimuthError, ExactResidualsAcrossTheSouthSeam) {
  const double knot[2] = {100.0, -1050.0};
  const double height = 2.0, zero = 0.0;
  for (double measured_deg : {179.0, 180.0, 181.0}) {
    double residual[2];
    RangeAzimuthError error(Sample(measured_deg));
    ASSERT_TRUE(error(knot, knot, &height, &zero, &zero, &zero, residual));
    EXPECT_NEAR(residual[1] * 1.2, 180.0 - measured_deg, 1e-9);
  }
}

TEST(RangeAzimuthError, InterpolatesBetweenKnotsAtTheTrueTime) {
  // Stamp 10.25 with a 0.25 s clock offset: true time 10.0, exactly at knot a.
  const double knot_a[2] = {100.0, 950.0}, knot_b[2] = {5000.0, 5000.0};
  const double height = 2.0, zero = 0.0, offset = 0.25;
  double residual[2];
  RangeAzimuthError error(Sample(0.0));
  ASSERT_TRUE(error(knot_a, knot_b, &height, &zero, &zero, &offset, residual));
  EXPECT_NEAR(residual[0], 0.0, 1e-9);
  EXPECT_NEAR(residual[1], 0.0, 1e-9);
}

// GradientChecker compares each cost's Jacobian with numeric differentiation.
void ExpectGradientsCorrect(ceres::CostFunction* cost,
                            std::vector<std::vector<double>> parameters) {
  std::vector<const double*> pointers;
  for (const auto& p : parameters) pointers.push_back(p.data());
  // The checker differentiates by Ridders extrapolation from a relative initial
  // step (default 1e-2 of the value); keep it small so no probe crosses the
  // +-180 wrap.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-5;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(cost, no_manifolds, numeric);
  ceres::GradientChecker::ProbeResults results;
  EXPECT_TRUE(checker.Probe(pointers.data(), 1e-7, &results))
      << results.error_log;
}

TEST(RangeAzimuthError, GradientCheckerAtSeamsAndGenericPoints) {
  for (double measured_deg : {0.2, 359.8, 179.9, 180.1, 37.0}) {
    for (const std::vector<double>& knot_a :
         {std::vector<double>{120.0, 940.0},
          std::vector<double>{110.0, -1040.0},
          std::vector<double>{-600.0, 300.0}}) {
      const std::vector<double> knot_b = {knot_a[0] + 7.0, knot_a[1] - 4.0};
      const std::vector<std::vector<double>> parameters = {
          knot_a, knot_b, {25.0}, {DegToRad(3.0)}, {1.5}, {0.1}};
      std::unique_ptr<ceres::CostFunction> autodiff(
          RangeAzimuthError::Create(Sample(measured_deg)));
      std::unique_ptr<ceres::CostFunction> analytic(
          new RangeAzimuthAnalyticCost(Sample(measured_deg)));
      ExpectGradientsCorrect(autodiff.get(), parameters);
      ExpectGradientsCorrect(analytic.get(), parameters);
    }
  }
}

TEST(RangeAzimuthAnalyticCost, MatchesAutodiffExactly) {
  const std::vector<std::vector<double>> parameters = {
      {-300.0, 700.0},   {-292.0, 705.0}, {40.0},
      {DegToRad(-12.0)}, {-2.0},          {0.3}};
  std::vector<const double*> pointers;
  for (const auto& p : parameters) pointers.push_back(p.data());
  std::unique_ptr<ceres::CostFunction> autodiff(
      RangeAzimuthError::Create(Sample(300.0)));
  const RangeAzimuthAnalyticCost analytic(Sample(300.0));
  const std::vector<int> sizes = {2, 2, 1, 1, 1, 1};
  std::vector<std::vector<double>> ja(6), jb(6);
  std::vector<double*> pa, pb;
  for (int i = 0; i < 6; ++i) {
    ja[i].resize(2 * sizes[i]);
    jb[i].resize(2 * sizes[i]);
    pa.push_back(ja[i].data());
    pb.push_back(jb[i].data());
  }
  double ra[2], rb[2];
  ASSERT_TRUE(autodiff->Evaluate(pointers.data(), ra, pa.data()));
  ASSERT_TRUE(analytic.Evaluate(pointers.data(), rb, pb.data()));
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(ra[k], rb[k], 1e-12);
  for (int i = 0; i < 6; ++i) {
    for (size_t k = 0; k < ja[i].size(); ++k) {
      EXPECT_NEAR(ja[i][k], jb[i][k], 1e-10 * (1.0 + std::abs(ja[i][k])))
          << i << "," << k;
    }
  }
}

TEST(RangeAzimuthElevationError, ResidualsAndGradients) {
  const std::vector<double> knot = {100.0, 950.0, 102.0};
  const double zero = 0.0;
  double residual[3];
  // 1000 m north, 100 m up: elevation atan(0.1).
  RangeAzimuthElevationError error(Sample(0.0, RadToDeg(std::atan(0.1))));
  ASSERT_TRUE(error(knot.data(), knot.data(), &zero, &zero, &zero, residual));
  EXPECT_NEAR(residual[0],
              (std::sqrt(1000.0 * 1000.0 + 100.0 * 100.0) - 1000.0) / 0.8,
              1e-9);
  EXPECT_NEAR(residual[1], 0.0, 1e-9);
  EXPECT_NEAR(residual[2], 0.0, 1e-9);
  RangeAzimuthElevationError no_elevation(Sample(0.0));
  ASSERT_TRUE(
      no_elevation(knot.data(), knot.data(), &zero, &zero, &zero, residual));
  EXPECT_DOUBLE_EQ(residual[2], 0.0);
  std::unique_ptr<ceres::CostFunction> cost(
      RangeAzimuthElevationError::Create(Sample(359.0, 4.0)));
  ExpectGradientsCorrect(cost.get(), {{90.0, 960.0, 60.0},
                                      {95.0, 965.0, 61.0},
                                      {DegToRad(2.0)},
                                      {0.5},
                                      {0.05}});
}

TEST(MotionPriorError, SecondDifferenceOverIntervalSquaredAndSigma) {
  const double a[2] = {0.0, 0.0}, b[2] = {10.0, 1.0}, c[2] = {22.0, 2.0};
  double residual[2];
  MotionPriorError<2> prior(2.0, 0.5);  // dt = 2 s, sigma = 0.5 m/s^2
  ASSERT_TRUE(prior(a, b, c, residual));
  EXPECT_NEAR(residual[0], (0.0 - 20.0 + 22.0) / (4.0 * 0.5), 1e-12);
  EXPECT_NEAR(residual[1], 0.0, 1e-12);
  std::unique_ptr<ceres::CostFunction> cost(
      MotionPriorError<3>::Create(1.0, 2.0));
  ExpectGradientsCorrect(cost.get(), {{1, 2, 3}, {4, 5, 7}, {9, 9, 9}});
  std::unique_ptr<ceres::CostFunction> scalar(
      ScalarPriorError::Create(1.0, 2.0));
  ExpectGradientsCorrect(scalar.get(), {{4.0}});
}

// --height_model=profile: the 3D knots' horizontal axes keep the motion prior,
// the up axis gets its own (same form, own sigma), each knot's height a prior.
TEST(HeightProfileTerms, ExactResidualsAndJacobians) {
  const double a[3] = {0.0, 0.0, 20.0}, b[3] = {10.0, 1.0, 21.5},
               c[3] = {22.0, 2.0, 25.0};
  double horizontal[2], vertical[1], height[1];
  ASSERT_TRUE((MotionPriorError<3, 0, 2>(2.0, 0.5))(a, b, c, horizontal));
  EXPECT_NEAR(horizontal[0], (0.0 - 20.0 + 22.0) / (4.0 * 0.5), 1e-12);
  EXPECT_NEAR(horizontal[1], 0.0, 1e-12);
  ASSERT_TRUE(VerticalMotionPriorError(2.0, 0.1)(a, b, c, vertical));
  EXPECT_NEAR(vertical[0], (20.0 - 43.0 + 25.0) / (4.0 * 0.1), 1e-12);
  ASSERT_TRUE(KnotHeightPriorError(22.0, 30.0)(c, height));
  EXPECT_NEAR(height[0], (25.0 - 22.0) / 30.0, 1e-12);
  const std::vector<std::vector<double>> knots = {
      {1, 2, 3}, {4, 5, 7}, {9, 9, 12}};
  std::unique_ptr<ceres::CostFunction> h_prior(
      MotionPriorError<3, 0, 2>::Create(1.0, 2.0));
  ExpectGradientsCorrect(h_prior.get(), knots);
  std::unique_ptr<ceres::CostFunction> v_prior(
      VerticalMotionPriorError::Create(1.0, 0.05));
  ExpectGradientsCorrect(v_prior.get(), knots);
  std::unique_ptr<ceres::CostFunction> knot_prior(
      KnotHeightPriorError::Create(22.0, 300.0));
  ExpectGradientsCorrect(knot_prior.get(), {{90.0, 960.0, 60.0}});
  // A 2D radar's row on profile knots: range and azimuth only, the height
  // entering the range through the interpolated knots' up coordinates, below
  // (15 m) and above (60 m) the antenna at 2 m.
  std::unique_ptr<ceres::CostFunction> row(
      RangeAzimuthElevationError::Create(Sample(3.0)));
  for (double up : {15.0, 60.0}) {
    ExpectGradientsCorrect(row.get(), {{90.0, 960.0, up},
                                       {95.0, 965.0, up + 3.0},
                                       {DegToRad(2.0)},
                                       {0.5},
                                       {0.05}});
    const double knot_a[3] = {100.0, 950.0, up}, bias = 0.0, range_bias = 0.0,
                 offset = 0.0;
    double residual[3];
    ASSERT_TRUE((RangeAzimuthElevationError(Sample(0.0)))(
        knot_a, knot_a, &bias, &range_bias, &offset, residual));
    const double slant = std::sqrt(1000.0 * 1000.0 + (up - 2.0) * (up - 2.0));
    EXPECT_NEAR(residual[0], (slant - 1000.0) / 0.8, 1e-9);
    EXPECT_NEAR(residual[1], 0.0, 1e-12);
    EXPECT_EQ(residual[2], 0.0);  // no elevation measured
  }
}

TEST(MeanClockOffsetError, MeanOverSigmaWithExactJacobian) {
  const MeanClockOffsetError error(3, 0.01);
  const double a = 0.3, b = -0.1, c = 0.4;
  const double* parameters[3] = {&a, &b, &c};
  double residual = 0.0;
  ASSERT_TRUE(error.Evaluate(parameters, &residual, nullptr));
  EXPECT_NEAR(residual, (0.3 - 0.1 + 0.4) / 3.0 / 0.01, 1e-12);
  ExpectGradientsCorrect(const_cast<MeanClockOffsetError*>(&error),
                         {{0.3}, {-0.1}, {0.4}});
}

TEST(RobustLoss, QuadLogIsQuadraticInsideAndLogarithmicBeyond) {
  const QuadLogLoss loss(3.0);
  double rho[3];
  loss.Evaluate(4.0, rho);
  EXPECT_DOUBLE_EQ(rho[0], 4.0);
  EXPECT_DOUBLE_EQ(rho[1], 1.0);
  EXPECT_DOUBLE_EQ(rho[2], 0.0);
  loss.Evaluate(9.0 * std::exp(1.0), rho);
  EXPECT_NEAR(rho[0], 18.0, 1e-12);
  EXPECT_NEAR(rho[1], 1.0 / std::exp(1.0), 1e-12);
  // Continuous value and slope at the scale.
  double below[3], above[3];
  loss.Evaluate(9.0 - 1e-9, below);
  loss.Evaluate(9.0 + 1e-9, above);
  EXPECT_NEAR(below[0], above[0], 1e-8);
  EXPECT_NEAR(below[1], above[1], 1e-8);
}

TEST(RobustLoss, ParseAndMake) {
  LossKind kind;
  for (const char* name : {"none", "huber", "cauchy", "quad_log"}) {
    ASSERT_TRUE(ParseLossKind(name, &kind)) << name;
    EXPECT_STREQ(LossKindName(kind), name);
    EXPECT_EQ(MakeLoss(kind, 3.0) == nullptr, kind == LossKind::kNone);
  }
  EXPECT_FALSE(ParseLossKind("tukey", &kind));
}

}  // namespace
}  // namespace radarcal
