// The outcome of associating every radar's tracks with the friend drone
// (estimators/association.h): per track the decision, its reason and the test
// statistics (association.json).
#ifndef RADARCAL_CORE_ASSOCIATION_H_
#define RADARCAL_CORE_ASSOCIATION_H_

#include <string>
#include <vector>

#include "radarcal/core/types.h"

namespace radarcal {

// One track: the rows of one (radar, track_id).
struct TrackAssessment {
  int radar = -1;  // index into Network::radars
  std::string track_id;
  double first_s = 0.0;  // time span of its detections (after the hints)
  double last_s = 0.0;
  int detections = 0;
  bool chosen = false;
  // Why it was rejected ("" when chosen): "time window", "too short",
  // "outside area", "speed", "range misfit", "azimuth misfit",
  // "not covered", "other target".
  std::string reason;
  // Median speed from the radar's own (range, azimuth) over ~10 s steps
  // (a rotation of the azimuths does not change it); NaN when too short.
  double speed_mps = kNaN;
  int component = -1;  // the linked group of tracks it fell into (-1: none)
  // Against the fitted friend trajectory (NaN when not tested): share of its
  // detections at times the trajectory covers, the share of those inside the
  // gates, the median |whitened range residual|, and the mean azimuth
  // residual after the radar's fitted bias with its z-score.
  double coverage = kNaN;
  double inlier_share = kNaN;
  double median_abs_range_z = kNaN;
  double mean_azimuth_residual_rad = kNaN;
  double azimuth_offset_z = kNaN;
};

enum class AssociationStatus { kOk, kAmbiguous, kFailed };

struct Association {
  AssociationStatus status = AssociationStatus::kFailed;
  std::string message;
  std::vector<TrackAssessment> tracks;
  // Per radar (network order): the compass-free first estimate of the bias
  // from the track-pair votes (NaN: none), the detections kept and all its
  // detections.
  std::vector<double> vote_bias_rad;
  std::vector<int> kept;
  std::vector<int> total;
  // Linked groups spanning >= 2 radars, largest first: their detections.
  std::vector<int> component_detections;
  std::vector<std::string> warnings;
  std::vector<bool> row_chosen;  // per row of the log: a chosen track's row

  bool ok() const { return status == AssociationStatus::kOk; }
};

}  // namespace radarcal

#endif  // RADARCAL_CORE_ASSOCIATION_H_
