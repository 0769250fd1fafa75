// The banded solver against ceres::Solve: on small problems built here (a
// knot chain with a border, losses, an active bound), and on one simulated
// flight of every bundled problem, calibrated by both.
#include "radarcal/estimators/banded_solver.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "test_util.h"

namespace radarcal {
namespace {

// A range from a fixed station to a 2D knot, plus a shared range offset (the
// border): r = (|knot - station| + offset - measured) / sigma.
struct RangeResidual {
  RangeResidual(double east, double north, double measured)
      : east(east), north(north), measured(measured) {}
  template <typename T>
  bool operator()(const T* knot, const T* offset, T* residual) const {
    const T de = knot[0] - east, dn = knot[1] - north;
    residual[0] = (ceres::sqrt(de * de + dn * dn) + offset[0] - measured);
    return true;
  }
  double east, north, measured;
};

// Second difference of three consecutive knots, over sigma.
struct SmoothResidual {
  template <typename T>
  bool operator()(const T* a, const T* b, const T* c, T* residual) const {
    for (int i = 0; i < 2; ++i) residual[i] = (a[i] - 2.0 * b[i] + c[i]) / 5.0;
    return true;
  }
};

// A scalar prior x ~ N(mean, sigma^2).
struct PriorResidual {
  explicit PriorResidual(double mean) : mean(mean) {}
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    residual[0] = (x[0] - mean) / 0.5;
    return true;
  }
  double mean;
};

// A drone on a circle seen in range by three stations, each with its own
// offset; a few gross outliers. The knots are one contiguous array, so in
// time order in memory.
struct ToyProblem {
  static constexpr int kKnots = 40;
  std::vector<double> knots = std::vector<double>(2 * kKnots);
  double offsets[3] = {0.0, 0.0, 0.0};
  double height = 0.0;  // a border unknown with a bound
  ceres::Problem problem;
  std::vector<std::unique_ptr<ceres::LossFunction>> losses;

  explicit ToyProblem(ceres::LossFunction* loss, bool bounded = true)
      : problem(Options()) {
    const double height_mean = -3.0;
    const double stations[3][2] = {{-500, 0}, {400, 300}, {0, -600}};
    const double true_offsets[3] = {3.0, -2.0, 1.0};
    std::mt19937 random(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    for (int k = 0; k < kKnots; ++k) {
      const double angle = 0.05 * k;
      const double east = 200 * std::cos(angle), north = 200 * std::sin(angle);
      knots[2 * k] = east + 30.0;  // a poor start
      knots[2 * k + 1] = north - 20.0;
      for (int s = 0; s < 3; ++s) {
        double range =
            std::hypot(east - stations[s][0], north - stations[s][1]) +
            true_offsets[s] + noise(random);
        if (k % 13 == 5 && s == 1) range += 80.0;  // an outlier
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<RangeResidual, 1, 2, 1>(
                new RangeResidual(stations[s][0], stations[s][1], range)),
            loss, &knots[2 * k], &offsets[s]);
      }
      if (k >= 2) {
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<SmoothResidual, 2, 2, 2, 2>(
                new SmoothResidual),
            nullptr, &knots[2 * k - 4], &knots[2 * k - 2], &knots[2 * k]);
      }
    }
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
            new PriorResidual(0.0)),
        nullptr, &offsets[0]);
    // The height's prior pulls below its bound of 0: the bound holds it.
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
            new PriorResidual(height_mean)),
        nullptr, &height);
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorResidual, 1, 1>(
            new PriorResidual(0.0)),
        nullptr, &offsets[2]);
    if (bounded) problem.SetParameterLowerBound(&height, 0, 0.0);
    height = 1.0;
  }

  static ceres::Problem::Options Options() {
    ceres::Problem::Options o;
    o.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return o;
  }
  bool IsKnot(const double* b) const {
    return b >= knots.data() && b < knots.data() + knots.size();
  }
  std::vector<double> Values() const {
    std::vector<double> v = knots;
    v.insert(v.end(), offsets, offsets + 3);
    v.push_back(height);
    return v;
  }
};

ceres::Solver::Options SolverOptions() {
  ceres::Solver::Options o = BatchOptions().solver;
  o.max_num_iterations = 200;
  return o;
}

