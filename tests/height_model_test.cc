// The drone height of 2D radars (issue 13): --height_model=profile recovers a
// climbing drone exactly on a noise-free flight where the constant height
// cannot, antennas at different heights with the drone below one of them are
// recovered exactly by the constant model under the terrain-true lower bound,
// the bound follows the stated ground heights, the bound of the profile model
// is computed with the same terms, and --height_model=auto takes the profile
// only when the height-change test calls for it.
#include <gtest/gtest.h>

#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/crlb.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "test_util.h"

namespace radarcal {
namespace {

// Four radars on the paper's square with antennas at `up_m`, noise-free, each
// with its own bias; a straight leg across the network at 10 m/s whose height
// runs linearly in time from heights_m[0] to heights_m[1] (after `apex_s`)
// and back to heights_m[2] over as long again.
Problem NoiseFreeProblem(const std::vector<double>& up_m,
                         const std::vector<double>& heights_m,
                         double apex_s = 83.0) {
  Problem problem = testing::SquareNetworkProblem("height");
  const double bias[] = {7.0, -12.5, 3.25, 14.0};
  for (size_t i = 0; i < problem.radars.size(); ++i) {
    problem.radars[i].position_enu_m.z() = up_m[i];
    SensorModel& sensor = problem.radars[i].sensor;
    sensor.range_sigma_m = Distribution::Fixed(0.0);
    sensor.azimuth_sigma_deg = Distribution::Fixed(0.0);
    sensor.azimuth_bias_deg = Distribution::Fixed(bias[i]);
  }
  const Eigen::Vector2d start(-700.0, -500.0), u(0.72, 0.69);
  const Eigen::Vector2d apex = start + 10.0 * apex_s * u.normalized();
  problem.route.waypoints_enu_m = {start, apex,
                                   apex + 10.0 * apex_s * u.normalized()};
  problem.route.heights_m = heights_m;
  problem.route.height_m = heights_m[1];
  return problem;
}

// The flight of NoiseFreeProblem with its apex on a trajectory knot (knots
// run from the first detection at whole seconds; the scan phases, drawn first,
// do not depend on the route), so that the knots' linear interpolation models
// the path exactly.
SimulatedFlight ApexOnAKnot(const std::vector<double>& up_m,
                            const std::vector<double>& heights_m,
                            std::uint64_t seed) {
  const SimulatedFlight first =
      testing::SimulateOrFail(NoiseFreeProblem(up_m, heights_m), seed);
  const double t0 = first.log.measurements.front().time_s;
  return testing::SimulateOrFail(NoiseFreeProblem(up_m, heights_m, 83.0 + t0),
                                 seed);
}

// Batch options that solve to convergence: the default stop (no reported
// unknown moves by 1e-5 rad) is far below any noisy bound but above the
// exactness checked here.
BatchOptions Converged(const std::string& height_model) {
  BatchOptions options;
  std::string why;
  EXPECT_TRUE(ParseHeightModelOption(height_model, &options.model, &why));
  options.stop_on_reported_unknowns = false;
  options.solver.function_tolerance = 1e-16;
  options.solver.gradient_tolerance = 1e-16;
  options.solver.parameter_tolerance = 1e-16;
  return options;
}

double WorstErrorDeg(const BatchResult& result, const SimulationTruth& truth) {
  double worst = 0.0;
  for (size_t r = 0; r < truth.radars.size(); ++r) {
    worst = std::max(worst,
                     std::abs(RadToDeg(WrapToPi(
                         result.calibration.radars[r].azimuth_correction_rad +
                         truth.radars[r].azimuth_bias_rad))));
  }
  return worst;
}

// The largest difference between the fitted knots' heights and the path's,
// over the knots within the flight (the last knot may lie beyond its end).
double WorstHeightErrorM(const BatchResult& result,
                         const SimulatedFlight& flight) {
  double worst = 0.0;
  for (const TrajectorySample& knot : result.trajectory) {
    if (knot.time_s > flight.path.duration_s()) continue;
    worst = std::max(worst, std::abs(knot.position_enu_m.z() -
                                     flight.path.Position(knot.time_s).z()));
  }
  return worst;
}

// The profile on a noise-free flight: with the vertical motion prior loosened
// until the data alone fix every knot's height, every bias to 1e-9 deg and
// every height to 1e-4 m; with the default prior (0.1 m/s^2) it cuts the apex
// (a 2.4 m/s^2 kink) by under 1 m and the biases stay within 1e-5 deg
// (3.5e-6 deg measured on the terrain climb).
void ExpectProfileRecovers(const SimulatedFlight& flight) {
  BatchOptions loose = Converged("profile");
  loose.model.vertical_motion_sigma_mps2 = 100.0;
  const BatchResult exact = CalibrateBatch(flight.log, loose);
  ASSERT_TRUE(exact.calibration.IsUsable()) << exact.calibration.message;
  EXPECT_EQ(exact.calibration.height_model, "profile");
  EXPECT_LT(WorstErrorDeg(exact, flight.truth), 1e-9);
  EXPECT_LT(WorstHeightErrorM(exact, flight), 1e-4);
  const BatchResult prior = CalibrateBatch(flight.log, Converged("profile"));
  ASSERT_TRUE(prior.calibration.IsUsable()) << prior.calibration.message;
  EXPECT_LT(WorstErrorDeg(prior, flight.truth), 1e-5);
  EXPECT_LT(WorstHeightErrorM(prior, flight), 1.0);
}

TEST(HeightModel, NoiseFreeClimbIsRecoveredExactlyByTheProfile) {
  const SimulatedFlight flight =
      ApexOnAKnot({2.0, 2.0, 2.0, 2.0}, {20.0, 120.0, 20.0}, 5);
  ExpectProfileRecovers(flight);
  // The constant height cannot follow the climb: it fails or errs (7e-4 deg
  // measured).
  const BatchResult constant = CalibrateBatch(flight.log, BatchOptions());
  EXPECT_TRUE(!constant.calibration.IsUsable() ||
              WorstErrorDeg(constant, flight.truth) > 1e-4)
      << WorstErrorDeg(constant, flight.truth);
}

TEST(HeightModel, NoiseFreeTerrainBelowAnAntennaIsRecoveredExactly) {
  // The stress_terrain antennas; the drone at 50 m, below R3's at 80 m.
  const std::vector<double> up = {0.0, 35.0, 80.0, 15.0};
  Problem problem = NoiseFreeProblem(up, {50.0, 50.0, 50.0});
  for (bool stated : {false, true}) {
    for (size_t i = 0; i < up.size(); ++i)
      problem.radars[i].ground_up_m = stated ? up[i] - 2.0 : kNaN;
    const SimulatedFlight flight = testing::SimulateOrFail(problem, 6);
    const BatchResult result =
        CalibrateBatch(flight.log, Converged("constant"));
    ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
    EXPECT_NEAR(result.calibration.target_height_m, 50.0, 1e-6) << stated;
    EXPECT_LT(WorstErrorDeg(result, flight.truth), 1e-9) << stated;
  }
  // A climb over the same terrain, from below R3's antenna to above it.
  ExpectProfileRecovers(ApexOnAKnot(up, {40.0, 120.0, 40.0}, 7));
}

// stress_terrain (antennas at 0, 35, 80 and 15 m, the drone at 50 m): the
// height is estimated, not pinned above R3's antenna, and no radar is told it
// has a range bias.
TEST(HeightModel, NoisyTerrainFlightHasNoSpuriousRangeBias) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("stress_terrain"), 4);
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  ASSERT_TRUE(result.calibration.IsUsable()) << result.calibration.message;
  EXPECT_NEAR(result.calibration.target_height_m, 50.0,
              4.0 * result.calibration.target_height_sigma_m);
  for (const std::string& w : result.calibration.warnings)
    EXPECT_EQ(w.find("range"), std::string::npos) << w;
}

