// A problem file (problems/*.json) describes one simulated scenario completely:
// the radars, the route, the sensor model drawn per run and per radar, and the
// faults. The format is documented in problems/README.md.
#ifndef RADARCAL_SIM_PROBLEM_H_
#define RADARCAL_SIM_PROBLEM_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "radarcal/core/geodesy.h"
#include "radarcal/core/types.h"
#include "radarcal/sim/random.h"
#include "radarcal/sim/route.h"
#include "radarcal/sim/scene.h"
#include "radarcal/sim/telemetry_sim.h"

namespace radarcal {

// A scalar drawn once per run and radar. JSON: a number (fixed), {"choice":
// [..]},
// {"uniform": [low, high]} or {"normal": [mean, sigma]}.
struct Distribution {
  enum class Kind { kFixed, kChoice, kUniform, kNormal };
  Kind kind = Kind::kFixed;
  std::vector<double> values = {
      0.0};  // fixed: {v}; choice: options; uniform: {lo, hi}

  static Distribution Fixed(double value) { return {Kind::kFixed, {value}}; }
  // One draw; always consumes two uniforms of `rng` (runs pair across
  // problems).
  double Draw(Rng* rng) const;
  // Smallest and largest value a draw can take (normal: mean -+ 5 sigma).
  double Min() const;
  double Max() const;
  // "uniform[-15, 15]", "choice{0.6, 0.8}", "1.5".
  std::string Describe() const;
};

// How one radar measures; drawn per run and per radar.
struct SensorModel {
  bool measures_elevation = false;  // 3D radar
  Distribution range_sigma_m = Distribution::Fixed(1.0);
  Distribution azimuth_sigma_deg = Distribution::Fixed(1.0);
  // 3D radars only.
  Distribution elevation_sigma_deg = Distribution::Fixed(1.0);
  Distribution scan_rate_hz = Distribution::Fixed(1.0);
  // The constant north error.
  Distribution azimuth_bias_deg = Distribution::Fixed(0.0);
  Distribution time_offset_s = Distribution::Fixed(0.0);  // fault: clock offset
  Distribution range_bias_m = Distribution::Fixed(0.0);   // fault: range bias
  // Deviations from the estimators' model, all off by default. They draw from
  // the radar's second stream (problems/README.md), in this order.
  double azimuth_noise_dof = 0.0;  // Student-t azimuth noise; 0: Gaussian
  double range_noise_dof = 0.0;    // Student-t range noise; 0: Gaussian
  Distribution azimuth_harmonic1_cos_deg = Distribution::Fixed(0.0);
  Distribution azimuth_harmonic1_sin_deg = Distribution::Fixed(0.0);
  Distribution azimuth_harmonic2_cos_deg = Distribution::Fixed(0.0);
  Distribution azimuth_harmonic2_sin_deg = Distribution::Fixed(0.0);
  Distribution azimuth_range_slope_deg_per_km = Distribution::Fixed(0.0);
  Distribution tilt_deg = Distribution::Fixed(0.0);  // levelling error
  // Azimuth the up axis leans toward.
  Distribution tilt_direction_deg = Distribution::Fixed(0.0);
};

// Faults that act on the detections; each is off by default.
struct FaultModel {
  double detection_range_m = 0.0;  // 0: unlimited
  // Below it the radar loses the drone; 0: off.
  double min_radial_speed_mps = 0.0;
  double detection_probability = 1.0;  // per scan
  double clutter_rate = 0.0;     // share of detections replaced by outliers
  double clutter_range_m = 0.0;  // outlier range error, uniform in -+ this
  // Outlier azimuth error, uniform in -+ this.
  double clutter_azimuth_deg = 0.0;
  // network.json states sigmas = drawn sigmas * this (a wrong statement).
  std::optional<double> stated_sigma_scale;
};

struct ProblemRadar {
  std::string id;
  Eigen::Vector3d position_enu_m = Eigen::Vector3d::Zero();
  // ENU up of the ground at the radar (NaN: not stated in network.json).
  double ground_up_m = kNaN;
  // The problem's model with this radar's overrides applied.
  SensorModel sensor;
};

struct Problem {
  std::string name;
  std::string description;
  std::optional<GeodeticPoint> origin;
  std::vector<ProblemRadar> radars;
  Route route;
  FaultModel faults;
  Scene scene;  // other targets, false tracks, track breaks; off by default
  // The drone's own GNSS log (FlightLog::telemetry), simulated with the
  // flight; none by default. With one, a network of 1 radar is a problem.
  std::optional<TelemetrySimOptions> drone_log;
};

class JsonFields;

// Reads a route object (the keys of a problem's "route") through `f`; also
// used for the routes of a scene's targets.
void ReadRouteFields(JsonFields* f, Route* route);

// Reads and validates a problem file; errors read "path:/json/pointer: reason".
bool ReadProblem(const std::string& path, Problem* problem, std::string* error);
// ReadProblem on the text of a problem file; `name` stands for the path in
// messages.
bool ParseProblem(std::string text, const std::string& name, Problem* problem,
                  std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_SIM_PROBLEM_H_
