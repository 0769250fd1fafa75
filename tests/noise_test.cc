// Fit-free noise estimation: the robust scale of zero-mean values, and each
// radar's sigmas from its own series (local straight-line residuals).
#include "radarcal/estimators/noise.h"

#include <gtest/gtest.h>

#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/radar_series.h"
#include "radarcal/sim/random.h"

namespace radarcal {
namespace {

TEST(RobustSigma, IsTheStandardDeviationOfGaussianValues) {
  Rng rng(7);
  std::vector<double> values;
  for (int i = 0; i < 20000; ++i) values.push_back(2.5 * rng.Normal());
  EXPECT_NEAR(RobustSigma(values), 2.5, 0.04);
}

// Gross outliers far outside the bulk do not move it (the MAD start, then the
// RMS within 3 of those sigmas); at 20% contamination it stays within 8%.
TEST(RobustSigma, IgnoresGrossOutliers) {
  Rng rng(8);
  std::vector<double> values;
  for (int i = 0; i < 20000; ++i) {
    values.push_back(i % 5 == 0 ? rng.Uniform(-200.0, 200.0) : rng.Normal());
  }
  EXPECT_NEAR(RobustSigma(values), 1.0, 0.08);
}

TEST(MixtureSigma, GaussianAndMostlyContaminatedValues) {
  Rng rng(9);
  std::vector<double> clean, contaminated;
  for (int i = 0; i < 20000; ++i) clean.push_back(2.5 * rng.Normal());
  EXPECT_NEAR(MixtureSigma(clean), 2.5, 0.05);
  // 58% contaminated: the share of triples with a clutter sample at 25%.
  for (int i = 0; i < 20000; ++i) {
    contaminated.push_back(rng.Uniform() < 0.58 ? rng.Uniform(-200.0, 200.0)
                                                : rng.Normal());
  }
  EXPECT_NEAR(MixtureSigma(contaminated), 1.0, 0.05);
  EXPECT_GT(RobustSigma(contaminated), 3.0);  // what it replaces fails here
}

TEST(RobustSigma, EdgeCases) {
  EXPECT_TRUE(std::isnan(RobustSigma({})));
  EXPECT_EQ(RobustSigma({0.0, 0.0, 0.0}), 0.0);
}

// A radar tracking a drone on a straight line at 2 Hz: each sample against
// the line through its neighbours gives the noise sigma of range and azimuth.
TEST(NoiseSigmasFor, EstimatesEachRadarsSigmasFromItsOwnSeries) {
  FlightLog log;
  log.network.radars = {{"A", {0, 0, 0}}, {"B", {500, 0, 0}}};
  log.network.radars[1].range_sigma_m = 3.0;  // stated: used as given
  log.network.radars[1].azimuth_sigma_rad = DegToRad(0.7);
  Rng rng(11);
  for (int i = 0; i < 4000; ++i) {
    const double t = 0.5 * i;
    const Eigen::Vector2d p(-800.0 + 5.0 * t, 1200.0 + 1.0 * t);
    for (int r = 0; r < 2; ++r) {
      const Eigen::Vector2d d =
          p - log.network.radars[r].position_enu_m.head<2>();
      Measurement m;
      m.time_s = t + 0.01 * r;
      m.radar = r;
      m.range_m = d.norm() + 1.2 * rng.Normal();
      m.azimuth_rad = std::atan2(d.x(), d.y()) + DegToRad(0.9) * rng.Normal();
      log.measurements.push_back(m);
    }
  }
  const std::vector<NoiseSigmas> sigmas =
      NoiseSigmasFor(log, RadarSeries::FromLog(log));
  EXPECT_TRUE(sigmas[0].estimated);
  EXPECT_NEAR(sigmas[0].range_m, 1.2, 0.05);
  EXPECT_NEAR(RadToDeg(sigmas[0].azimuth_rad), 0.9, 0.04);
  EXPECT_FALSE(sigmas[1].estimated);
  EXPECT_EQ(sigmas[1].range_m, 3.0);
  EXPECT_DOUBLE_EQ(sigmas[1].azimuth_rad, DegToRad(0.7));
}

TEST(NoiseSigmasFor, NoiseFreeDataGetFloorsAndAnEmptyRadarFallbacks) {
  FlightLog log;
  log.network.radars = {{"A", {0, 0, 0}}, {"B", {500, 0, 0}}};
  for (int i = 0; i < 100; ++i) {
    Measurement m;
    m.time_s = i;
    m.radar = 0;
    m.range_m = 1000.0 + 3.0 * i;
    m.azimuth_rad = 0.1 + 0.001 * i;
    log.measurements.push_back(m);
  }
  const std::vector<NoiseSigmas> sigmas =
      NoiseSigmasFor(log, RadarSeries::FromLog(log));
  EXPECT_GT(sigmas[0].range_m, 0.0);
  EXPECT_LE(sigmas[0].range_m, 1e-3);
  EXPECT_GT(sigmas[0].azimuth_rad, 0.0);
  EXPECT_EQ(sigmas[1].range_m, 1.0);  // no data: the documented fallback
  EXPECT_DOUBLE_EQ(sigmas[1].azimuth_rad, DegToRad(1.0));
}

}  // namespace
}  // namespace radarcal