TEST(HeightModel, LowerBoundIsTheLowestGround) {
  Network network;
  for (double up : {2.0, 2.0, 2.0}) network.radars.push_back({"R", {0, 0, up}});
  EXPECT_DOUBLE_EQ(DroneHeightLowerBound(network), 3.0);  // as before
  network.radars[1].position_enu_m.z() = 80.0;
  network.radars[2].position_enu_m.z() = -4.0;
  EXPECT_DOUBLE_EQ(DroneHeightLowerBound(network), -3.0);  // not above 80 m
  network.radars[1].ground_up_m = -10.0;
  EXPECT_DOUBLE_EQ(DroneHeightLowerBound(network), -10.0);
  network.radars[1].ground_up_m = 78.0;
  EXPECT_DOUBLE_EQ(DroneHeightLowerBound(network), -3.0);
}

TEST(HeightModel, ProfileRejectsAGivenHeightAndParses) {
  BatchModel model;
  std::string why;
  EXPECT_FALSE(ParseHeightModelOption("climbing", &model, &why));
  EXPECT_NE(why.find("constant, profile or auto"), std::string::npos);
  ASSERT_TRUE(ParseHeightModelOption("profile", &model, &why));
  EXPECT_EQ(HeightModelName(model), "profile");
  ASSERT_TRUE(model.Check(&why)) << why;
  model.target_height_m = 20.0;
  EXPECT_FALSE(model.Check(&why));
  EXPECT_NE(why.find("target_height_m"), std::string::npos);
}

