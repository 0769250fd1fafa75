// The noise sigmas one radar's residuals are whitened with (shared by the
// problem building and the cost functions, which read them at every
// evaluation).
#ifndef RADARCAL_ESTIMATORS_NOISE_SIGMAS_H_
#define RADARCAL_ESTIMATORS_NOISE_SIGMAS_H_

namespace radarcal {

struct NoiseSigmas {
  double range_m = 1.0;
  double azimuth_rad = 0.0174533;
  double elevation_rad = 0.0174533;
  // True when taken from the data, not the network file.
  bool estimated = false;
};

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_NOISE_SIGMAS_H_
