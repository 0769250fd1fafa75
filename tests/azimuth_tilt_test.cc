// The tilt term of --azimuth_model (3D radars): the antenna frame's rotation
// and its inverse, the residual's Jacobian with the tilt (at zero and away from
// it), exact recovery of bias and tilt on noise-free flights, the correction
// `apply` writes (azimuth and elevation), calibration.json's tilt fields, the
// tilt left out for 2D radars, and --azimuth_model=auto on a tilted and a
// clean flight.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/azimuth_model.h"
#include "radarcal/estimators/azimuth_model_choice.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/cost_functions.h"
#include "radarcal/estimators/diagnostics.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/measurements_io.h"
#include "test_util.h"

namespace radarcal {
namespace {

// The lean (east, north) of a tilt `tilt_deg` toward `direction_deg`, rad.
std::array<double, 2> Lean(double tilt_deg, double direction_deg) {
  return {DegToRad(tilt_deg) * std::sin(DegToRad(direction_deg)),
          DegToRad(tilt_deg) * std::cos(DegToRad(direction_deg))};
}

// The inverse rotation undoes the forward one; the simulator's tilt is the
// shared function's; a lean toward d raises the elevation seen toward d by
// the tilt (the first-order signature tilt cos(b - d)).
TEST(AzimuthTilt, LineOfSightRotationAndItsInverse) {
  const auto lean = Lean(2.5, 130.0);
  const double v[3] = {-300.0, 800.0, 45.0};
  double a[3], back[3];
  TiltedLineOfSight(lean[0], lean[1], v, a);
  TiltedLineOfSight(lean[0], lean[1], a, back, /*inverse=*/true);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(back[i], v[i], 1e-12);
  EXPECT_NEAR(std::hypot(std::hypot(a[0], a[1]), a[2]),
              std::hypot(std::hypot(v[0], v[1]), v[2]), 1e-12);
  double azimuth = 0.0, elevation = 0.0, sim_azimuth = 0.0, sim_elevation = 0.0;
  TiltedAzimuthElevation(lean[0], lean[1], v, &azimuth, &elevation);
  TiltedAzimuthElevation(Eigen::Vector3d(v[0], v[1], v[2]), DegToRad(2.5),
                         DegToRad(130.0), &sim_azimuth, &sim_elevation);
  EXPECT_NEAR(azimuth, sim_azimuth, 1e-15);
  EXPECT_NEAR(elevation, sim_elevation, 1e-15);
  // Toward the lean, horizontal: the elevation there is the tilt itself.
  const double toward[3] = {std::sin(DegToRad(130.0)),
                            std::cos(DegToRad(130.0)), 0.0};
  TiltedAzimuthElevation(lean[0], lean[1], toward, &azimuth, &elevation);
  EXPECT_NEAR(RadToDeg(elevation), 2.5, 1e-12);
  EXPECT_NEAR(RadToDeg(WrapToPi(azimuth - DegToRad(130.0))), 0.0, 1e-12);
}

// The autodiff Jacobian of the residual with tilt (and a harmonic) against
// central differences, at zero tilt (the first-order branch) and at a tilt of
// a few degrees.
TEST(AzimuthTilt, ResidualJacobianMatchesNumericalDifferences) {
  const NoiseSigmas sigmas{1.0, DegToRad(1.0), DegToRad(0.5), false};
  const MeasurementSample s{Eigen::Vector3d(100.0, -50.0, 3.0),
                            10.3,
                            10.0,
                            1.0,
                            900.0,
                            0.7,
                            0.05,
                            &sigmas};
  const std::vector<int> terms = {kHarmonic1Cos, kTiltEast, kTiltNorth};
  std::unique_ptr<ceres::CostFunction> cost(
      AzimuthModelError::Create(s, 3, terms));
  for (const auto& lean : {std::array<double, 2>{0.0, 0.0}, Lean(3.0, -60.0)}) {
    std::vector<std::vector<double>> values = {{600.0, 500.0, 30.0},
                                               {620.0, 530.0, 31.0},
                                               {0.2},
                                               {1.5},
                                               {0.1},
                                               {0.01},
                                               {lean[0]},
                                               {lean[1]}};
    std::vector<double*> blocks;
    for (auto& v : values) blocks.push_back(v.data());
    std::vector<std::vector<double>> jacobians(values.size());
    std::vector<double*> jacobian_ptrs;
    for (size_t b = 0; b < values.size(); ++b) {
      jacobians[b].resize(3 * values[b].size());
      jacobian_ptrs.push_back(jacobians[b].data());
    }
    double r0[3], rp[3], rm[3];
    ASSERT_TRUE(cost->Evaluate(blocks.data(), r0, jacobian_ptrs.data()));
    // The tilt moves the elevation residual by ~tilt / sigma: a real lever.
    EXPECT_GT(std::abs(jacobians[7][2]), 10.0);
    for (size_t b = 0; b < values.size(); ++b) {
      for (size_t k = 0; k < values[b].size(); ++k) {
        const double x = values[b][k];
        const double h = 1e-6 * std::max(1.0, std::abs(x));
        values[b][k] = x + h;
        cost->Evaluate(blocks.data(), rp, nullptr);
        values[b][k] = x - h;
        cost->Evaluate(blocks.data(), rm, nullptr);
        values[b][k] = x;
        for (int i = 0; i < 3; ++i) {
          const double numeric = (rp[i] - rm[i]) / (2.0 * h);
          EXPECT_NEAR(jacobians[b][i * values[b].size() + k], numeric,
                      1e-5 * std::max(1.0, std::abs(numeric)))
              << "lean " << lean[0] << " block " << b << " entry " << k
              << " residual " << i;
        }
      }
    }
  }
}

// The four radars of the paper's square, 3D and noise-free, each with its own
// bias and tilt; straight legs (linear in time, so the knots model them
// exactly) across the network at 40 m.
Problem NoiseFreeTiltProblem() {
  Problem problem = testing::SquareNetworkProblem("tilt", 4.0);
  const double bias[] = {6.0, -11.0, 3.5, 14.0};
  const double tilt[] = {1.5, 0.7, 2.0, 1.1};
  const double direction[] = {45.0, -120.0, 200.0, 10.0};
  for (size_t i = 0; i < problem.radars.size(); ++i) {
    SensorModel& sensor = problem.radars[i].sensor;
    sensor.measures_elevation = true;
    sensor.range_sigma_m = Distribution::Fixed(0.0);
    sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
    sensor.elevation_sigma_deg = Distribution::Fixed(0.0);
    sensor.azimuth_bias_deg = Distribution::Fixed(bias[i]);
    sensor.tilt_deg = Distribution::Fixed(tilt[i]);
    sensor.tilt_direction_deg = Distribution::Fixed(direction[i]);
  }
  problem.route.waypoints_enu_m = {{-1800.0, -600.0}, {1800.0, 900.0}};
  problem.route.height_m = 40.0;
  return problem;
}

// Solved to convergence (as the harmonic terms' test does): this checks the
// model, not the default stop.
BatchOptions ConvergedOptions(const std::string& model) {
  BatchOptions options;
  std::string why;
  EXPECT_TRUE(ParseAzimuthModelOption(model, &options.model, &why)) << why;
  options.stop_on_reported_unknowns = false;
  options.solver.function_tolerance = 1e-16;
  options.solver.gradient_tolerance = 1e-16;
  options.solver.parameter_tolerance = 1e-16;
  return options;
}

// Each radar's bias error (deg) and every term in `terms` against the truth
// (deg, deg/km for the slope) to 1e-6.
void ExpectExact(const Calibration& c, const SimulationTruth& truth,
                 const std::vector<int>& terms) {
  for (int r = 0; r < 4; ++r) {
    const RadarCalibration& rc = c.radars[r];
    const AzimuthTerms values = truth.radars[r].Terms();
    EXPECT_NEAR(RadToDeg(WrapToPi(rc.azimuth_correction_rad +
                                  truth.radars[r].azimuth_bias_rad)),
                0.0, 1e-6)
        << "radar " << r;
    for (int k : terms) {
      EXPECT_NEAR((rc.azimuth_terms[k] - values[k]) * AzimuthTermUnitScale(k),
                  0.0, 1e-6)
          << "radar " << r << " " << AzimuthTermName(k);
      EXPECT_GT(rc.azimuth_term_sigmas[k], 0.0);
    }
  }
}

TEST(AzimuthTilt, NoiseFreeFlightRecoversBiasAndTiltExactly) {
  const Problem problem = NoiseFreeTiltProblem();
  const SimulatedFlight flight = testing::SimulateOrFail(problem, 4);
  const BatchResult result =
      CalibrateBatch(flight.log, ConvergedOptions("tilt"));
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_EQ(result.calibration.azimuth_model, "tilt");
  ExpectExact(result.calibration, flight.truth, {kTiltEast, kTiltNorth});
  for (const RadarCalibration& rc : result.calibration.radars)
    EXPECT_TRUE(std::isnan(rc.azimuth_terms[kHarmonic1Cos]));
  // The constant model cannot: the tilt is several times its tolerance.
  const Calibration constant =
      CalibrateBatch(flight.log, ConvergedOptions("constant")).calibration;
  ASSERT_TRUE(constant.IsUsable());
  double worst_deg = 0.0;
  for (int r = 0; r < 4; ++r) {
    worst_deg = std::max(
        worst_deg,
        std::abs(RadToDeg(WrapToPi(constant.radars[r].azimuth_correction_rad +
                                   flight.truth.radars[r].azimuth_bias_rad))));
  }
  EXPECT_GT(worst_deg, 1e-3);
}

// The tilt with a bearing harmonic and a range slope on the same radars.
TEST(AzimuthTilt, NoiseFreeFlightRecoversTiltWithTheOtherTerms) {
  Problem problem = NoiseFreeTiltProblem();
  for (ProblemRadar& radar : problem.radars) {
    radar.sensor.azimuth_harmonic1_cos_deg = Distribution::Fixed(0.3);
    radar.sensor.azimuth_harmonic1_sin_deg = Distribution::Fixed(-0.2);
    radar.sensor.azimuth_range_slope_deg_per_km = Distribution::Fixed(0.25);
  }
  const SimulatedFlight flight = testing::SimulateOrFail(problem, 4);
  const BatchResult result =
      CalibrateBatch(flight.log, ConvergedOptions("harmonic,range,tilt"));
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  ExpectExact(
      result.calibration, flight.truth,
      {kHarmonic1Cos, kHarmonic1Sin, kRangeSlope, kTiltEast, kTiltNorth});
}

// apply with tilt: the corrected azimuth and elevation are the true bearing
// and elevation, from the simulator's exact measurement model.
TEST(AzimuthTilt, ApplyInvertsTheTiltedMeasurement) {
  Network network;
  network.radars = {{"A"}};
  RadarCalibration c;
  c.azimuth_correction_rad = DegToRad(-4.0);  // bias +4
  c.azimuth_terms = NoAzimuthTerms();
  c.azimuth_terms[kHarmonic1Cos] = DegToRad(0.4);
  const auto lean = Lean(2.0, 70.0);
  c.azimuth_terms[kTiltEast] = lean[0];
  c.azimuth_terms[kTiltNorth] = lean[1];
  const std::string path = ::testing::TempDir() + "/tilt_apply.csv";
  std::vector<std::pair<double, double>> truths;  // bearing, elevation (deg)
  {
    std::ofstream out(path);
    out << "time_s,radar_id,range_m,azimuth_deg,elevation_deg\n";
    for (double b = -170.0; b < 180.0; b += 40.0) {
      const double e = 3.0 + 0.05 * b;
      const double slant = 1500.0;
      const double v[3] = {std::cos(DegToRad(e)) * std::sin(DegToRad(b)),
                           std::cos(DegToRad(e)) * std::cos(DegToRad(b)),
                           std::sin(DegToRad(e))};
      double azimuth = 0.0, elevation = 0.0;
      TiltedAzimuthElevation(lean[0], lean[1], v, &azimuth, &elevation);
      azimuth += DegToRad(4.0) +
                 AzimuthDistortion(c.azimuth_terms, DegToRad(b), slant);
      out << "0,A," << slant << "," << FormatAzimuthDeg(azimuth) << ","
          << FormatFixed(RadToDeg(elevation), 12) << "\n";
      truths.push_back({b, e});
    }
  }
  CsvTable table, corrected;
  std::string error;
  ASSERT_TRUE(ReadCsv(path, &table, &error)) << error;
  const std::string out_path = path + ".out";
  {
    std::ofstream out(out_path);
    out << CorrectedMeasurementsCsv(table, network, {c});
  }
  ASSERT_TRUE(ReadCsv(out_path, &corrected, &error)) << error;
  ASSERT_EQ(corrected.rows.size(), truths.size());
  for (size_t i = 0; i < truths.size(); ++i) {
    const double azimuth = std::stod(corrected.rows[i].fields[3]);
    const double elevation = std::stod(corrected.rows[i].fields[4]);
    EXPECT_NEAR(RadToDeg(WrapToPi(DegToRad(azimuth - truths[i].first))), 0.0,
                1e-8)
        << i;
    EXPECT_NEAR(elevation, truths[i].second, 1e-8) << i;
  }
}

// calibration.json carries the tilt components and their sigmas in degrees,
// and reads them back.
TEST(AzimuthTilt, CalibrationJsonHasTheTiltAndReadsItBack) {
  Calibration c;
  c.estimator = "batch";
  c.status = CalibrationStatus::kConverged;
  RadarCalibration r;
  r.id = "R1";
  r.azimuth_correction_rad = DegToRad(-5.0);
  r.azimuth_terms[kTiltEast] = DegToRad(0.6);
  r.azimuth_terms[kTiltNorth] = DegToRad(-0.8);
  r.azimuth_term_sigmas[kTiltEast] = DegToRad(0.05);
  r.azimuth_term_sigmas[kTiltNorth] = DegToRad(0.07);
  r.azimuth_term_inflation = 1.1;
  c.radars.push_back(r);
  const std::string json = CalibrationsToJson(Network(), {c});
  for (const char* key :
       {"\"tilt_east_deg\"", "\"tilt_north_deg\"", "\"tilt_east_sigma_deg\"",
        "\"tilt_north_sigma_deg\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  std::vector<Calibration> results;
  std::string error;
  ASSERT_TRUE(ParseCalibrations(json, "c", &results, &error)) << error;
  const RadarCalibration& b = results.at(0).radars.at(0);
  EXPECT_NEAR(RadToDeg(b.azimuth_terms[kTiltEast]), 0.6, 1e-12);
  EXPECT_NEAR(RadToDeg(b.azimuth_terms[kTiltNorth]), -0.8, 1e-12);
  EXPECT_NEAR(RadToDeg(b.azimuth_term_sigmas[kTiltEast]), 0.05, 1e-12);
  EXPECT_NEAR(RadToDeg(b.azimuth_term_sigmas[kTiltNorth]), 0.07, 1e-12);
  EXPECT_TRUE(std::isnan(b.azimuth_terms[kRangeSlope]));
}

// 2D radars have no elevations: the tilt is left out with a warning, and the
// fit is the constant one.
TEST(AzimuthTilt, LeftOutForRadarsWithoutElevations) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 9);
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(ParseAzimuthModelOption("tilt", &options.model, &why));
  const Calibration a = CalibrateBatch(flight.log, options).calibration;
  const Calibration b = CalibrateBatch(flight.log, BatchOptions()).calibration;
  ASSERT_TRUE(a.IsUsable()) << a.message;
  int warned = 0;
  for (const std::string& w : a.warnings)
    warned += w.find("no elevations, so no tilt") != std::string::npos;
  EXPECT_EQ(warned, 4);
  for (size_t r = 0; r < a.radars.size(); ++r) {
    EXPECT_FALSE(a.radars[r].HasAzimuthTerms());
    EXPECT_EQ(a.radars[r].azimuth_correction_rad,
              b.radars[r].azimuth_correction_rad);
  }
}

// The automatic choice's rule: a failed tilt test calls for the tilt, alone
// even when the range-slope test failed too (the tilt's azimuth error shows
// there); without it the range slope is called for.
TEST(AzimuthTilt, TiltTestsCallForTheTiltAlone) {
  Calibration c;
  c.estimator = "batch";
  c.status = CalibrationStatus::kConverged;
  c.radars.resize(2);
  for (RadarCalibration& rc : c.radars) {
    rc.azimuth_correction_rad = 0.0;
    DiagnosticTest slope;
    slope.name = kTestAzimuthRangeSlope;
    slope.failed = true;
    rc.diagnostics.tests.push_back(slope);
  }
  DiagnosticTest lean;
  lean.name = kTestElevationHarmonic1;
  lean.failed = true;
  c.radars[0].diagnostics.tests.push_back(lean);
  const std::vector<AzimuthTermSet> chosen = TermsCalledFor(c);
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(AzimuthModelName(chosen[0]), "tilt");
  EXPECT_EQ(AzimuthModelName(chosen[1]), "range");
}

// --azimuth_model=auto on stress_tilt (R3 leans 1 deg): R3's elevation
// diagnostics call for the tilt, it is kept, and R3's bias error is within its
// bound; on the same flight level (stress_3d) nothing is added.
TEST(AzimuthTilt, AutoFitsTheTiltOfTheTiltedRadarOnly) {
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(ParseAzimuthModelOption("auto", &options.model, &why));
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("stress_tilt"), 3);
  const Calibration c = CalibrateBatch(flight.log, options).calibration;
  ASSERT_TRUE(c.IsUsable()) << c.message;
  EXPECT_EQ(c.azimuth_model, "auto: R3 tilt; the others constant");
  const RadarCalibration& r3 = c.radars[2];
  const double tilt_deg = RadToDeg(
      std::hypot(r3.azimuth_terms[kTiltEast], r3.azimuth_terms[kTiltNorth]));
  EXPECT_NEAR(tilt_deg, 1.0, 0.3);
  const double error = WrapToPi(r3.azimuth_correction_rad +
                                flight.truth.radars[2].azimuth_bias_rad);
  EXPECT_LT(std::abs(error), 4.0 * r3.azimuth_correction_sigma_rad);
  int modelled = 0;  // the tilt's two tests, not run on the fitted tilt
  for (const DiagnosticTest& t : r3.diagnostics.tests) {
    if (t.name == kTestElevationHarmonic1 || t.name == kTestAzimuthElevation) {
      EXPECT_FALSE(t.tested);
      modelled += t.note == "modelled (--azimuth_model=tilt)";
    }
  }
  EXPECT_EQ(modelled, 2);
  const SimulatedFlight clean =
      testing::SimulateOrFail(testing::LoadProblem("stress_3d"), 3);
  const Calibration level = CalibrateBatch(clean.log, options).calibration;
  ASSERT_TRUE(level.IsUsable()) << level.message;
  EXPECT_EQ(level.azimuth_model, "auto: constant for every radar");
}

}  // namespace
}  // namespace radarcal
