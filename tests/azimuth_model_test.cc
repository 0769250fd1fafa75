// The azimuth error terms beyond the constant bias (--azimuth_model): the
// model and its inverse, the residual's Jacobian, exact recovery of every
// term on noise-free flights (2D and 3D radars), the constant model left as it
// was, and the correction `apply` writes.
#include "radarcal/core/azimuth_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/azimuth_model_choice.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/cost_functions.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/measurements_io.h"
#include "test_util.h"

namespace radarcal {
namespace {

AzimuthTerms SomeTerms() {
  AzimuthTerms terms = NoAzimuthTerms();
  terms[kHarmonic1Cos] = DegToRad(0.4);
  terms[kHarmonic1Sin] = DegToRad(-0.3);
  terms[kHarmonic2Cos] = DegToRad(0.2);
  terms[kHarmonic2Sin] = DegToRad(0.15);
  terms[kRangeSlope] = DegToRad(0.25) / 1000.0;
  return terms;
}

TEST(AzimuthModel, TrueBearingInvertsTheModel) {
  const AzimuthTerms terms = SomeTerms();
  for (double bearing_deg = -179.0; bearing_deg < 180.0; bearing_deg += 7.3) {
    const double bearing = DegToRad(bearing_deg), bias = DegToRad(-12.0);
    const double measured =
        bearing + bias + AzimuthDistortion(terms, bearing, 1800.0);
    EXPECT_NEAR(WrapToPi(TrueBearing(measured, bias, terms, 1800.0) - bearing),
                0.0, 1e-13)
        << bearing_deg;
  }
  // No terms: the constant correction alone.
  EXPECT_NEAR(TrueBearing(0.5, 0.1, NoAzimuthTerms(), 100.0), 0.4, 1e-15);
}

// The autodiff Jacobian of the residual with terms against central
// differences, at a point where every term is non-zero (2D and 3D knots).
TEST(AzimuthModel, ResidualJacobianMatchesNumericalDifferences) {
  const NoiseSigmas sigmas{1.0, DegToRad(1.0), DegToRad(1.0), false};
  for (int dim : {2, 3}) {
    MeasurementSample s{
        Eigen::Vector3d(100.0, -50.0, 3.0), 10.3,   10.0, 1.0, 900.0, 0.7,
        dim == 3 ? 0.02 : std::nan(""),     &sigmas};
    const std::vector<int> terms = {kHarmonic1Cos, kHarmonic1Sin, kHarmonic2Cos,
                                    kHarmonic2Sin, kRangeSlope};
    std::unique_ptr<ceres::CostFunction> cost(
        AzimuthModelError::Create(s, dim, terms));
    std::vector<std::vector<double>> values = {{600.0, 500.0, 30.0},
                                               {620.0, 530.0, 31.0}};
    values[0].resize(dim);
    values[1].resize(dim);
    if (dim == 2) values.push_back({25.0});
    for (double v : {0.2, 1.5, 0.1}) values.push_back({v});
    for (double v : {0.01, -0.005, 0.003, 0.002, 4e-6}) values.push_back({v});
    std::vector<double*> blocks;
    for (auto& v : values) blocks.push_back(v.data());
    const int residuals = cost->num_residuals();
    std::vector<std::vector<double>> jacobians(values.size());
    std::vector<double*> jacobian_ptrs;
    for (size_t b = 0; b < values.size(); ++b) {
      jacobians[b].resize(residuals * values[b].size());
      jacobian_ptrs.push_back(jacobians[b].data());
    }
    std::vector<double> r0(residuals), rp(residuals), rm(residuals);
    ASSERT_TRUE(cost->Evaluate(blocks.data(), r0.data(), jacobian_ptrs.data()));
    for (size_t b = 0; b < values.size(); ++b) {
      for (size_t k = 0; k < values[b].size(); ++k) {
        const double x = values[b][k];
        const double h = 1e-6 * std::max(1.0, std::abs(x));
        values[b][k] = x + h;
        cost->Evaluate(blocks.data(), rp.data(), nullptr);
        values[b][k] = x - h;
        cost->Evaluate(blocks.data(), rm.data(), nullptr);
        values[b][k] = x;
        for (int i = 0; i < residuals; ++i) {
          const double numeric = (rp[i] - rm[i]) / (2.0 * h);
          EXPECT_NEAR(jacobians[b][i * values[b].size() + k], numeric,
                      1e-5 * std::max(1.0, std::abs(numeric)))
              << "dim " << dim << " block " << b << " entry " << k
              << " residual " << i;
        }
      }
    }
  }
}

// Four radars on the paper's square, noise-free, each with its own bias and
// every error term; a straight 3.6 km leg across the network (linear in time,
// so the knots model it exactly) spans each radar's bearings by 60-150 deg.
Problem NoiseFreeTermsProblem(bool three_d) {
  Problem problem = testing::SquareNetworkProblem("terms", 4.0);
  const double bias[] = {6.0, -11.0, 3.5, 14.0};
  for (size_t i = 0; i < problem.radars.size(); ++i) {
    SensorModel& sensor = problem.radars[i].sensor;
    sensor.measures_elevation = three_d;
    sensor.range_sigma_m = Distribution::Fixed(0.0);
    sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
    sensor.elevation_sigma_deg = Distribution::Fixed(0.0);
    sensor.azimuth_bias_deg = Distribution::Fixed(bias[i]);
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    sensor.azimuth_harmonic1_cos_deg = Distribution::Fixed(0.4 * sign);
    sensor.azimuth_harmonic1_sin_deg = Distribution::Fixed(-0.3);
    sensor.azimuth_harmonic2_cos_deg = Distribution::Fixed(0.2);
    sensor.azimuth_harmonic2_sin_deg = Distribution::Fixed(-0.15 * sign);
    sensor.azimuth_range_slope_deg_per_km = Distribution::Fixed(0.3 * sign);
  }
  problem.route.waypoints_enu_m = {{-1800.0, -600.0}, {1800.0, 900.0}};
  problem.route.height_m = 40.0;
  return problem;
}

TEST(AzimuthModel, NoiseFreeFlightsRecoverEveryTermExactly) {
  for (bool three_d : {false, true}) {
    const Problem problem = NoiseFreeTermsProblem(three_d);
    const SimulatedFlight flight = testing::SimulateOrFail(problem, 4);
    BatchOptions options = testing::ConstantModelOptions();
    std::string why;
    ASSERT_TRUE(ParseAzimuthModel("harmonic2,range",
                                  &options.model.azimuth_terms, &why));
    // Solved to convergence: the default stop (no reported unknown moves by
    // 1e-5 rad) leaves ~1e-5 deg here, where the five terms per radar make
    // Levenberg-Marquardt converge linearly; far below any noisy bound, but
    // this checks the model.
    options.stop_on_reported_unknowns = false;
    options.solver.function_tolerance = 1e-16;
    options.solver.gradient_tolerance = 1e-16;
    options.solver.parameter_tolerance = 1e-16;
    const BatchResult result = CalibrateBatch(flight.log, options);
    ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    for (int r = 0; r < 4; ++r) {
      const RadarCalibration& rc = result.calibration.radars[r];
      const SensorModel& sensor = problem.radars[r].sensor;
      EXPECT_NEAR(RadToDeg(WrapToPi(rc.azimuth_correction_rad +
                                    flight.truth.radars[r].azimuth_bias_rad)),
                  0.0, 1e-6)
          << "3d " << three_d << " radar " << r;
      const double truth[kRangeSlope + 1] = {
          sensor.azimuth_harmonic1_cos_deg.Min(),
          sensor.azimuth_harmonic1_sin_deg.Min(),
          sensor.azimuth_harmonic2_cos_deg.Min(),
          sensor.azimuth_harmonic2_sin_deg.Min(),
          sensor.azimuth_range_slope_deg_per_km.Min()};
      for (int k = 0; k <= kRangeSlope; ++k) {
        // Degrees (harmonics) and degrees per km (slope): 1e-6 deg either
        // way over the leg's few km.
        EXPECT_NEAR(rc.azimuth_terms[k] * AzimuthTermUnitScale(k), truth[k],
                    1e-6)
            << "3d " << three_d << " radar " << r << " " << AzimuthTermName(k);
        EXPECT_GT(rc.azimuth_term_sigmas[k], 0.0);
      }
    }
  }
}

// The constant model is what it was: the same corrections to the last bit
// whether --azimuth_model=constant is given or not, and no terms reported.
TEST(AzimuthModel, ConstantModelIsTheDefaultAndReportsNoTerms) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 9);
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(
      ParseAzimuthModel("constant", &options.model.azimuth_terms, &why));
  const Calibration a = CalibrateBatch(flight.log, options).calibration;
  const Calibration b = CalibrateBatch(flight.log, BatchOptions()).calibration;
  ASSERT_TRUE(a.IsUsable());
  for (size_t r = 0; r < a.radars.size(); ++r) {
    EXPECT_EQ(a.radars[r].azimuth_correction_rad,
              b.radars[r].azimuth_correction_rad);
    EXPECT_FALSE(a.radars[r].HasAzimuthTerms());
  }
  EXPECT_FALSE(
      ParseAzimuthModel("harmonic,tilted", &options.model.azimuth_terms, &why));
  EXPECT_NE(why.find("tilted"), std::string::npos);
  ASSERT_TRUE(
      ParseAzimuthModel("range,harmonic", &options.model.azimuth_terms, &why));
  EXPECT_EQ(AzimuthModelName(options.model.azimuth_terms), "harmonic,range");
}