// Solves two copies of the toy problem, one by each solver, and compares.
void ExpectSameAsCeres(ceres::LossFunction* loss,
                       const ceres::Solver::Options& options,
                       int* iterations = nullptr, bool bounded = true) {
  ToyProblem by_ceres(loss, bounded), banded(loss, bounded);
  ceres::Solver::Summary ceres_summary, banded_summary;
  ceres::Solve(options, &by_ceres.problem, &ceres_summary);
  std::string why;
  ASSERT_TRUE(SolveBanded(
      options, [&](const double* b) { return banded.IsKnot(b); },
      &banded.problem, &banded_summary, &why))
      << why;
  EXPECT_EQ(ceres_summary.termination_type, banded_summary.termination_type)
      << ceres_summary.message << " / " << banded_summary.message;
  EXPECT_EQ(ceres_summary.iterations.size(), banded_summary.iterations.size());
  EXPECT_EQ(ceres_summary.num_successful_steps,
            banded_summary.num_successful_steps);
  EXPECT_NEAR(ceres_summary.initial_cost, banded_summary.initial_cost,
              1e-12 * ceres_summary.initial_cost);
  for (size_t i = 0; i < std::min(ceres_summary.iterations.size(),
                                  banded_summary.iterations.size());
       ++i) {
    const ceres::IterationSummary& a = ceres_summary.iterations[i];
    const ceres::IterationSummary& b = banded_summary.iterations[i];
    EXPECT_EQ(a.step_is_successful, b.step_is_successful) << "iteration " << i;
    EXPECT_NEAR(a.cost, b.cost, 1e-9 * a.cost) << "iteration " << i;
    EXPECT_NEAR(a.trust_region_radius, b.trust_region_radius,
                1e-6 * a.trust_region_radius)
        << "iteration " << i;
  }
  const std::vector<double> a = by_ceres.Values(), b = banded.Values();
  for (size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << i;
  if (bounded) EXPECT_EQ(banded.height, 0.0);  // the bound holds
  if (iterations != nullptr)
    *iterations = static_cast<int>(banded_summary.iterations.size());
}

TEST(BandedSolver, SameStepsAsCeresWithoutLoss) {
  int iterations = 0;
  ExpectSameAsCeres(nullptr, SolverOptions(), &iterations);
  EXPECT_GT(iterations, 2);
}

TEST(BandedSolver, SameStepsAsCeresWithRedescendingLoss) {
  ceres::CauchyLoss cauchy(2.0);
  ExpectSameAsCeres(&cauchy, SolverOptions());
}

TEST(BandedSolver, SameStepsAsCeresWithHuberLoss) {
  ceres::HuberLoss huber(1.5);
  ExpectSameAsCeres(&huber, SolverOptions());
}

// Where rho'' > 0 (the tolerant loss) Ceres keeps the second-order term of
// its correction; where rho'' <= 0 (soft L1, a scaled square) it drops it.
TEST(BandedSolver, SameStepsAsCeresWithEveryCurvature) {
  ceres::TolerantLoss tolerant(4.0, 1.0);
  ExpectSameAsCeres(&tolerant, SolverOptions());
  ceres::SoftLOneLoss soft(1.0);
  ExpectSameAsCeres(&soft, SolverOptions());
  ceres::ScaledLoss scaled(nullptr, 2.0, ceres::DO_NOT_TAKE_OWNERSHIP);
  ExpectSameAsCeres(&scaled, SolverOptions());
}

TEST(BandedSolver, SameStoppingRules) {
  ceres::Solver::Options o = SolverOptions();
  o.max_num_iterations = 2;  // the iteration cap
  ExpectSameAsCeres(nullptr, o);
  o = SolverOptions();
  o.function_tolerance = 1e-3;
  ExpectSameAsCeres(nullptr, o);
  o = SolverOptions();
  o.parameter_tolerance = 1e-3;
  ExpectSameAsCeres(nullptr, o);
  o = SolverOptions();
  o.initial_trust_region_radius = 1e-3;  // steps rejected at first
  ExpectSameAsCeres(nullptr, o);
  // Without bounds Ceres knows |x| only after the first step, so a loose
  // parameter tolerance cannot stop the first one.
  o = SolverOptions();
  o.parameter_tolerance = 0.5;
  ExpectSameAsCeres(nullptr, o, nullptr, /*bounded=*/false);
  o.parameter_tolerance = 1e-3;
  ExpectSameAsCeres(nullptr, o, nullptr, /*bounded=*/false);
}

// Stops the solve after a given iteration, as the batch's own callback does.
class StopAt : public ceres::IterationCallback {
 public:
  explicit StopAt(int iteration) : iteration_(iteration) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& s) override {
    return s.iteration >= iteration_ ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                     : ceres::SOLVER_CONTINUE;
  }

 private:
  int iteration_;
};

