// Each radar's measurements as a mixture of inliers and clutter: inliers with
// Gaussian noise of the radar's sigmas, clutter spread uniformly over a window
// of half-widths (range, azimuth, elevation) around the track, with a share e.
// The share, the window and the inlier azimuth sigma are fitted by
// expectation-maximisation on the residuals of a fit; the batch estimator then
// refits with each radar's MixtureLoss, which makes it the maximum-likelihood
// estimator under contamination.
#ifndef RADARCAL_ESTIMATORS_CLUTTER_MIXTURE_H_
#define RADARCAL_ESTIMATORS_CLUTTER_MIXTURE_H_

#include <vector>

#include "radarcal/core/types.h"
#include "radarcal/estimators/batch_model.h"
#include "radarcal/estimators/robust_loss.h"

namespace radarcal {

struct ClutterMixture {
  double clutter_share = 0.0;  // e
  // Half-widths of the clutter window (NaN for a channel a radar lacks).
  double range_spread_m = kNaN;
  double azimuth_spread_rad = kNaN;
  double elevation_spread_rad = kNaN;
  // The inliers' mean azimuth residual: ~0 at the fit's solution; at a
  // starting point, how far each bias still has to move.
  double azimuth_offset_rad = 0.0;
  int iterations = 0;  // EM iterations to convergence

  // k of MixtureLoss for these sigmas: prod sqrt(2 pi) sigma / (2 spread).
  double ClutterLevel(const NoiseSigmas& sigma) const;
};

// The largest change a fit made over the radars.
struct MixtureChange {
  double sigma = 0.0;  // of an azimuth sigma, relative
  double share = 0.0;  // of a clutter share, absolute
};

// Fits each radar's mixture by EM on `residuals` (the measurements' residuals
// at a fit; excluded rows skipped), starting from `mixtures` when it holds one
// per radar. Azimuth sigmas are refitted as the inliers' scale (the given ones
// are the starting point).
MixtureChange FitClutterMixtures(const std::vector<ResidualRecord>& residuals,
                                 std::vector<NoiseSigmas>* sigmas,
                                 std::vector<ClutterMixture>* mixtures);

// The radar's loss for its fitted mixture.
void SetMixtureLoss(const ClutterMixture& mixture, const NoiseSigmas& sigma,
                    MixtureLoss* loss);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_CLUTTER_MIXTURE_H_
