// The shortest calibration flight that reaches a target bound for every radar.
//
// Coverage: a grid of candidate points at the flight height, each with the set
// of radars that detect a drone there (keep-out areas removed). Clusters: a
// greedy cover picks the point whose radars include most radars not yet
// covered (ties: more radars, then the point deepest inside their common
// coverage) until every radar is in a cluster of 2 or more; one cluster when
// the network has a common coverage. Pattern per cluster, from its centre:
// with 3 or more directions a petal (a thin triangle out to a tip and back)
// towards each radar, legs radial to it, tips kept a safe distance from the
// radar and inside the cluster's common coverage; with 2 radars a diamond
// that crosses the baseline, so both sides of it are flown (a flight on one
// side alone is mirror-ambiguous for range-only fixes). Durations: each
// cluster flies its loop for the time its radars need, starting from the
// floor max sigma_A^2 / (rate tau^2) and rescaled by (bound / tau)^2 of the
// expected bound (expected_bound.h) until every radar reaches tau.
#ifndef RADARCAL_PLAN_PLANNER_H_
#define RADARCAL_PLAN_PLANNER_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/estimators/batch_model.h"
#include "radarcal/plan/expected_bound.h"
#include "radarcal/sim/route.h"

namespace radarcal {

struct PlanOptions {
  double target_sigma_rad = 0.0;  // tau: every radar's bound at most this
  double speed_mps = 10.0;
  double height_m = 20.0;  // ENU up of the drone
  double turn_radius_m = 50.0;
  Eigen::Vector2d takeoff_enu_m = Eigen::Vector2d::Zero();
  double max_flight_s = 3600.0;  // longer: the target is unreachable
  // Polygons (ENU east, north) the drone must not enter.
  std::vector<std::vector<Eigen::Vector2d>> keep_out_enu_m;
  double grid_step_m = 50.0;  // coverage grid
  // Closest approach of a petal tip to its radar (m).
  double min_radar_distance_m = 300.0;
  BatchModel model;  // the model the bound is of

  bool Check(std::string* why) const;
};

struct PlanCluster {
  std::vector<int> radars;  // the radars whose common coverage it flies
  std::vector<int> owned;   // the radars it is planned for
  Eigen::Vector2d centre_enu_m = Eigen::Vector2d::Zero();
  std::string shape;    // "petals", "diamond"
  double loop_s = 0.0;  // one loop of the pattern
  double time_s = 0.0;  // time flown in it
};

enum class PlanStatus {
  kOk,
  kUnreachable,       // the flight would exceed max_flight_s
  kNoSharedCoverage,  // a radar shares no coverage with another
  kBlocked,           // keep-out areas leave a radar no shared coverage
};

struct Plan {
  PlanStatus status = PlanStatus::kOk;
  std::string message;  // why it failed, or a summary
  Route route;
  ExpectedBound bound;
  std::vector<PlanCluster> clusters;
  double floor_s = 0.0;  // max_i sigma_i^2 / (rate_i tau^2)
  // Take-off to the first cluster's common coverage, plus the straight legs
  // between clusters (s).
  double transit_s = 0.0;
  double flight_s = 0.0;
  int iterations = 0;
  std::vector<std::string> reasons;  // why the route has its shape
};

// Plans the route for `network` with `nominal` radars.
Plan PlanCalibrationFlight(const Network& network,
                           const std::vector<NominalRadar>& nominal,
                           const PlanOptions& options);

// True when `point` lies inside `polygon` (even-odd rule).
bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon,
                   const Eigen::Vector2d& point);

}  // namespace radarcal

#endif  // RADARCAL_PLAN_PLANNER_H_