// apply's correction with terms: the true bearing behind each measurement.
TEST(AzimuthModel, CorrectedAzimuthIsTheTrueBearing) {
  Network network;
  network.radars = {{"A"}};
  RadarCalibration c;
  c.azimuth_correction_rad = DegToRad(-4.0);  // bias +4
  c.azimuth_terms = SomeTerms();
  const double bearing = DegToRad(37.0), slant = 1500.0;
  const double measured = bearing + DegToRad(4.0) +
                          AzimuthDistortion(c.azimuth_terms, bearing, slant);
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/terms_apply.csv";
  {
    std::ofstream out(path);
    out << "time_s,radar_id,range_m,azimuth_deg\n0,A,1500,"
        << FormatAzimuthDeg(measured) << "\n";
  }
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ReadCsv(path, &table, &error)) << error;
  const std::string out = CorrectedMeasurementsCsv(table, network, {c});
  EXPECT_NE(out.find(",37.000000000"), std::string::npos) << out;
}

}  // namespace
}  // namespace radarcal

namespace radarcal {
namespace {

// --azimuth_model=auto: on a flight whose route flies out from R1 and back, a
// 1.5 deg/km range slope on R1 is found by its diagnostics and modelled for R1
// alone; the bias is then at its bound. A clean flight stays constant, with
// the constant model's corrections to the last bit.
TEST(AzimuthModel, AutoAddsTheTermTheDiagnosticsFindForThatRadarOnly) {
  Problem problem = testing::SquareNetworkProblem("auto", 4.0);
  problem.route.waypoints_enu_m = {{-800.0, -900.0},  {900.0, 700.0},
                                   {700.0, 900.0},    {-900.0, -800.0},
                                   {-700.0, -1000.0}, {900.0, 600.0}};
  problem.route.height_m = 40.0;
  problem.radars[0].sensor.azimuth_range_slope_deg_per_km =
      Distribution::Fixed(1.5);
  const SimulatedFlight flight = testing::SimulateOrFail(problem, 21);
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(ParseAzimuthModelOption("auto", &options.model, &why));
  const Calibration c = CalibrateBatch(flight.log, options).calibration;
  ASSERT_TRUE(c.IsUsable()) << c.message;
  EXPECT_EQ(c.azimuth_model, "auto: R1 range; the others constant");
  EXPECT_NEAR(c.radars[0].azimuth_terms[kRangeSlope] *
                  AzimuthTermUnitScale(kRangeSlope),
              1.5,
              4.0 * c.radars[0].azimuth_term_sigmas[kRangeSlope] *
                  AzimuthTermUnitScale(kRangeSlope));
  for (int r = 1; r < 4; ++r) EXPECT_FALSE(c.radars[r].HasAzimuthTerms());
  const double error = WrapToPi(c.radars[0].azimuth_correction_rad +
                                flight.truth.radars[0].azimuth_bias_rad);
  EXPECT_LT(std::abs(error), 4.0 * c.radars[0].azimuth_correction_sigma_rad);

  problem.radars[0].sensor.azimuth_range_slope_deg_per_km =
      Distribution::Fixed(0.0);
  const SimulatedFlight clean = testing::SimulateOrFail(problem, 21);
  const Calibration a = CalibrateBatch(clean.log, options).calibration;
  const Calibration b = CalibrateBatch(clean.log, BatchOptions()).calibration;
  EXPECT_EQ(a.azimuth_model, "auto: constant for every radar");
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(a.radars[r].azimuth_correction_rad,
              b.radars[r].azimuth_correction_rad);
  }
}

}  // namespace
}  // namespace radarcal

