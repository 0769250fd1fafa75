// Scan-by-scan simulation of every radar of a problem along the drone's path.
#include "radarcal/sim/simulator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "radarcal/core/angles.h"
#include "radarcal/core/azimuth_model.h"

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

// The draws added since the first problems for one scan, from a generator of
// its own seeded by (the radar's scan stream, the scan index) alone: a draw
// added here later, or a chi-square variate's rejection sampler (a variable
// number of draws), never moves any other scan's numbers. In this order:
struct ExtraScanDraws {
  std::uint64_t azimuth_chi_square_seed, range_chi_square_seed;
};

ExtraScanDraws DrawExtraScan(std::uint64_t scan_stream_seed, long scan) {
  Rng rng(DeriveSeed(scan_stream_seed, static_cast<std::uint64_t>(scan)));
  ExtraScanDraws d;
  d.azimuth_chi_square_seed = rng.NextBits();
  d.range_chi_square_seed = rng.NextBits();
  return d;
}

// 1 / sqrt(V / dof) with V ~ chi-square(dof) from `seed`: multiplying a
// standard normal by it gives a Student-t variate; 1 for dof 0 (Gaussian).
double StudentTFactor(double dof, std::uint64_t seed) {
  if (dof <= 0.0) return 1.0;
  Rng rng(seed);
  return 1.0 / std::sqrt(rng.ChiSquare(dof) / dof);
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

// The per-radar draws of the second stream, in the documented order.
void DrawRadarExtras(const ProblemRadar& radar, Rng* rng, RadarTruth* t) {
  const SensorModel& s = radar.sensor;
  t->azimuth_noise_dof = s.azimuth_noise_dof;
  t->range_noise_dof = s.range_noise_dof;
  t->azimuth_harmonic1_cos_rad =
      DegToRad(s.azimuth_harmonic1_cos_deg.Draw(rng));
  t->azimuth_harmonic1_sin_rad =
      DegToRad(s.azimuth_harmonic1_sin_deg.Draw(rng));
  t->azimuth_harmonic2_cos_rad =
      DegToRad(s.azimuth_harmonic2_cos_deg.Draw(rng));
  t->azimuth_harmonic2_sin_rad =
      DegToRad(s.azimuth_harmonic2_sin_deg.Draw(rng));
  t->azimuth_range_slope_rad_per_m =
      DegToRad(s.azimuth_range_slope_deg_per_km.Draw(rng)) / 1000.0;
  t->tilt_rad = DegToRad(s.tilt_deg.Draw(rng));
  t->tilt_direction_rad = WrapToPi(DegToRad(s.tilt_direction_deg.Draw(rng)));
}

// The bearing- and range-dependent azimuth error (core/azimuth_model.h, the
// terms --azimuth_model fits).
double AzimuthDistortionRad(const RadarTruth& t, double bearing_rad,
                            double slant_m) {
  return AzimuthDistortion(t.Terms(), bearing_rad, slant_m);
}

}  // namespace

void TiltedAzimuthElevation(const Eigen::Vector3d& line_of_sight_enu,
                            double tilt_rad, double tilt_direction_rad,
                            double* azimuth_rad, double* elevation_rad) {
  // The estimator's geometry (core/azimuth_model.h), with the lean as the
  // vector the batch fits.
  const double v[3] = {line_of_sight_enu.x(), line_of_sight_enu.y(),
                       line_of_sight_enu.z()};
  TiltedAzimuthElevation(tilt_rad * std::sin(tilt_direction_rad),
                         tilt_rad * std::cos(tilt_direction_rad), v,
                         azimuth_rad, elevation_rad);
}

