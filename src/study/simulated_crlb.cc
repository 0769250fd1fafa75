// CRLB at the truth of a simulated flight.
#include "radarcal/study/simulated_crlb.h"

namespace radarcal {

CrlbResult CrlbAtTruth(const SimulatedFlight& flight, const BatchModel& model) {
  FlightLog clean;
  clean.network = flight.log.network;
  for (size_t i = 0; i < flight.log.measurements.size(); ++i) {
    if (!flight.clutter[i])
      clean.measurements.push_back(flight.log.measurements[i]);
  }
  const SimulationTruth& truth = flight.truth;
  std::vector<NoiseSigmas> sigmas;
  BatchState state;
  for (const RadarTruth& r : truth.radars) {
    NoiseSigmas s;
    s.range_m = r.range_sigma_m;
    s.azimuth_rad = r.azimuth_sigma_rad;
    s.elevation_rad =
        std::isnan(r.elevation_sigma_rad) ? 1.0 : r.elevation_sigma_rad;
    sigmas.push_back(s);
    state.azimuth_bias_rad.push_back(r.azimuth_bias_rad);
    state.range_bias_m.push_back(r.range_bias_m);
    state.time_offset_s.push_back(r.time_offset_s);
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