namespace radarcal {
namespace {

// The idealised growth of the bias sigma by a first harmonic over an arc of
// bearings [-a, a]: with c1 = E cos = sin a / a and c2 = E cos^2 =
// (1 + sin 2a / 2a) / 2 (sin decouples by symmetry), sqrt(c2 / (c2 - c1^2)).
TEST(AzimuthModel, ArcInflationOfAFirstHarmonicMatchesItsClosedForm) {
  AzimuthTerms harmonic = NoAzimuthTerms();
  harmonic[kHarmonic1Cos] = harmonic[kHarmonic1Sin] = 0.0;
  for (double span_deg : {40.0, 72.0, 150.0, 223.0, 300.0}) {
    const double a = DegToRad(span_deg) / 2.0;
    const double c1 = std::sin(a) / a;
    const double c2 = (1.0 + std::sin(2.0 * a) / (2.0 * a)) / 2.0;
    EXPECT_NEAR(ArcInflation(harmonic, DegToRad(span_deg)),
                std::sqrt(c2 / (c2 - c1 * c1)),
                1e-3 * std::sqrt(c2 / (c2 - c1 * c1)))
        << span_deg;
  }
  EXPECT_NEAR(ArcInflation(harmonic, 2.0 * kPi), 1.0, 1e-9);
  AzimuthTerms second = harmonic;
  second[kHarmonic2Cos] = second[kHarmonic2Sin] = 0.0;
  EXPECT_GT(ArcInflation(second, DegToRad(223.0)),
            ArcInflation(harmonic, DegToRad(223.0)));
  EXPECT_NEAR(ArcInflation(second, 2.0 * kPi), 1.0, 1e-9);
}

// The spread a radar's terms need is the one at which they cost its bias
// kAutoTermInflationLimit: an arc for the harmonics, an sd for the slope.
TEST(AzimuthModel, SpreadNeededIsWhereTheTermsCostTheLimit) {
  AzimuthTerms terms = NoAzimuthTerms();
  terms[kHarmonic1Cos] = terms[kHarmonic1Sin] = terms[kRangeSlope] = 0.0;
  RouteSpread spread;
  spread.range_mean_m = 1500.0;
  AddSpreadNeeded(terms, &spread);
  EXPECT_NEAR(ArcInflation(terms, spread.needed_bearing_span_rad),
              kAutoTermInflationLimit, 1e-6);
  const double ratio = spread.range_mean_m / spread.needed_range_sd_m;
  EXPECT_NEAR(std::sqrt(1.0 + ratio * ratio), kAutoTermInflationLimit, 1e-9);
  RouteSpread none;
  AddSpreadNeeded(NoAzimuthTerms(), &none);
  EXPECT_TRUE(std::isnan(none.needed_bearing_span_rad));
  EXPECT_TRUE(std::isnan(none.needed_range_sd_m));
}

// On the paper's route (each corner radar sees ~72 deg of bearing) an explicit
// harmonic is not separated from the bias: the radar is reported so, with the
// arc it would need, in the warning and through calibration.json.
TEST(AzimuthModel, UnseparatedTermsAreReportedWithTheSpreadNeeded) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 9);
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(ParseAzimuthModelOption("harmonic", &options.model, &why));
  const Calibration c = CalibrateBatch(flight.log, options).calibration;
  ASSERT_TRUE(c.IsUsable()) << c.message;
  const RouteSpread& s = c.radars[0].route_spread;
  EXPECT_FALSE(s.separated);
  EXPECT_GT(RadToDeg(s.bearing_span_rad), 40.0);
  EXPECT_LT(RadToDeg(s.bearing_span_rad), 120.0);
  EXPECT_GT(s.needed_bearing_span_rad, s.bearing_span_rad + DegToRad(90.0));
  EXPECT_TRUE(std::isnan(s.needed_range_sd_m));
  bool warned = false;
  for (const std::string& w : c.warnings)
    warned =
        warned ||
        (w.find("radar R1: the route does not separate") != std::string::npos &&
         w.find("bearings spread over at least") != std::string::npos);
  EXPECT_TRUE(warned);

  const std::string path = ::testing::TempDir() + "/route_spread.json";
  std::string error;
  ASSERT_TRUE(WriteCalibrations(path, flight.log.network, {c}, &error))
      << error;
  std::vector<Calibration> back;
  ASSERT_TRUE(ReadCalibrations(path, &back, &error)) << error;
  const RouteSpread& b = back[0].radars[0].route_spread;
  EXPECT_FALSE(b.separated);
  EXPECT_NEAR(b.bearing_span_rad, s.bearing_span_rad, 1e-9);
  EXPECT_NEAR(b.needed_bearing_span_rad, s.needed_bearing_span_rad, 1e-9);
  EXPECT_NEAR(b.range_sd_m, s.range_sd_m, 1e-6);
}

}  // namespace
}  // namespace radarcal
