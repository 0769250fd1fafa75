// Expected bound of a route: noise-free detections at the nominal scan rates,
// their batch-model information reduced onto the biases.
#include "radarcal/plan/expected_bound.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/estimators/crlb.h"

namespace radarcal {
namespace {

// E[x^2] of a distribution; uniform [a, b]: (a^2 + ab + b^2) / 3, normal:
// mean^2 + sigma^2.
double MeanSquare(const Distribution& d) {
  const std::vector<double>& v = d.values;
  switch (d.kind) {
    case Distribution::Kind::kFixed:
      return v[0] * v[0];
    case Distribution::Kind::kChoice: {
      double sum = 0.0;
      for (double x : v) sum += x * x;
      return sum / static_cast<double>(v.size());
    }
    case Distribution::Kind::kUniform:
      return (v[0] * v[0] + v[0] * v[1] + v[1] * v[1]) / 3.0;
    case Distribution::Kind::kNormal:
      return v[0] * v[0] + v[1] * v[1];
  }
  return v[0] * v[0];
}

// E[1 / x] of a positive distribution; uniform [a, b]: ln(b / a) / (b - a);
// normal: 1 / mean (a rate's spread is small against its mean, or the problem
// is not one a bound can be planned for).
double MeanInverse(const Distribution& d) {
  const std::vector<double>& v = d.values;
  switch (d.kind) {
    case Distribution::Kind::kChoice: {
      double sum = 0.0;
      for (double x : v) sum += 1.0 / x;
      return sum / static_cast<double>(v.size());
    }
    case Distribution::Kind::kUniform:
      return v[1] > v[0] ? std::log(v[1] / v[0]) / (v[1] - v[0]) : 1.0 / v[0];
    case Distribution::Kind::kFixed:
    case Distribution::Kind::kNormal:
      return 1.0 / v[0];
  }
  return 1.0 / v[0];
}

}  // namespace

bool InCoverage(const RadarSite& site, const NominalRadar& nominal,
                const Eigen::Vector3d& position_enu_m) {
  return nominal.detection_range_m <= 0.0 ||
         (position_enu_m - site.position_enu_m).norm() <=
             nominal.detection_range_m;
}

FlightLog ExpectedLog(const Network& network,
                      const std::vector<NominalRadar>& nominal,
                      const FlightPath& path) {
  FlightLog log;
  log.network = network;
  const double duration = path.duration_s();
  for (size_t r = 0; r < network.radars.size(); ++r) {
    const RadarSite& site = network.radars[r];
    const double interval_s = 1.0 / nominal[r].scan_rate_hz;
    for (long scan = 0;; ++scan) {
      const double time = (static_cast<double>(scan) + 0.5) * interval_s;
      if (time > duration) break;
      const Eigen::Vector3d position = path.Position(time);
      if (!InCoverage(site, nominal[r], position)) continue;
      const Eigen::Vector3d v = position - site.position_enu_m;
      Measurement m;
      m.time_s = time;
      m.radar = static_cast<int>(r);
      m.range_m = std::max(v.norm(), 0.1);
      m.azimuth_rad = WrapToTwoPi(std::atan2(v.x(), v.y()));
      log.measurements.push_back(m);
    }
  }
  std::stable_sort(log.measurements.begin(), log.measurements.end(),
                   [](const Measurement& a, const Measurement& b) {
                     return a.time_s < b.time_s;
                   });
  return log;
}

ExpectedBound ComputeExpectedBound(const Network& network,
                                   const std::vector<NominalRadar>& nominal,
                                   const FlightPath& path,
                                   const BatchModel& model) {
  const int num_radars = static_cast<int>(network.radars.size());
  ExpectedBound bound;
  bound.flight_s = path.duration_s();
  bound.radars.resize(num_radars);
  const FlightLog log = ExpectedLog(network, nominal, path);
  const std::vector<int> counts = log.CountPerRadar();
  std::vector<NoiseSigmas> sigmas(num_radars);
  BatchState state;
  for (int r = 0; r < num_radars; ++r) {
    ExpectedRadarBound& b = bound.radars[r];
    b.detections = counts[r];
    b.coverage_s = counts[r] / nominal[r].scan_rate_hz;
    if (counts[r] > 0)
      b.floor_rad = nominal[r].azimuth_sigma_rad / std::sqrt(counts[r]);
    sigmas[r].range_m = nominal[r].range_sigma_m;
    sigmas[r].azimuth_rad = nominal[r].azimuth_sigma_rad;
    state.azimuth_bias_rad.push_back(0.0);
    state.range_bias_m.push_back(0.0);
    state.time_offset_s.push_back(0.0);
  }
  KnotGrid grid;
  std::string why;
  if (log.RadarsSeen() < 2 || !BatchGrid(log, model, &grid, &why)) {
    bound.singular = true;
    return bound;
  }
  for (int k = 0; k < grid.count; ++k)
    state.knot_positions.push_back(path.Position(grid.Time(k)));
  state.height_m = model.target_height_m.value_or(path.mean_height_m());
  const CrlbResult crlb = ComputeCrlb(log, model, sigmas, state);
  bound.singular = crlb.singular;
  for (int r = 0; r < num_radars; ++r)
    bound.radars[r].azimuth_bias_sigma_rad = crlb.azimuth_bias_sigma_rad[r];
  return bound;
}

std::vector<NominalRadar> NominalFromProblem(const Problem& problem) {
  std::vector<NominalRadar> nominal;
  for (const ProblemRadar& radar : problem.radars) {
    const SensorModel& s = radar.sensor;
    NominalRadar n;
    n.range_sigma_m = std::sqrt(MeanSquare(s.range_sigma_m));
    n.azimuth_sigma_rad = DegToRad(std::sqrt(MeanSquare(s.azimuth_sigma_deg)));
    n.scan_rate_hz = 1.0 / MeanInverse(s.scan_rate_hz);
    n.detection_range_m = problem.faults.detection_range_m;
    nominal.push_back(n);
  }
  return nominal;
}

Network NetworkOfProblem(const Problem& problem) {
  Network network;
  network.origin = problem.origin;
  for (const ProblemRadar& radar : problem.radars) {
    RadarSite site;
    site.id = radar.id;
    site.position_enu_m = radar.position_enu_m;
    network.radars.push_back(site);
  }
  return network;
}

}  // namespace radarcal