TEST(BandedSolver, RunsTheCallbacks) {
  StopAt stop(3);
  ceres::Solver::Options o = SolverOptions();
  o.callbacks.push_back(&stop);
  o.update_state_every_iteration = true;
  ExpectSameAsCeres(nullptr, o);
}

TEST(BandedSolver, RefusesWhatItDoesNotImplement) {
  const auto refuses = [](const ceres::Solver::Options& o,
                          const std::string& reason) {
    ToyProblem toy(nullptr);
    const std::vector<double> before = toy.Values();
    ceres::Solver::Summary summary;
    std::string why;
    EXPECT_FALSE(SolveBanded(
        o, [&](const double* b) { return toy.IsKnot(b); }, &toy.problem,
        &summary, &why));
    EXPECT_NE(why.find(reason), std::string::npos) << why;
    EXPECT_EQ(toy.Values(), before);  // untouched
  };
  ceres::Solver::Options o = SolverOptions();
  o.jacobi_scaling = true;
  refuses(o, "Jacobi scaling");
  o = SolverOptions();
  o.trust_region_strategy_type = ceres::DOGLEG;
  refuses(o, "Levenberg-Marquardt only");
  o = SolverOptions();
  o.max_num_line_search_step_size_iterations = 20;  // with the height bound
  refuses(o, "line search");
}

TEST(BandedSolver, RefusesAWideCouplingAndAManifold) {
  ToyProblem toy(nullptr);
  std::string why;
  ceres::Solver::Summary summary;
  // A residual tying the first knot to the last is not banded.
  toy.problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<SmoothResidual, 2, 2, 2, 2>(
          new SmoothResidual),
      nullptr, &toy.knots[0], &toy.knots[2],
      &toy.knots[2 * ToyProblem::kKnots - 2]);
  EXPECT_FALSE(SolveBanded(
      SolverOptions(), [&](const double* b) { return toy.IsKnot(b); },
      &toy.problem, &summary, &why));
  EXPECT_NE(why.find("columns apart"), std::string::npos) << why;

  ToyProblem with_manifold(nullptr);
  with_manifold.problem.SetManifold(with_manifold.offsets,
                                    new ceres::EuclideanManifold<1>);
  EXPECT_FALSE(SolveBanded(
      SolverOptions(), [&](const double* b) { return with_manifold.IsKnot(b); },
      &with_manifold.problem, &summary, &why));
  EXPECT_NE(why.find("manifold"), std::string::npos) << why;
}

// Where the banded solver refuses the options, the batch solves with Ceres,
// says so, and gives Ceres's result.
TEST(BandedSolver, BatchFallsBackToCeresWhenRefused) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 2);
  BatchOptions options;
  options.solver.jacobi_scaling = true;  // not implemented by SolveBanded
  const BatchResult by_ceres = CalibrateBatch(flight.log, options);
  options.solver_kind = SolverKind::kBanded;
  const BatchResult banded = CalibrateBatch(flight.log, options);
  EXPECT_EQ(banded.solver_used, SolverKind::kCeres);
  EXPECT_NE(banded.banded_refusal.find("Jacobi scaling"), std::string::npos)
      << banded.banded_refusal;
  ASSERT_EQ(by_ceres.calibration.radars.size(),
            banded.calibration.radars.size());
  for (size_t r = 0; r < by_ceres.calibration.radars.size(); ++r) {
    EXPECT_EQ(by_ceres.calibration.radars[r].azimuth_correction_rad,
              banded.calibration.radars[r].azimuth_correction_rad);
  }
}

// Every bundled problem: one simulated flight, calibrated with the default
// options by each solver. The corrections must agree to 1e-9 deg, the sigmas
// to 1e-9 relative, and the chosen models, outliers and iteration counts
// exactly.
std::vector<std::string> BundledProblems() {
  std::vector<std::string> names;
  for (const auto& entry :
       std::filesystem::directory_iterator(testing::kSourceDir + "/problems")) {
    if (entry.path().extension() == ".json")
      names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void ExpectNearRelative(double a, double b, double relative,
                        const std::string& what) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_NEAR(a, b, relative * std::max(std::abs(a), std::abs(b))) << what;
}

void ExpectNearOrNaN(double a, double b, double tolerance,
                     const std::string& what) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_NEAR(a, b, tolerance) << what;
}

