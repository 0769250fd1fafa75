// The drone's true path: a route's polyline with every corner replaced by a
// circular arc tangent to both legs, flown at constant ground speed. The height
// is constant or, with Route::heights_m, linear in path distance between the
// waypoints' anchors: the path point nearest to each waypoint (the path's start
// and end for the first and last, the middle of its arc for a rounded corner,
// the corner itself for a sharp one). Position and velocity (vertical speed
// included) are exact functions of time (no integration).
#ifndef RADARCAL_SIM_ROUTE_H_
#define RADARCAL_SIM_ROUTE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

namespace radarcal {

// The drone's route: a polyline flown at constant ground speed, corners
// rounded with circular arcs of `turn_radius_m`, at a constant height or at
// heights given per waypoint and interpolated along the path.
struct Route {
  std::vector<Eigen::Vector2d> waypoints_enu_m;  // east, north
  double speed_mps = 10.0;                       // horizontal (ground) speed
  // ENU up when constant. With heights_m, ReadProblem sets it to the flight's
  // mean height (for tools that need one height); the path ignores it.
  double height_m = 20.0;
  // Optional: ENU up at every waypoint (same length as waypoints_enu_m);
  // linear in path distance between the waypoints' nearest path points.
  std::vector<double> heights_m;
  double turn_radius_m = 50.0;
};

class FlightPath {
 public:
  // Builds the path; fails when a corner reverses direction, its arc does not
  // fit in the adjoining legs, or heights_m does not have one entry per
  // waypoint.
  static bool FromRoute(const Route& route, FlightPath* path,
                        std::string* error);

  double duration_s() const { return length_m_ / speed_mps_; }
  double length_m() const { return length_m_; }

  // ENU position (m) and velocity (m/s) at time t in [0, duration]; clamped
  // outside.
  Eigen::Vector3d Position(double time_s) const;
  Eigen::Vector3d Velocity(double time_s) const;

  // Path distance of each waypoint's height anchor (see above).
  const std::vector<double>& waypoint_distances_m() const {
    return waypoint_distance_m_;
  }
  // Mean height over the flight (time and path distance alike).
  double mean_height_m() const;

 private:
  // A straight piece from `start` along `direction`, or an arc about `centre`
  // starting at `start_angle_rad` (measured from east, counter-clockwise)
  // sweeping `sweep_rad` (signed). Both with start distance `start_m` along the
  // path.
  struct Piece {
    bool is_arc = false;
    double start_m = 0.0;
    double length_m = 0.0;
    Eigen::Vector2d start = Eigen::Vector2d::Zero();
    Eigen::Vector2d direction = Eigen::Vector2d::Zero();
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    double radius_m = 0.0;
    double start_angle_rad = 0.0;
    double sweep_rad = 0.0;
  };

  const Piece& PieceAt(double distance_m) const;
  // Index k of the height segment [waypoint k, waypoint k + 1] holding
  // `distance_m`; only with heights.
  size_t HeightSegment(double distance_m) const;

  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
  double speed_mps_ = 1.0;
  double height_m_ = 0.0;                    // constant height (no heights_)
  std::vector<double> heights_m_;            // per waypoint; empty: constant
  std::vector<double> waypoint_distance_m_;  // anchors, non-decreasing
};

}  // namespace radarcal

#endif  // RADARCAL_SIM_ROUTE_H_
