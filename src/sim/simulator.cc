// Scan-by-scan simulation of every radar of a problem along the drone's path.
#include "radarcal/sim/simulator.h"

#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"

namespace radarcal {
namespace {

// The random numbers of one scan, always drawn in this order.
struct ScanDraws {
  double range_noise, azimuth_noise, elevation_noise;
  double detection, clutter, clutter_range, clutter_azimuth;
};

ScanDraws DrawScan(Rng* rng) {
  ScanDraws d;
  d.range_noise = rng->Normal();
  d.azimuth_noise = rng->Normal();
  d.elevation_noise = rng->Normal();
  d.detection = rng->Uniform();
  d.clutter = rng->Uniform();
  d.clutter_range = rng->Uniform(-1.0, 1.0);
  d.clutter_azimuth = rng->Uniform(-1.0, 1.0);
  return d;
}

RadarTruth DrawRadar(const ProblemRadar& radar, Rng* rng) {
  const SensorModel& s = radar.sensor;
  RadarTruth t;
  t.id = radar.id;
  t.range_sigma_m = s.range_sigma_m.Draw(rng);
  t.azimuth_sigma_rad = DegToRad(s.azimuth_sigma_deg.Draw(rng));
  const double elevation_sigma_rad = DegToRad(s.elevation_sigma_deg.Draw(rng));
  t.elevation_sigma_rad = s.measures_elevation ? elevation_sigma_rad : kNaN;
  t.scan_rate_hz = s.scan_rate_hz.Draw(rng);
  t.azimuth_bias_rad = WrapToPi(DegToRad(s.azimuth_bias_deg.Draw(rng)));
  t.time_offset_s = s.time_offset_s.Draw(rng);
  t.range_bias_m = s.range_bias_m.Draw(rng);
  t.scan_phase_s = rng->Uniform() / t.scan_rate_hz;
  return t;
}

}  // namespace

bool Simulate(const Problem& problem, std::uint64_t seed,
              const SimulateOptions& options, SimulatedFlight* flight,
              std::string* error) {
  *flight = SimulatedFlight();
  if (!FlightPath::FromRoute(problem.route, &flight->path, error)) return false;
  const FlightPath& path = flight->path;
  const FaultModel& faults = problem.faults;
  const double duration = path.duration_s();

  SimulationTruth& truth = flight->truth;
  truth.problem = problem.name;
  truth.seed = seed;
  truth.target_height_m = path.mean_height_m();
  truth.flight_duration_s = duration;
  Network& network = flight->log.network;
  network.origin = problem.origin;
  std::vector<Measurement>& measurements = flight->log.measurements;
  std::vector<std::pair<Measurement, bool>> rows;  // detection, is clutter

  for (size_t i = 0; i < problem.radars.size(); ++i) {
    const ProblemRadar& radar = problem.radars[i];
    Rng rng(DeriveSeed(seed, i + 1));  // one stream per radar
    const RadarTruth t = DrawRadar(radar, &rng);
    truth.radars.push_back(t);
    RadarSite site;
    site.id = radar.id;
    site.position_enu_m = radar.position_enu_m;
    if (options.write_sigmas) {
      site.range_sigma_m = t.range_sigma_m;
      site.azimuth_sigma_rad = t.azimuth_sigma_rad;
      site.elevation_sigma_rad = t.elevation_sigma_rad;
    }
    network.radars.push_back(site);

    for (long scan = 0;; ++scan) {
      const double time =
          t.scan_phase_s + static_cast<double>(scan) / t.scan_rate_hz;
      if (time > duration) break;
      const ScanDraws d = DrawScan(&rng);
      const Eigen::Vector3d relative =
          path.Position(time) - radar.position_enu_m;
      const double slant_m = relative.norm();
      const double horizontal_m = relative.head<2>().norm();
      // Faults that lose the drone.
      if (faults.detection_range_m > 0.0 && slant_m > faults.detection_range_m)
        continue;
      if (faults.min_radial_speed_mps > 0.0) {
        const double radial_mps = path.Velocity(time).dot(relative) / slant_m;
        if (std::abs(radial_mps) < faults.min_radial_speed_mps) continue;
      }
      if (d.detection >= faults.detection_probability) continue;

      Measurement m;
      m.time_s = time + t.time_offset_s;
      m.radar = static_cast<int>(i);
      m.range_m = slant_m + t.range_bias_m + t.range_sigma_m * d.range_noise;
      double azimuth_rad = std::atan2(relative.x(), relative.y()) +
                           t.azimuth_bias_rad +
                           t.azimuth_sigma_rad * d.azimuth_noise;
      if (radar.sensor.measures_elevation) {
        m.elevation_rad = std::atan2(relative.z(), horizontal_m) +
                          t.elevation_sigma_rad * d.elevation_noise;
      }
      const bool clutter = d.clutter < faults.clutter_rate;
      if (clutter) {
        m.range_m += faults.clutter_range_m * d.clutter_range;
        azimuth_rad += DegToRad(faults.clutter_azimuth_deg) * d.clutter_azimuth;
      }
      m.range_m = std::max(m.range_m, 0.1);  // a radar never reports range <= 0
      m.azimuth_rad = WrapToTwoPi(azimuth_rad);
      rows.emplace_back(m, clutter);
    }
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.first.time_s < b.first.time_s;
  });
  for (const auto& [m, clutter] : rows) {
    measurements.push_back(m);
    flight->clutter.push_back(clutter);
  }
  return true;
}

std::vector<TrajectorySample> SampleTruePath(const FlightPath& path,
                                             double step_s) {
  std::vector<TrajectorySample> samples;
  const double duration = path.duration_s();
  for (long k = 0;; ++k) {
    const double time = std::min(static_cast<double>(k) * step_s, duration);
    samples.push_back({time, path.Position(time)});
    if (time >= duration) break;
  }
  return samples;
}

}  // namespace radarcal
