// CRLB at the truth of a simulated flight.
#include "radarcal/study/simulated_crlb.h"

#include <cmath>

namespace radarcal {
namespace {

// The Fisher information of a location under Student-t noise of scale s and
// nu degrees of freedom is (nu + 1) / ((nu + 3) s^2): the bound is that of
// Gaussian noise of sigma s sqrt((nu + 3) / (nu + 1)). 1 for nu = 0
// (Gaussian).
double StudentTBoundFactor(double dof) {
  return dof > 0.0 ? std::sqrt((dof + 3.0) / (dof + 1.0)) : 1.0;
}

}  // namespace

CrlbResult CrlbAtTruth(const SimulatedFlight& flight, const BatchModel& model) {
  FlightLog clean;
  clean.network = flight.log.network;
  clean.telemetry = flight.log.telemetry;  // a problem's drone log counts too
  for (size_t i = 0; i < flight.log.measurements.size(); ++i) {
    if (!flight.clutter[i])
      clean.measurements.push_back(flight.log.measurements[i]);
  }
  const SimulationTruth& truth = flight.truth;
  std::vector<NoiseSigmas> sigmas;
  BatchState state;
  for (const RadarTruth& r : truth.radars) {
    NoiseSigmas s;
    s.range_m = r.range_sigma_m * StudentTBoundFactor(r.range_noise_dof);
    s.azimuth_rad =
        r.azimuth_sigma_rad * StudentTBoundFactor(r.azimuth_noise_dof);
    s.elevation_rad =
        std::isnan(r.elevation_sigma_rad) ? 1.0 : r.elevation_sigma_rad;
    sigmas.push_back(s);
    state.azimuth_bias_rad.push_back(r.azimuth_bias_rad);
    state.range_bias_m.push_back(r.range_bias_m);
    state.time_offset_s.push_back(r.time_offset_s);
    state.azimuth_terms.push_back(r.Terms());
  }
  KnotGrid grid;
  std::string why;
  if (!BatchGrid(clean, model, &grid, &why))
    return ComputeCrlb(clean, model, sigmas, state);
  for (int k = 0; k < grid.count; ++k) {
    state.knot_positions.push_back(flight.path.Position(grid.Time(k)));
  }
  state.height_m = model.target_height_m.value_or(truth.target_height_m);
  return ComputeCrlb(clean, model, sigmas, state);
}

}  // namespace radarcal
