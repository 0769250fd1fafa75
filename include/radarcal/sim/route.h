// The drone's true path: a route's polyline with every corner replaced by a
// circular arc tangent to both legs, flown at constant speed and height.
// Position and velocity are exact functions of time (no integration).
#ifndef RADARCAL_SIM_ROUTE_H_
#define RADARCAL_SIM_ROUTE_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "radarcal/sim/problem.h"

namespace radarcal {

class FlightPath {
 public:
  // Builds the path; fails when a corner reverses direction or its arc does not
  // fit in the adjoining legs.
  static bool FromRoute(const Route& route, FlightPath* path,
                        std::string* error);

  double duration_s() const { return length_m_ / speed_mps_; }
  double length_m() const { return length_m_; }

  // ENU position (m) and velocity (m/s) at time t in [0, duration]; clamped
  // outside.
  Eigen::Vector3d Position(double time_s) const;
  Eigen::Vector3d Velocity(double time_s) const;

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

  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
  double speed_mps_ = 1.0;
  double height_m_ = 0.0;
};

}  // namespace radarcal

#endif  // RADARCAL_SIM_ROUTE_H_
