// Noise sigmas for whitening. When network.json gives a radar's sigmas they are
// used; otherwise they are estimated from that radar's own time series,
// independently of any fit: each sample is compared with the straight line
// through its two neighbours,
//   e_i = (x_i - ((1 - w) x_{i-1} + w x_{i+1})) / sqrt(1 + (1 - w)^2 + w^2),
// which has the noise's sigma when the path is locally straight, and a robust
// scale (MAD, then the RMS within 3 MAD-sigmas) discards turns and clutter.
#ifndef RADARCAL_ESTIMATORS_NOISE_H_
#define RADARCAL_ESTIMATORS_NOISE_H_

#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"
#include "radarcal/estimators/radar_series.h"

namespace radarcal {

// Robust standard deviation of zero-mean values: 1.4826 MAD, refined by the RMS
// of the values within 3 of those sigmas (corrected for the truncation). NaN
// when empty.
double RobustSigma(std::vector<double> values);

// Half the length of the shortest interval that holds half of `values` (at
// least one), and its centre: a location and scale that up to half the values,
// wherever they lie, do not move. For a normal sample the half-length is 0.674
// sigma.
void ShortestHalf(std::vector<double> values, double* centre,
                  double* half_length);

// The sigma of the Gaussian part of `values` modelled as a mixture of N(0,
// sigma^2) and a uniform share over their range, fitted by EM from
// RobustSigma (or the shortest half, if narrower). Unlike RobustSigma it stays
// unbiased when most values are contaminated (as a fit-free residual is when
// any of its three samples is clutter); NaN without values.
double MixtureSigma(const std::vector<double>& values);

// Sigmas for every radar of the log's network, indexed like network.radars.
// Estimated sigmas are floored (1 mm, 1e-4 deg) so noise-free data still whiten
// finitely.
// `series` is RadarSeries::FromLog(log).
std::vector<NoiseSigmas> NoiseSigmasFor(const FlightLog& log,
                                        const std::vector<RadarSeries>& series);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_NOISE_H_