namespace {

// What network.json states of a radar: its position and, when the oracle
// option or the problem's (wrong) statement asks for them, its sigmas.
RadarSite StatedSite(const ProblemRadar& radar, const RadarTruth& t,
                     const FaultModel& faults, const SimulateOptions& options) {
  RadarSite site;
  site.id = radar.id;
  site.position_enu_m = radar.position_enu_m;
  site.ground_up_m = radar.ground_up_m;
  // The oracle option wins over a problem's wrong statement.
  const double stated_scale =
      options.write_sigmas ? 1.0 : faults.stated_sigma_scale.value_or(kNaN);
  if (!std::isnan(stated_scale)) {
    site.range_sigma_m = t.range_sigma_m * stated_scale;
    site.azimuth_sigma_rad = t.azimuth_sigma_rad * stated_scale;
    site.elevation_sigma_rad = t.elevation_sigma_rad * stated_scale;
  }
  return site;
}

// False when a fault loses the drone in this scan: out of range, too slow
// radially, or a missed detection.
bool Detected(const FlightPath& path, const FaultModel& faults, double time,
              const Eigen::Vector3d& relative, const ScanDraws& d) {
  const double slant_m = relative.norm();
  if (faults.detection_range_m > 0.0 && slant_m > faults.detection_range_m)
    return false;
  if (faults.min_radial_speed_mps > 0.0) {
    const double radial_mps = path.Velocity(time).dot(relative) / slant_m;
    if (std::abs(radial_mps) < faults.min_radial_speed_mps) return false;
  }
  return d.detection < faults.detection_probability;
}

// The radar's report of the drone at `relative` (ENU, from the radar) at
// true time `time`; *clutter when the scan's draw replaced it by an outlier.
Measurement MeasureScan(const ProblemRadar& radar, const RadarTruth& t,
                        const FaultModel& faults, double time,
                        const Eigen::Vector3d& relative, const ScanDraws& d,
                        const ExtraScanDraws& e, bool* clutter) {
  const double slant_m = relative.norm();
  Measurement m;
  m.time_s = time + t.time_offset_s;
  // Student-t noise scales the same normal draws, so it keeps their signs.
  const double range_t =
      StudentTFactor(t.range_noise_dof, e.range_chi_square_seed);
  const double azimuth_t =
      StudentTFactor(t.azimuth_noise_dof, e.azimuth_chi_square_seed);
  m.range_m =
      slant_m + t.range_bias_m + t.range_sigma_m * d.range_noise * range_t;
  double antenna_azimuth_rad = 0.0, antenna_elevation_rad = 0.0;
  TiltedAzimuthElevation(relative, t.tilt_rad, t.tilt_direction_rad,
                         &antenna_azimuth_rad, &antenna_elevation_rad);
  double azimuth_rad =
      antenna_azimuth_rad + t.azimuth_bias_rad +
      t.azimuth_sigma_rad * d.azimuth_noise * azimuth_t +
      AzimuthDistortionRad(t, std::atan2(relative.x(), relative.y()), slant_m);
  if (radar.sensor.measures_elevation) {
    m.elevation_rad =
        antenna_elevation_rad + t.elevation_sigma_rad * d.elevation_noise;
  }
  *clutter = d.clutter < faults.clutter_rate;
  if (*clutter) {
    m.range_m += faults.clutter_range_m * d.clutter_range;
    azimuth_rad += DegToRad(faults.clutter_azimuth_deg) * d.clutter_azimuth;
  }
  m.range_m = std::max(m.range_m, 0.1);  // a radar never reports range <= 0
  m.azimuth_rad = WrapToTwoPi(azimuth_rad);
  return m;
}

// Every scan of radar `index` over the flight, appended to `rows` as
// (detection, is clutter). `rng` is the radar's first stream.
void ScanRadar(const ProblemRadar& radar, int index, const RadarTruth& t,
               std::uint64_t scan_stream_seed, const FlightPath& path,
               const FaultModel& faults, Rng* rng,
               std::vector<std::pair<Measurement, bool>>* rows) {
  const double duration = path.duration_s();
  for (long scan = 0;; ++scan) {
    const double time =
        t.scan_phase_s + static_cast<double>(scan) / t.scan_rate_hz;
    if (time > duration) break;
    const ScanDraws d = DrawScan(rng);
    const ExtraScanDraws e = DrawExtraScan(scan_stream_seed, scan);
    const Eigen::Vector3d relative = path.Position(time) - radar.position_enu_m;
    if (!Detected(path, faults, time, relative, d)) continue;
    bool clutter = false;
    Measurement m =
        MeasureScan(radar, t, faults, time, relative, d, e, &clutter);
    m.radar = index;
    rows->emplace_back(m, clutter);
  }
}

}  // namespace

