// Route geometry: straight legs joined by tangent arcs; heights linear in path
// distance between waypoint anchors.
#include "radarcal/sim/route.h"

#include <algorithm>
#include <cmath>

namespace radarcal {

namespace {

// Heights, when given, one per waypoint and finite; no two consecutive
// waypoints coincide.
bool CheckWaypoints(const Route& route, std::string* error) {
  const std::vector<Eigen::Vector2d>& w = route.waypoints_enu_m;
  const size_t n = w.size();
  if (!route.heights_m.empty() && route.heights_m.size() != n) {
    *error = "route: heights_m needs one height per waypoint: " +
             std::to_string(route.heights_m.size()) + " heights for " +
             std::to_string(n) + " waypoints";
    return false;
  }
  for (double h : route.heights_m) {
    if (!std::isfinite(h)) {
      *error = "route: heights_m must be finite";
      return false;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    if (!w[i].allFinite()) {
      *error = "route: waypoint " + std::to_string(i) + " is not finite";
      return false;
    }
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    if ((w[i + 1] - w[i]).norm() < 1e-6) {
      *error = "route: waypoints " + std::to_string(i) + " and " +
               std::to_string(i + 1) + " coincide";
      return false;
    }
  }
  return true;
}

// The signed turn at each interior corner and the tangent distance of its
// arc, R tan(turn / 2); fails on a reversal or arcs that do not fit a leg.
bool CornerCuts(const Route& route, std::vector<double>* cut,
                std::vector<double>* turn, std::string* error) {
  const std::vector<Eigen::Vector2d>& w = route.waypoints_enu_m;
  const size_t n = w.size();
  cut->assign(n, 0.0);
  turn->assign(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const Eigen::Vector2d in = (w[i] - w[i - 1]).normalized();
    const Eigen::Vector2d out = (w[i + 1] - w[i]).normalized();
    (*turn)[i] = std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out));
    if (std::abs((*turn)[i]) > 0.99 * M_PI) {
      *error = "route: the route reverses direction at waypoint " +
               std::to_string(i) + "; add a waypoint to turn around";
      return false;
    }
    (*cut)[i] = route.turn_radius_m * std::tan(std::abs((*turn)[i]) / 2.0);
  }
  for (size_t i = 0; i + 1 < n; ++i) {
    if ((*cut)[i] + (*cut)[i + 1] > (w[i + 1] - w[i]).norm() + 1e-9) {
      *error = "route: the turn arcs at waypoints " + std::to_string(i) +
               " and " + std::to_string(i + 1) +
               " do not fit on the leg between them; " +
               "reduce turn_radius_m or move the waypoints apart";
      return false;
    }
  }
  return true;
}

}  // namespace

bool FlightPath::FromRoute(const Route& route, FlightPath* path,
                           std::string* error) {
  *path = FlightPath();
  path->speed_mps_ = route.speed_mps;
  path->height_m_ = route.height_m;
  const std::vector<Eigen::Vector2d>& w = route.waypoints_enu_m;
  const size_t n = w.size();
  if (!CheckWaypoints(route, error)) return false;
  path->heights_m_ = route.heights_m;
  std::vector<double> cut, turn;
  if (!CornerCuts(route, &cut, &turn, error)) return false;
  double distance = 0.0;
  path->waypoint_distance_m_.assign(n, 0.0);
  for (size_t i = 0; i + 1 < n; ++i) {
    const Eigen::Vector2d direction = (w[i + 1] - w[i]).normalized();
    Piece line;
    line.start = w[i] + direction * cut[i];
    line.direction = direction;
    line.start_m = distance;
    line.length_m = (w[i + 1] - w[i]).norm() - cut[i] - cut[i + 1];
    distance += line.length_m;
    path->pieces_.push_back(line);
    // A sharp (or straight) corner is its own anchor; a rounded one anchors at
    // the middle of its arc, the path point nearest to it.
    path->waypoint_distance_m_[i + 1] = distance;
    if (i + 2 < n && cut[i + 1] > 0.0) {
      // Arc from the end of this leg to the start of the next, turning by
      // turn[i+1].
      const double sign = turn[i + 1] > 0.0 ? 1.0 : -1.0;
      const Eigen::Vector2d left(-direction.y(), direction.x());
      Piece arc;
      arc.is_arc = true;
      arc.radius_m = route.turn_radius_m;
      const Eigen::Vector2d arc_start = w[i + 1] - direction * cut[i + 1];
      arc.centre = arc_start + sign * arc.radius_m * left;
      const Eigen::Vector2d from_centre = arc_start - arc.centre;
      arc.start_angle_rad = std::atan2(from_centre.y(), from_centre.x());
      arc.sweep_rad = turn[i + 1];
      arc.start_m = distance;
      arc.length_m = arc.radius_m * std::abs(turn[i + 1]);
      path->waypoint_distance_m_[i + 1] = distance + arc.length_m / 2.0;
      distance += arc.length_m;
      path->pieces_.push_back(arc);
    }
  }
  path->length_m_ = distance;
  path->waypoint_distance_m_.back() = distance;
  return true;
}

