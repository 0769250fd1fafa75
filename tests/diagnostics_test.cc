// Residual diagnostics: the p-value functions against known values, the band
// solver against dense algebra, and each test detecting its injected effect on
// a simulated flight (and naming the right radar) while staying quiet on
// clean flights, each with a fixed seed.
#include "radarcal/estimators/diagnostics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <string>

#include "radarcal/core/angles.h"
#include "radarcal/core/distributions.h"
#include "radarcal/estimators/band_matrix.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/io/calibration_io.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;

// ---- p-value functions ---------------------------------------------------

TEST(Distributions, ChiSquareMatchesKnownQuantiles) {
  EXPECT_NEAR(ChiSquareSurvival(3.841458820694124, 1), 0.05, 1e-13);
  EXPECT_NEAR(ChiSquareSurvival(9.210340371976182, 2), 0.01, 1e-14);
  EXPECT_NEAR(ChiSquareSurvival(16.26623619623813, 3), 0.001, 1e-14);
  EXPECT_NEAR(ChiSquareSurvival(22.45774448, 6), 0.001, 1e-10);
  // Far tail: 2 P(Z > 10) for one degree of freedom.
  EXPECT_NEAR(ChiSquareSurvival(100.0, 1) / 1.523970604832e-23, 1.0, 1e-9);
  EXPECT_EQ(ChiSquareSurvival(0.0, 4), 1.0);
  EXPECT_TRUE(std::isnan(ChiSquareSurvival(1.0, 0.0)));
}