void ScanTarget(const ProblemRadar& radar, int index, const RadarTruth& truth,
                const FlightPath& path, double start_s, double flight_end_s,
                const FaultModel& faults, std::uint64_t stream_seed,
                std::vector<Measurement>* rows) {
  Rng rng(stream_seed);
  const std::uint64_t extra_seed = DeriveSeed(stream_seed, 1);
  const double end_s = std::min(start_s + path.duration_s(), flight_end_s);
  const long first =
      std::max(0L, static_cast<long>(std::ceil((start_s - truth.scan_phase_s) *
                                               truth.scan_rate_hz)));
  for (long scan = first;; ++scan) {
    const double time =
        truth.scan_phase_s + static_cast<double>(scan) / truth.scan_rate_hz;
    if (time > end_s) break;
    const ScanDraws d = DrawScan(&rng);
    const ExtraScanDraws e = DrawExtraScan(extra_seed, scan);
    const double own_time = std::max(time - start_s, 0.0);
    const Eigen::Vector3d relative =
        path.Position(own_time) - radar.position_enu_m;
    if (!Detected(path, faults, own_time, relative, d)) continue;
    bool clutter = false;
    Measurement m =
        MeasureScan(radar, truth, faults, time, relative, d, e, &clutter);
    m.radar = index;
    rows->push_back(m);
  }
}

bool Simulate(const Problem& problem, std::uint64_t seed,
              const SimulateOptions& options, SimulatedFlight* flight,
              std::string* error) {
  *flight = SimulatedFlight();
  if (!FlightPath::FromRoute(problem.route, &flight->path, error)) return false;
  const FlightPath& path = flight->path;
  const FaultModel& faults = problem.faults;

  SimulationTruth& truth = flight->truth;
  truth.problem = problem.name;
  truth.seed = seed;
  truth.target_height_m = path.mean_height_m();
  if (!options.write_sigmas && faults.stated_sigma_scale) {
    truth.stated_sigma_scale = *faults.stated_sigma_scale;
  }
  truth.flight_duration_s = path.duration_s();
  Network& network = flight->log.network;
  network.origin = problem.origin;
  std::vector<std::pair<Measurement, bool>> rows;  // detection, is clutter

  for (size_t i = 0; i < problem.radars.size(); ++i) {
    const ProblemRadar& radar = problem.radars[i];
    // One stream per radar, fixed since the first problems; everything added
    // later draws from a second one, so the first keeps its numbers.
    Rng rng(DeriveSeed(seed, i + 1));
    Rng extra_rng(DeriveSeed(seed, kSecondStreamOffset + i + 1));
    const std::uint64_t scan_stream_seed =
        DeriveSeed(seed, kScanStreamOffset + i + 1);
    RadarTruth t = DrawRadar(radar, &rng);
    DrawRadarExtras(radar, &extra_rng, &t);
    truth.radars.push_back(t);
    network.radars.push_back(StatedSite(radar, t, faults, options));
    ScanRadar(radar, static_cast<int>(i), t, scan_stream_seed, path, faults,
              &rng, &rows);
  }
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.first.time_s < b.first.time_s;
  });
  for (const auto& [m, clutter] : rows) {
    flight->log.measurements.push_back(m);
    flight->clutter.push_back(clutter);
  }
  if (problem.scene.enabled) AddScene(problem, seed, flight);
  if (problem.drone_log)
    flight->log.telemetry = SimulateTelemetry(path, seed, *problem.drone_log);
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