// `loose` widens the sigma and nuisance tolerances for a flight whose fit is
// poorly conditioned (see below).
void ExpectSameRadar(const RadarCalibration& a, const RadarCalibration& b,
                     double loose) {
  const double angle = DegToRad(1e-9);
  ExpectNearOrNaN(a.azimuth_correction_rad, b.azimuth_correction_rad, angle,
                  a.id + " correction");
  ExpectNearRelative(a.azimuth_correction_sigma_rad,
                     b.azimuth_correction_sigma_rad, 1e-9 * loose,
                     a.id + " sigma");
  ExpectNearRelative(a.azimuth_correction_model_sigma_rad,
                     b.azimuth_correction_model_sigma_rad, 1e-9 * loose,
                     a.id + " model sigma");
  ExpectNearOrNaN(a.range_bias_m, b.range_bias_m, 1e-9 * loose,
                  a.id + " range bias");
  ExpectNearOrNaN(a.time_offset_s, b.time_offset_s, 1e-9 * loose,
                  a.id + " clock offset");
  ExpectNearRelative(a.range_bias_sigma_m, b.range_bias_sigma_m, 1e-9 * loose,
                     a.id + " range bias sigma");
  ExpectNearRelative(a.time_offset_sigma_s, b.time_offset_sigma_s, 1e-9 * loose,
                     a.id + " clock offset sigma");
  for (int t = 0; t < kNumAzimuthTerms; ++t) {
    ExpectNearOrNaN(a.azimuth_terms[t], b.azimuth_terms[t], angle,
                    a.id + " term " + std::to_string(t));
    ExpectNearRelative(a.azimuth_term_sigmas[t], b.azimuth_term_sigmas[t], 1e-9,
                       a.id + " term sigma " + std::to_string(t));
  }
  EXPECT_EQ(a.outliers, b.outliers) << a.id;
  EXPECT_EQ(a.detections_used, b.detections_used) << a.id;
}

class BandedOnBundledProblem : public ::testing::TestWithParam<std::string> {};

TEST_P(BandedOnBundledProblem, AgreesWithCeres) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem(GetParam()), 1);
  BatchOptions options;
  options.solver_kind = SolverKind::kCeres;
  const BatchResult by_ceres = CalibrateBatch(flight.log, options);
  options.solver_kind = SolverKind::kBanded;
  const BatchResult banded = CalibrateBatch(flight.log, options);
  EXPECT_EQ(banded.banded_refusal, "");
  const Calibration &a = by_ceres.calibration, &b = banded.calibration;
  ASSERT_EQ(a.status, b.status) << a.message << " / " << b.message;
  if (a.status == CalibrationStatus::kConverged)
    EXPECT_EQ(banded.solver_used, SolverKind::kBanded);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.termination, b.termination);
  EXPECT_EQ(a.azimuth_model, b.azimuth_model);
  EXPECT_EQ(a.height_model, b.height_model);
  EXPECT_EQ(a.nuisance_model, b.nuisance_model);
  EXPECT_EQ(a.warnings, b.warnings);
  ASSERT_EQ(a.radars.size(), b.radars.size());
  // scene_flock is a raw log of a drone among birds, calibrated without the
  // association its scene is for: most detections are clutter, and a clock
  // offset is fitted on every radar. Its solves stop by the reported
  // unknowns' tolerance (1e-4 s on a clock offset) on a slowly converging
  // path, and rounding moves where: measured 2.4e-8 relative on a clock offset
  // and 6e-9 on a sigma (the corrections still agree to 1e-9 deg).
  const double loose = GetParam() == "scene_flock" ? 100.0 : 1.0;
  for (size_t r = 0; r < a.radars.size(); ++r)
    ExpectSameRadar(a.radars[r], b.radars[r], loose);
}

INSTANTIATE_TEST_SUITE_P(Problems, BandedOnBundledProblem,
                         ::testing::ValuesIn(BundledProblems()),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           return i.param;
                         });

}  // namespace
}  // namespace radarcal