size_t FlightPath::HeightSegment(double distance_m) const {
  // The last segment whose start anchor is at or before distance_m; anchors of
  // consecutive waypoints are strictly increasing (legs have length > 0).
  const auto it = std::upper_bound(waypoint_distance_m_.begin(),
                                   waypoint_distance_m_.end(), distance_m);
  const size_t k =
      it == waypoint_distance_m_.begin()
          ? 0
          : static_cast<size_t>(it - waypoint_distance_m_.begin()) - 1;
  return std::min(k, waypoint_distance_m_.size() - 2);
}

double FlightPath::mean_height_m() const {
  if (heights_m_.empty() || length_m_ <= 0.0) return height_m_;
  double integral = 0.0;  // trapezoids of the piecewise-linear height
  for (size_t k = 0; k + 1 < heights_m_.size(); ++k) {
    integral += 0.5 * (heights_m_[k] + heights_m_[k + 1]) *
                (waypoint_distance_m_[k + 1] - waypoint_distance_m_[k]);
  }
  return integral / length_m_;
}

const FlightPath::Piece& FlightPath::PieceAt(double distance_m) const {
  auto it = std::upper_bound(
      pieces_.begin(), pieces_.end(), distance_m,
      [](double d, const Piece& piece) { return d < piece.start_m; });
  return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

Eigen::Vector3d FlightPath::Position(double time_s) const {
  const double d = std::clamp(time_s * speed_mps_, 0.0, length_m_);
  const Piece& piece = PieceAt(d);
  const double along = std::min(d - piece.start_m, piece.length_m);
  Eigen::Vector2d p;
  if (piece.is_arc) {
    const double angle =
        piece.start_angle_rad +
        piece.sweep_rad * (piece.length_m > 0 ? along / piece.length_m : 0);
    p = piece.centre +
        piece.radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  } else {
    p = piece.start + along * piece.direction;
  }
  double height = height_m_;
  if (!heights_m_.empty()) {
    const size_t k = HeightSegment(d);
    const double span = waypoint_distance_m_[k + 1] - waypoint_distance_m_[k];
    const double u = span > 0.0 ? (d - waypoint_distance_m_[k]) / span : 0.0;
    height = heights_m_[k] + u * (heights_m_[k + 1] - heights_m_[k]);
  }
  return Eigen::Vector3d(p.x(), p.y(), height);
}

Eigen::Vector3d FlightPath::Velocity(double time_s) const {
  const double d = std::clamp(time_s * speed_mps_, 0.0, length_m_);
  const Piece& piece = PieceAt(d);
  Eigen::Vector2d direction = piece.direction;
  if (piece.is_arc) {
    const double angle = piece.start_angle_rad +
                         piece.sweep_rad * (d - piece.start_m) / piece.length_m;
    const double sign = piece.sweep_rad > 0 ? 1.0 : -1.0;
    direction = sign * Eigen::Vector2d(-std::sin(angle), std::cos(angle));
  }
  double climb_mps = 0.0;
  if (!heights_m_.empty()) {
    const size_t k = HeightSegment(d);
    const double span = waypoint_distance_m_[k + 1] - waypoint_distance_m_[k];
    if (span > 0.0) {
      climb_mps = (heights_m_[k + 1] - heights_m_[k]) / span * speed_mps_;
    }
  }
  return Eigen::Vector3d(direction.x() * speed_mps_, direction.y() * speed_mps_,
                         climb_mps);
}

}  // namespace radarcal