TEST(Distributions, FAndStudentTMatchKnownQuantiles) {
  EXPECT_NEAR(FSurvival(4.964602743730711, 1, 10), 0.05, 1e-12);
  EXPECT_NEAR(StudentTTwoSided(2.228138851986274, 10), 0.05, 1e-12);
  EXPECT_NEAR(StudentTTwoSided(12.70620473617471, 1), 0.05, 1e-12);
  // F(1, v) is t(v) squared; F(k, inf) is chi-square(k) / k.
  for (double t : {0.3, 1.7, 4.2}) {
    EXPECT_NEAR(FSurvival(t * t, 1, 37), StudentTTwoSided(t, 37), 1e-13);
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NEAR(FSurvival(2.5, 3, inf), ChiSquareSurvival(7.5, 3), 1e-15);
  EXPECT_NEAR(FSurvival(2.5, 3, 1e6), ChiSquareSurvival(7.5, 3), 1e-5);
}

TEST(Distributions, IncompleteGammaAndBetaIdentities) {
  EXPECT_NEAR(RegularizedBeta(0.5, 2, 3), 0.6875, 1e-15);  // 11/16
  for (double x : {0.01, 0.3, 0.97}) {
    EXPECT_NEAR(RegularizedBeta(x, 1, 1), x, 1e-15);
    EXPECT_NEAR(RegularizedBeta(x, 2.5, 4) + RegularizedBeta(1 - x, 4, 2.5),
                1.0, 1e-14);
    EXPECT_NEAR(RegularizedGammaP(1.0, x), 1.0 - std::exp(-x), 1e-15);
  }
  for (double x : {0.5, 7.0, 40.0}) {
    EXPECT_NEAR(RegularizedGammaP(3.5, x) + RegularizedGammaQ(3.5, x), 1.0,
                1e-14);
  }
  EXPECT_NEAR(NormalSurvival(1.959963984540054), 0.025, 1e-15);
  EXPECT_TRUE(std::isnan(RegularizedBeta(1.5, 1, 1)));
  EXPECT_TRUE(std::isnan(RegularizedGammaP(-1.0, 1.0)));
}

// ---- band matrix -----------------------------------------------------------

TEST(BandMatrix, MatchesDenseCholesky) {
  const int n = 40, w = 4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  BandMatrix band(n, w);
  for (int j = 0; j < n; ++j) {
    for (int i = j; i <= std::min(n - 1, j + w); ++i) {
      const double v = i == j ? 6.0 + u(rng) : u(rng);
      dense(i, j) = dense(j, i) = v;
      band.at(i, j) = v;
    }
  }
  BandMatrix::Columns x = BandMatrix::Columns::Random(n, 3);
  EXPECT_LT((band.Multiply(x) - dense * x).norm(), 1e-12);
  ASSERT_TRUE(band.Factor());
  BandMatrix::Columns b = x;
  band.Solve(&b);
  EXPECT_LT((dense * b - x).norm(), 1e-12);
  const Eigen::MatrixXd inverse = dense.inverse();
  const BandMatrix selected = band.InverseBand();
  for (int j = 0; j < n; ++j) {
    for (int i = j; i <= std::min(n - 1, j + w); ++i)
      EXPECT_NEAR(selected.at(i, j), inverse(i, j), 1e-12);
  }
}

// ---- end to end
// --------------------------------------------------------------

Calibration Calibrate(
    const Problem& problem, std::uint64_t seed,
    const BatchOptions& options = testing::ConstantModelOptions(),
    bool write_sigmas = false) {
  SimulatedFlight flight;
  std::string error;
  SimulateOptions simulate;
  simulate.write_sigmas = write_sigmas;
  EXPECT_TRUE(Simulate(problem, seed, simulate, &flight, &error)) << error;
  Calibration c = CalibrateBatch(flight.log, options).calibration;
  EXPECT_TRUE(c.IsUsable()) << c.message;
  return c;
}

// "R1 range_offset" for every failed test (the flight's height change once).
std::set<std::string> Failed(const Calibration& c) {
  std::set<std::string> failed;
  for (const RadarCalibration& r : c.radars) {
    for (const DiagnosticTest& t : r.diagnostics.tests) {
      if (!t.failed) continue;
      failed.insert(t.name == kTestHeightChange ? t.name : r.id + " " + t.name);
    }
  }
  return failed;
}

const DiagnosticTest& TestOf(const Calibration& c, int radar,
                             const std::string& name) {
  const DiagnosticTest* t = c.radars[radar].diagnostics.Find(name);
  EXPECT_NE(t, nullptr) << name;
  static const DiagnosticTest none;
  return t != nullptr ? *t : none;
}

bool AnyWarningHas(const Calibration& c, const std::string& text) {
  for (const std::string& w : c.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(Diagnostics, CleanFlightsStayQuiet) {
  for (const char* name : {"paper_4radar", "paper_3radar"}) {
    for (std::uint64_t seed : {1, 2}) {
      const Calibration c = Calibrate(LoadProblem(name), seed);
      EXPECT_TRUE(Failed(c).empty()) << name << " seed " << seed;
      for (const RadarCalibration& r : c.radars) {
        EXPECT_TRUE(r.diagnostics.computed);
        EXPECT_GT(r.diagnostics.residuals, 300);
        for (const DiagnosticTest& t : r.diagnostics.tests) {
          if (!t.tested) continue;
          EXPECT_GE(t.p_value, 0.0);
          EXPECT_LE(t.p_value, 1.0);
          EXPECT_GT(t.effect_sigma, 0.0) << t.name;
        }
      }
      EXPECT_FALSE(AnyWarningHas(c, "not modelled")) << name;
      EXPECT_FALSE(AnyWarningHas(c, "--estimate")) << name;
    }
  }
}

TEST(Diagnostics, SigmaTestsNeedStatedSigmas) {
  const Problem problem = LoadProblem("paper_4radar");
  const Calibration estimated = Calibrate(problem, 3);
  const DiagnosticTest& range = TestOf(estimated, 0, kTestRangeSigma);
  EXPECT_FALSE(range.tested);
  EXPECT_NE(range.note.find("not testable"), std::string::npos);
  // The true sigmas stated: tested, close to 1, quiet.
  const Calibration stated =
      Calibrate(problem, 3, testing::ConstantModelOptions(), true);
  for (int r = 0; r < 4; ++r) {
    for (const char* name : {kTestRangeSigma, kTestAzimuthSigma}) {
      const DiagnosticTest& t = TestOf(stated, r, name);
      EXPECT_TRUE(t.tested) << name;
      EXPECT_FALSE(t.failed) << name;
      EXPECT_NEAR(t.effect, 1.0, 4.0 * t.effect_sigma) << name;
    }
  }
}

TEST(Diagnostics, FindsAStatedSigmaThatIsTooSmall) {
  const Calibration c = Calibrate(LoadProblem("stress_sigma_misfit"), 1);
  for (int r = 0; r < 4; ++r) {
    for (const char* name : {kTestRangeSigma, kTestAzimuthSigma}) {
      const DiagnosticTest& t = TestOf(c, r, name);
      EXPECT_TRUE(t.failed) << name;
      // The true noise is 1 / 0.77 = 1.30 times the stated sigma.
      EXPECT_NEAR(t.effect, 1.0 / 0.77, 4.0 * t.effect_sigma) << name;
    }
  }
  EXPECT_TRUE(AnyWarningHas(c, "sigma in network.json is too small"));
}

TEST(Diagnostics, NamesTheRadarWithARangeBias) {
  Problem problem = LoadProblem("paper_4radar");
  problem.radars[1].sensor.range_bias_m = Distribution::Fixed(1.5);
  const Calibration c = Calibrate(problem, 4);
  EXPECT_EQ(Failed(c), std::set<std::string>{"R2 range_offset"});
  const DiagnosticTest& t = TestOf(c, 1, kTestRangeOffset);
  EXPECT_NEAR(t.effect, 1.5, 4.0 * t.effect_sigma);
  EXPECT_TRUE(AnyWarningHas(c, "radar R2: range residuals are offset"));
  EXPECT_TRUE(AnyWarningHas(c, "--estimate_range_bias"));
  // Estimated, the range bias is no longer a test.
  BatchOptions options = testing::ConstantModelOptions();
  options.model.estimate_range_bias = true;
  const Calibration fixed = Calibrate(problem, 4, options);
  EXPECT_FALSE(TestOf(fixed, 1, kTestRangeOffset).tested);
  EXPECT_TRUE(Failed(fixed).empty());
}

TEST(Diagnostics, NamesAClockOffset) {
  Problem problem = LoadProblem("paper_4radar");
  problem.radars[0].sensor.time_offset_s = Distribution::Fixed(0.3);
  const Calibration c = Calibrate(problem, 5);
  EXPECT_EQ(Failed(c), std::set<std::string>{"R1 clock_offset"});
  const DiagnosticTest& t = TestOf(c, 0, kTestClockOffset);
  // Stamped 0.3 s late, seen against the others' clocks.
  EXPECT_NEAR(t.effect, 0.3, 4.0 * t.effect_sigma);
  EXPECT_TRUE(AnyWarningHas(c, "--estimate_time_offset"));
}

TEST(Diagnostics, TellsAClimbFromARangeBias) {
  // The drone climbs 20 -> 120 -> 20 m; the range-bias advice made this
  // flight's error 3-4 times worse.
  const Calibration c = Calibrate(LoadProblem("stress_climb"), 6);
  EXPECT_EQ(Failed(c), std::set<std::string>{kTestHeightChange});
  EXPECT_TRUE(AnyWarningHas(c, "height changes during the flight"));
  EXPECT_FALSE(AnyWarningHas(c, "add --estimate_range_bias"));
}

TEST(Diagnostics, FindsAWrongGivenHeight) {
  BatchOptions options = testing::ConstantModelOptions();
  options.model.target_height_m = 60.0;  // the drone flies at 20 m
  const Calibration c = Calibrate(LoadProblem("paper_4radar"), 7, options);
  EXPECT_EQ(Failed(c), std::set<std::string>{kTestHeightChange});
  EXPECT_TRUE(AnyWarningHas(c, "is not --target_height_m=60"));
}

TEST(Diagnostics, NamesARangeSlope) {
  Problem problem = LoadProblem("paper_4radar");
  problem.radars[2].sensor.azimuth_range_slope_deg_per_km =
      Distribution::Fixed(0.8);  // ~10 sigma on this route
  const Calibration c = Calibrate(problem, 8);
  EXPECT_EQ(Failed(c), std::set<std::string>{"R3 azimuth_range_slope"});
  const DiagnosticTest& t = TestOf(c, 2, kTestAzimuthRangeSlope);
  EXPECT_NEAR(t.effect, 0.8, 4.0 * t.effect_sigma);
  EXPECT_TRUE(AnyWarningHas(c, "radar R3: azimuth error changes with range"));
}

TEST(Diagnostics, NamesASecondBearingHarmonic) {
  // A first harmonic hides in the bias on this route's 60-degree arcs; the
  // second curves enough within them to be seen.
  Problem problem = LoadProblem("paper_4radar");
  problem.radars[3].sensor.azimuth_harmonic2_cos_deg = Distribution::Fixed(1.5);
  const Calibration c = Calibrate(problem, 9);
  EXPECT_EQ(Failed(c), std::set<std::string>{"R4 azimuth_bearing_harmonic2"});
  EXPECT_TRUE(AnyWarningHas(c, "fly a route that circles the radar"));
}

// The simulator has no drifting compass or range scale error: they are put
// into a simulated log.
Calibration CalibrateEdited(std::uint64_t seed,
                            const std::function<void(Measurement*)>& edit) {
  SimulatedFlight flight =
      testing::SimulateOrFail(LoadProblem("paper_4radar"), seed);
  for (Measurement& m : flight.log.measurements) edit(&m);
  return CalibrateBatch(flight.log, testing::ConstantModelOptions())
      .calibration;
}

TEST(Diagnostics, NamesAnAzimuthDrift) {
  // R2's azimuth drifts by 0.1 deg per minute (~8 sigma).
  const Calibration c = CalibrateEdited(11, [](Measurement* m) {
    if (m->radar == 1) m->azimuth_rad += DegToRad(0.1) * m->time_s / 60.0;
  });
  EXPECT_EQ(Failed(c), std::set<std::string>{"R2 azimuth_time_drift"});
  const DiagnosticTest& t = TestOf(c, 1, kTestAzimuthDrift);
  EXPECT_NEAR(t.effect, 0.1, 4.0 * t.effect_sigma);
}

TEST(Diagnostics, NamesARangeScaleError) {
  // R1 measures ranges 0.3 m per km long (~8 sigma).
  const Calibration c = CalibrateEdited(12, [](Measurement* m) {
    if (m->radar == 0) m->range_m *= 1.0003;
  });
  EXPECT_EQ(Failed(c), std::set<std::string>{"R1 range_scale"});
  const DiagnosticTest& t = TestOf(c, 0, kTestRangeScale);
  EXPECT_NEAR(t.effect, 0.3, 4.0 * t.effect_sigma);
}

TEST(Diagnostics, FindsATiltedAntennaOf3dRadars) {
  const Calibration c = Calibrate(LoadProblem("stress_tilt"), 10);
  EXPECT_EQ(Failed(c), std::set<std::string>{"R3 elevation_bearing_harmonic1"});
  const DiagnosticTest& t = TestOf(c, 2, kTestElevationHarmonic1);
  EXPECT_NEAR(t.effect, 1.0, 0.25);  // the lean, degrees
  // 2D-only tests do not apply to 3D knots.
  EXPECT_FALSE(TestOf(c, 0, kTestHeightChange).tested);
}

TEST(Diagnostics, CalibrationJsonHoldsEveryTest) {
  const Calibration c = Calibrate(LoadProblem("stress_range_bias"), 5);
  const nlohmann::json j =
      nlohmann::json::parse(CalibrationsToJson(Network(), {c}));
  const nlohmann::json& d = j["results"][0]["radars"][0]["diagnostics"];
  EXPECT_EQ(d["tests"].size(), 13u);
  const nlohmann::json& offset = d["tests"]["range_offset"];
  EXPECT_GE(offset["p_value"].get<double>(), 0.0);
  EXPECT_LE(offset["p_value"].get<double>(), 1.0);
  EXPECT_TRUE(offset["failed"].is_boolean());
  EXPECT_EQ(offset["unit"], "m");
  EXPECT_EQ(offset["dof"].size(), 2u);
  EXPECT_TRUE(d["tests"]["clock_offset"]["p_value"].is_number());
  EXPECT_FALSE(d["tests"]["azimuth_elevation"]["tested"].get<bool>());
  EXPECT_TRUE(d["autocorrelation"]["range"].is_number());
}

}  // namespace
}  // namespace radarcal