// The bound of the profile model: on a constant-height flight its extra
// unknowns cost the biases little; on the climb it is the bound of the model
// that covers the flight, finite and near the constant-height flight's.
TEST(HeightModel, BoundKnowsTheProfile) {
  BatchModel constant, profile;
  profile.height_profile = true;
  const SimulatedFlight flat =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 3);
  const SimulatedFlight climb =
      testing::SimulateOrFail(testing::LoadProblem("stress_climb"), 3);
  const CrlbResult flat_constant = CrlbAtTruth(flat, constant);
  const CrlbResult flat_profile = CrlbAtTruth(flat, profile);
  const CrlbResult climb_profile = CrlbAtTruth(climb, profile);
  ASSERT_FALSE(flat_profile.singular);
  ASSERT_FALSE(climb_profile.singular);
  for (int r = 0; r < 4; ++r) {
    const double ratio = flat_profile.azimuth_bias_sigma_rad[r] /
                         flat_constant.azimuth_bias_sigma_rad[r];
    EXPECT_GT(ratio, 0.999) << r;
    EXPECT_LT(ratio, 1.05) << r;
    EXPECT_NEAR(climb_profile.azimuth_bias_sigma_rad[r] /
                    flat_profile.azimuth_bias_sigma_rad[r],
                1.0, 0.1)
        << r;
  }
}

// auto: the climb's constant fit fails its height-change test, so the
// profile is fitted; a clean paper flight stays constant, bit for bit.
TEST(HeightModel, AutoTakesTheProfileOnlyWhenTheTestCallsForIt) {
  BatchOptions automatic;
  std::string why;
  ASSERT_TRUE(ParseHeightModelOption("auto", &automatic.model, &why));
  const SimulatedFlight climb =
      testing::SimulateOrFail(testing::LoadProblem("stress_climb"), 2);
  const BatchResult chosen = CalibrateBatch(climb.log, automatic);
  ASSERT_TRUE(chosen.calibration.IsUsable()) << chosen.calibration.message;
  EXPECT_EQ(chosen.calibration.height_model.rfind("auto: profile", 0), 0u)
      << chosen.calibration.height_model;
  EXPECT_TRUE(FittedModel(automatic.model, chosen.calibration).height_profile);
  const BatchResult profile = [&] {
    BatchOptions o;
    o.model.height_profile = true;
    return CalibrateBatch(climb.log, o);
  }();
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(chosen.calibration.radars[r].azimuth_correction_rad,
              profile.calibration.radars[r].azimuth_correction_rad);
  }

  const SimulatedFlight clean =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 2);
  const BatchResult kept = CalibrateBatch(clean.log, automatic);
  const BatchResult stated =
      CalibrateBatch(clean.log, testing::ConstantModelOptions());
  ASSERT_TRUE(kept.calibration.IsUsable());
  EXPECT_EQ(kept.calibration.height_model, "auto: constant");
  EXPECT_EQ(stated.calibration.height_model, "constant");
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(kept.calibration.radars[r].azimuth_correction_rad,
              stated.calibration.radars[r].azimuth_correction_rad);
  }
}

}  // namespace
}  // namespace radarcal
