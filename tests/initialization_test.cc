// The compass-free initialiser on its own: mirror images resolved by the
// consistency of the implied biases, biases anywhere in (-180, 180] found from
// range-only fixes, and every knot placed.
#include "radarcal/estimators/initialization.h"

#include <gtest/gtest.h>

#include "radarcal/core/angles.h"
#include "radarcal/sim/random.h"
#include "radarcal/sim/simulator.h"
#include "test_util.h"

namespace radarcal {
namespace {

// Two radars, 60 ambiguous knots: the true image implies each radar's bias
// (plus 0.5 deg noise), the mirror image a bias that wanders; the candidates
// come in random order.
TEST(ResolveMirrorImages, KeepsTheImagesWhoseBiasesAgree) {
  Rng rng(3);
  const double bias[2] = {DegToRad(12.0), DegToRad(-140.0)};
  std::vector<std::vector<int>> radars;
  std::vector<std::vector<std::vector<double>>> implied;
  std::vector<int> truth;
  for (int k = 0; k < 60; ++k) {
    std::vector<double> good, mirror;
    for (int r = 0; r < 2; ++r) {
      good.push_back(WrapToPi(bias[r] + DegToRad(0.5) * rng.Normal()));
      mirror.push_back(WrapToPi(bias[r] + DegToRad(40.0 + 2.0 * k)));
    }
    const bool swap = rng.Uniform() < 0.5;
    implied.push_back(swap ? std::vector<std::vector<double>>{mirror, good}
                           : std::vector<std::vector<double>>{good, mirror});
    truth.push_back(swap ? 1 : 0);
    radars.push_back({0, 1});
  }
  radars.push_back({0, 1});  // and a knot without any fix
  implied.push_back({});
  truth.push_back(-1);
  EXPECT_EQ(ResolveMirrorImages(radars, implied, 2), truth);
}

// 1,200 ambiguous knots, enough that the density search subsamples, with the
// true image always second: an even stride would see only the mirror images,
// which here cluster too (the drone stays on one side of the baseline).
TEST(ResolveMirrorImages, SamplesBothCandidatesOfEveryPair) {
  Rng rng(5);
  const double bias[2] = {DegToRad(3.0), DegToRad(-8.0)};
  std::vector<std::vector<int>> radars(1200, std::vector<int>{0, 1});
  std::vector<std::vector<std::vector<double>>> implied;
  for (int k = 0; k < 1200; ++k) {
    std::vector<double> good, mirror;
    for (int r = 0; r < 2; ++r) {
      good.push_back(WrapToPi(bias[r] + DegToRad(0.5) * rng.Normal()));
      mirror.push_back(WrapToPi(bias[r] + DegToRad(30.0 + 0.005 * k)));
    }
    implied.push_back({mirror, good});
  }
  EXPECT_EQ(ResolveMirrorImages(radars, implied, 2), std::vector<int>(1200, 1));
}

// With three unambiguous fixes a radar's reference is their circular median,
// even when the mirror images happen to cluster.
TEST(ResolveMirrorImages, PrefersReferencesFromUnambiguousFixes) {
  std::vector<std::vector<int>> radars(6, std::vector<int>{0});
  std::vector<std::vector<std::vector<double>>> implied;
  for (int k = 0; k < 3; ++k) implied.push_back({{0.30}});
  for (int k = 0; k < 3; ++k) implied.push_back({{-1.0}, {0.31}});
  EXPECT_EQ(ResolveMirrorImages(radars, implied, 1),
            (std::vector<int>{0, 0, 0, 1, 1, 1}));
}

InitialGuess Initialize(const SimulatedFlight& flight, double height_m) {
  KnotGrid grid;
  std::string why;
  EXPECT_TRUE(BatchGrid(flight.log, BatchModel(), &grid, &why)) << why;
  InitialGuess guess;
  EXPECT_TRUE(InitializeBatch(flight.log, RadarSeries::FromLog(flight.log),
                              grid, height_m, &guess, &why))
      << why;
  return guess;
}

// A useless compass (biases uniform in +-180 deg) does not matter: the fixes
// come from the ranges, the biases from the fixes.
TEST(InitializeBatch, FindsBiasesAnywhereFromRangeOnlyFixes) {
  Problem problem = testing::LoadProblem("stress_compass_180");
  const SimulatedFlight flight = testing::SimulateOrFail(problem, 5);
  const InitialGuess guess = Initialize(flight, 20.0);
  EXPECT_GT(guess.fixed_knots, 600);
  for (size_t r = 0; r < flight.truth.radars.size(); ++r) {
    EXPECT_TRUE(guess.bias_observed[r]);
    EXPECT_NEAR(RadToDeg(WrapToPi(guess.azimuth_bias_rad[r] -
                                  flight.truth.radars[r].azimuth_bias_rad)),
                0.0, 0.2)
        << r;
  }
  // Every knot is placed within a few metres of the truth.
  KnotGrid grid;
  std::string why;
  ASSERT_TRUE(BatchGrid(flight.log, BatchModel(), &grid, &why));
  double worst = 0.0;
  for (int k = 0; k < grid.count; ++k) {
    const Eigen::Vector3d truth = flight.path.Position(grid.Time(k));
    worst = std::max(worst, (guess.knots[k] - truth).head<2>().norm());
  }
  EXPECT_LT(worst, 15.0);
}

// Two radars: every fix has a mirror image across the baseline; the route
// stays on one side and the initialiser keeps that side.
TEST(InitializeBatch, TwoRadarsKeepTheTrueSideOfTheBaseline) {
  const SimulatedFlight flight =
      testing::SimulateOrFail(testing::LoadProblem("stress_2radar"), 2);
  const InitialGuess guess = Initialize(flight, 20.0);
  KnotGrid grid;
  std::string why;
  ASSERT_TRUE(BatchGrid(flight.log, BatchModel(), &grid, &why));
  int wrong_side = 0;
  for (int k = 0; k < grid.count; ++k) wrong_side += guess.knots[k].y() < 0.0;
  EXPECT_EQ(wrong_side, 0);
  for (int r = 0; r < 2; ++r) {
    EXPECT_NEAR(RadToDeg(WrapToPi(guess.azimuth_bias_rad[r] -
                                  flight.truth.radars[r].azimuth_bias_rad)),
                0.0, 0.5);
  }
}

}  // namespace
}  // namespace radarcal
