// Finding the friend drone among every radar's tracks without trusting any
// compass (calibrate --friend=auto). Ranges are bias-free and a radar's bias is
// one constant, so:
// 1. Votes. For two tracks on radars i and j, at common epochs, the point at
//    horizontal range a from i (along i's measured azimuth less an unknown
//    bias b_i) is at B's range rho from j only for
//      b_i = theta_A - beta_ij -+ acos((rho^2 - D^2 - a^2) / (2 a D)),
//    D = |s_i - s_j|, beta_ij the azimuth of s_i - s_j. When A and B are one
//    target, one of the two votes of every epoch sits at the true b_i; the
//    pair "concentrates" when >= pair_share of its epochs vote inside a window
//    of 4 azimuth sigmas. Each radar's bias is the peak of its concentrated
//    pairs' modes, weighted by their epochs (all real targets vote for the
//    same, radar-owned, bias).
// 2. Links. With those biases every detection is a position; two tracks on
//    different radars link when their positions agree over >= min_link_epochs
//    common epochs: mean of |P_A - P_B|^2 / sigma^2 <= link_gate, sigma^2 the
//    sum of both azimuth errors at their ranges plus (5 m)^2; a track that
//    starts on the same radar where another stopped continues it. Groups
//    (union-find) spanning >= 2 radars are targets; the friend is the one with
//    the most detections.
// 3. Test. The batch estimator fits the friend group; every track is tested
//    against that trajectory and the radar's fitted bias: a detection is an
//    inlier when |range residual| <= gate_sigmas range sigmas and |azimuth
//    residual| <= gate_sigmas azimuth sigmas; a track is chosen when
//    >= min_inlier_share of its covered detections are inliers. Once more on
//    the chosen tracks when they differ from the group.
// 4. Rivals. Another group flying at the same time that mostly does not fit
//    the friend but fits a batch trajectory of its own is a second target:
//    with >= ambiguity_ratio of the friend's detections the association is
//    ambiguous (no guess), with >= warn_ratio it warns.
// With a drone log (FlightLog::telemetry) the association is a matching
// against it instead: every track's ranges against the log's positions at its
// clock offset (estimators/telemetry.h), gated at 4 sigmas (range sigma and
// twice the log's), then with each radar's bias from the tracks that matched,
// ranges and azimuths together.
#ifndef RADARCAL_ESTIMATORS_ASSOCIATION_H_
#define RADARCAL_ESTIMATORS_ASSOCIATION_H_

#include <Eigen/Core>
#include <string>

#include "radarcal/core/association.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/batch.h"

namespace radarcal {

struct AssociationOptions {
  // Hints (all optional).
  double window_start_s = kNaN;  // keep detections in [start, end]
  double window_end_s = kNaN;
  bool use_area = false;  // the friend stays within area_radius_m of centre
  Eigen::Vector2d area_centre_enu_m = Eigen::Vector2d::Zero();
  double area_radius_m = 0.0;
  int min_track_detections = 1;  // shorter tracks are rejected
  double min_speed_mps = 0.0;    // a track's median speed outside
  double max_speed_mps = kNaN;   // [min, max] is rejected (NaN: no max)
  // Tests.
  double epoch_step_s = 2.0;               // common epochs of a track pair
  double max_interpolation_gap_s = 4.0;    // a track's value at an epoch
  double default_azimuth_sigma_deg = 1.5;  // when the network states none
  double default_range_sigma_m = 1.5;
  double pair_share = 0.7;
  int min_pair_epochs = 10;
  int min_link_epochs = 5;
  double link_gate = 4.0;
  // A track that starts on the same radar at most max_break_gap_s after
  // another stopped, within max_break_speed_mps of travel (plus 4 sigmas),
  // continues it (a tracker's break): linked too.
  double max_break_gap_s = 10.0;
  double max_break_speed_mps = 30.0;
  // A second self-consistent target flying at the same time with at least
  // ambiguity_ratio of the friend's detections makes the association
  // ambiguous (exit 3); with at least warn_ratio, a warning. A calibration
  // flight is the longest track of the scene; a second drone crossing, a
  // bird or a car is seen for less.
  double ambiguity_ratio = 0.7;
  double warn_ratio = 0.25;
  double gate_sigmas = 4.0;
  double min_inlier_share = 0.8;
  double min_coverage = 0.5;
  BatchOptions batch;  // the friend trajectory's fit

  bool Check(std::string* why) const;
};

// Assesses every track of `log` (rows without a track_id fail the call).
Association AssociateFriend(const FlightLog& log,
                            const AssociationOptions& options);

// The log with only the chosen tracks' rows (and its drone log).
FlightLog FriendRows(const FlightLog& log, const Association& association);

}  // namespace radarcal

#endif  // RADARCAL_ESTIMATORS_ASSOCIATION_H_
