// Coverage grid, greedy clusters, petal and diamond patterns, and the
// duration loop on the expected bound.
#include "radarcal/plan/planner.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"

namespace radarcal {
namespace {

// Coverage is planned with this share of each detection range, so that the
// rounded turns and the tips stay inside it.
constexpr double kCoverageMargin = 0.97;
constexpr int kMaxIterations = 8;
// Each cluster's time is scaled by (bound / tau)^2 times this, so that the
// last iteration lands just under tau.
constexpr double kTimeSafety = 1.01;
// A cluster flies at least this share of its radars' floor time: the legs
// to, from and between clusters add detections, but a radar's bound must not
// rest on a straight transit alone (a straight pass on one side of two radars
// is mirror-ambiguous for range-only fixes).
constexpr double kMinFloorShare = 0.5;

struct Planner {
  const Network& network;
  const std::vector<NominalRadar>& nominal;
  const PlanOptions& options;

  Eigen::Vector3d At(const Eigen::Vector2d& p) const {
    return {p.x(), p.y(), options.height_m};
  }
  bool Blocked(const Eigen::Vector2d& p) const {
    for (const auto& polygon : options.keep_out_enu_m) {
      if (InsidePolygon(polygon, p)) return true;
    }
    return false;
  }
  // Slack of radar r at p: how far inside its (shrunk) coverage (m).
  double Slack(int r, const Eigen::Vector2d& p) const {
    if (nominal[r].detection_range_m <= 0.0) return 1e9;
    return kCoverageMargin * nominal[r].detection_range_m -
           (At(p) - network.radars[r].position_enu_m).norm();
  }
  // True when every radar of `radars` covers p and p is not kept out.
  bool InRegion(const std::vector<int>& radars,
                const Eigen::Vector2d& p) const {
    if (Blocked(p)) return false;
    for (int r : radars) {
      if (Slack(r, p) < 0.0) return false;
    }
    return true;
  }
  // True when the segment a-b lies in the region (sampled every 10 m).
  bool SegmentInRegion(const std::vector<int>& radars, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) const {
    const int steps = std::max(1, static_cast<int>((b - a).norm() / 10.0));
    for (int k = 0; k <= steps; ++k) {
      if (!InRegion(radars, a + (b - a) * (static_cast<double>(k) / steps)))
        return false;
    }
    return true;
  }
};

struct GridPoint {
  Eigen::Vector2d p;
  std::vector<int> radars;  // covering radars, ascending
  double depth_m = 0.0;     // least slack among them
};

// Every grid point covered by 2 or more radars; `blocked` counts points lost
// to keep-out areas only.
std::vector<GridPoint> CoverageGrid(const Planner& planner,
                                    bool ignore_keep_out) {
  const Network& network = planner.network;
  Eigen::Vector2d low = network.radars[0].position_enu_m.head<2>(), high = low;
  double reach = 0.0;
  for (size_t r = 0; r < network.radars.size(); ++r) {
    low = low.cwiseMin(network.radars[r].position_enu_m.head<2>());
    high = high.cwiseMax(network.radars[r].position_enu_m.head<2>());
    reach = std::max(reach, planner.nominal[r].detection_range_m);
  }
  if (reach <= 0.0) reach = 3000.0;  // unlimited: around the radars
  low -= Eigen::Vector2d::Constant(reach);
  high += Eigen::Vector2d::Constant(reach);
  const double step = planner.options.grid_step_m;
  std::vector<GridPoint> grid;
  for (double x = low.x(); x <= high.x(); x += step) {
    for (double y = low.y(); y <= high.y(); y += step) {
      GridPoint g;
      g.p = {x, y};
      if (!ignore_keep_out && planner.Blocked(g.p)) continue;
      g.depth_m = 1e9;
      for (int r = 0; r < static_cast<int>(network.radars.size()); ++r) {
        const double slack = planner.Slack(r, g.p);
        if (slack < 0.0) continue;
        g.radars.push_back(r);
        g.depth_m = std::min(g.depth_m, slack);
      }
      if (g.radars.size() >= 2) grid.push_back(std::move(g));
    }
  }
  return grid;
}

// Greedy cover of the radars by clusters; false (with the radars left) when
// some radar is in no grid point's set of 2 or more.
bool ChooseClusters(const std::vector<GridPoint>& grid, int num_radars,
                    std::vector<PlanCluster>* clusters,
                    std::vector<int>* uncovered) {
  std::vector<bool> covered(num_radars, false);
  for (;;) {
    const GridPoint* best = nullptr;
    int best_new = 0;
    for (const GridPoint& g : grid) {
      int fresh = 0;
      for (int r : g.radars) fresh += covered[r] ? 0 : 1;
      if (fresh == 0) continue;
      const bool better =
          best == nullptr || fresh > best_new ||
          (fresh == best_new && (g.radars.size() > best->radars.size() ||
                                 (g.radars.size() == best->radars.size() &&
                                  g.depth_m > best->depth_m)));
      if (better) best = &g, best_new = fresh;
    }
    if (best == nullptr) break;
    PlanCluster cluster;
    cluster.radars = best->radars;
    cluster.centre_enu_m = best->p;
    for (int r : best->radars) {
      if (!covered[r]) cluster.owned.push_back(r);
      covered[r] = true;
    }
    clusters->push_back(cluster);
  }
  uncovered->clear();
  for (int r = 0; r < num_radars; ++r) {
    if (!covered[r]) uncovered->push_back(r);
  }
  return uncovered->empty();
}

Eigen::Vector2d Perpendicular(const Eigen::Vector2d& u) {
  return {-u.y(), u.x()};
}

// The longest s in [0, s_max] (25 m steps) for which both legs of a petal of
// half-width w along u from c stay in the region.
double PetalReach(const Planner& planner, const std::vector<int>& radars,
                  const Eigen::Vector2d& c, const Eigen::Vector2d& u, double w,
                  double s_max) {
  const Eigen::Vector2d n = Perpendicular(u);
  for (double s = s_max; s > 0.0; s -= 25.0) {
    const Eigen::Vector2d tip = c + s * u;
    if (planner.SegmentInRegion(radars, c, tip + w * n) &&
        planner.SegmentInRegion(radars, tip + w * n, tip - w * n) &&
        planner.SegmentInRegion(radars, tip - w * n, c)) {
      return s;
    }
  }
  return 0.0;
}

// (angle about c, radar) of `radars`, in angle order.
std::vector<std::pair<double, int>> ByAngle(const Planner& planner,
                                            const Eigen::Vector2d& c,
                                            const std::vector<int>& radars) {
  std::vector<std::pair<double, int>> by_angle;
  for (int r : radars) {
    const Eigen::Vector2d d =
        planner.network.radars[r].position_enu_m.head<2>() - c;
    by_angle.push_back({std::atan2(d.y(), d.x()), r});
  }
  std::sort(by_angle.begin(), by_angle.end());
  return by_angle;
}

// One loop of petals from the cluster's centre, one per direction to its
// radars (directions within 25 deg merged); false with fewer than 2 petals.
bool PetalLoop(const Planner& planner, const PlanCluster& cluster,
               std::vector<Eigen::Vector2d>* loop) {
  const Eigen::Vector2d c = cluster.centre_enu_m;
  const std::vector<std::pair<double, int>> by_angle =
      ByAngle(planner, c, cluster.radars);
  const double w = 2.0 * planner.options.turn_radius_m;
  loop->clear();
  double last_angle = -1e9;
  for (const auto& [angle, r] : by_angle) {
    if (angle - last_angle < DegToRad(25.0)) continue;
    if (!loop->empty() &&
        by_angle.front().first + 2.0 * M_PI - angle < DegToRad(25.0))
      continue;
    const Eigen::Vector2d d =
        planner.network.radars[r].position_enu_m.head<2>() - c;
    const Eigen::Vector2d u = d.normalized();
    const double s =
        PetalReach(planner, cluster.radars, c, u, w,
                   d.norm() - planner.options.min_radar_distance_m);
    if (s < 4.0 * w) continue;
    last_angle = angle;
    const Eigen::Vector2d tip = c + s * u, n = Perpendicular(u);
    loop->push_back(c);
    loop->push_back(tip - w * n);
    loop->push_back(tip + w * n);
  }
  return loop->size() >= 6;
}

// True when p is seen by radar r and by at least `others` more of `radars`,
// and is not kept out: a point of r's orbit whose position the other radars'
// ranges still fix.
bool OrbitPointSeen(const Planner& planner, const std::vector<int>& radars,
                    int r, const Eigen::Vector2d& p, int others) {
  if (planner.Blocked(p) || planner.Slack(r, p) < 0.0) return false;
  int seen = 0;
  for (int q : radars) seen += q != r && planner.Slack(q, p) >= 0.0;
  return seen >= others;
}

// How many more radars must see each point of an orbit: two, one in a
// 2-radar cluster.
int OrbitWitnesses(const PlanCluster& cluster) {
  return std::min<int>(2, static_cast<int>(cluster.radars.size()) - 1);
}

// The orbit of radar r: kOrbitVertices points on a circle about it, counter-
// clockwise from the side that faces `from`, of the smallest radius in
// [min_radar_distance_m, 2 min_radar_distance_m] (25 m steps; a short loop
// lets the flight be short) whose every
// point (sampled every 10 m) is seen by r and `others` more radars; false when
// none is.
constexpr int kOrbitVertices = 12;
bool RadarOrbit(const Planner& planner, const std::vector<int>& radars, int r,
                const Eigen::Vector2d& from, int others,
                std::vector<Eigen::Vector2d>* orbit) {
  const Eigen::Vector2d q = planner.network.radars[r].position_enu_m.head<2>();
  const Eigen::Vector2d d = from - q;
  const double start = std::atan2(d.y(), d.x());
  const double low = planner.options.min_radar_distance_m;
  for (double radius = low; radius <= 2.0 * low; radius += 25.0) {
    bool seen = true;
    const int samples =
        std::max(36, static_cast<int>(2.0 * M_PI * radius / 10));
    for (int k = 0; k < samples && seen; ++k) {
      const double a = start + 2.0 * M_PI * k / samples;
      seen = OrbitPointSeen(
          planner, radars, r,
          q + radius * Eigen::Vector2d(std::cos(a), std::sin(a)), others);
    }
    if (!seen) continue;
    orbit->clear();
    for (int k = 0; k <= kOrbitVertices; ++k) {
      const double a = start + 2.0 * M_PI * k / kOrbitVertices;
      orbit->push_back(q + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return true;
  }
  return false;
}

// With bearing-harmonic azimuth terms a radar's harmonic is told apart from
// its bias only by bearings all around it (README, "Observability"): one loop
// of orbits, a full circle about each radar the cluster is planned for, in
// turn (in angle order about the centre), each seen by two more radars (one in
// a 2-radar cluster) so that their ranges fix the drone; false when a radar has
// no such orbit.
bool OrbitLoop(const Planner& planner, const PlanCluster& cluster,
               std::vector<Eigen::Vector2d>* loop) {
  const Eigen::Vector2d c = cluster.centre_enu_m;
  const std::vector<std::pair<double, int>> by_angle =
      ByAngle(planner, c, cluster.owned);
  const int others = OrbitWitnesses(cluster);
  loop->clear();
  for (const auto& [angle, r] : by_angle) {
    std::vector<Eigen::Vector2d> orbit;
    if (!RadarOrbit(planner, cluster.radars, r, c, others, &orbit))
      return false;
    loop->insert(loop->end(), orbit.begin(), orbit.end());
  }
  return true;
}

// A diamond about the centre across the line to the cluster's first two
// radars (or towards its first radar): corners on that line, a radar's
// min_radar_distance_m short of it, and off it by half the baseline, where the
// two lines of sight cross at right angles.
bool DiamondLoop(const Planner& planner, const PlanCluster& cluster,
                 std::vector<Eigen::Vector2d>* loop) {
  const Eigen::Vector2d c = cluster.centre_enu_m;
  const Eigen::Vector2d a =
      planner.network.radars[cluster.radars[0]].position_enu_m.head<2>();
  const Eigen::Vector2d b =
      planner.network.radars[cluster.radars[1]].position_enu_m.head<2>();
  const Eigen::Vector2d u = (b - a).normalized(), n = Perpendicular(u);
  double along = std::min((b - c).norm(), (a - c).norm()) -
                 planner.options.min_radar_distance_m;
  double across = 0.5 * (b - a).norm();
  for (int attempt = 0; attempt < 40; ++attempt) {
    *loop = {c + across * n, c + along * u, c - across * n, c - along * u};
    bool inside = true;
    for (int k = 0; k < 4 && inside; ++k)
      inside = planner.SegmentInRegion(cluster.radars, (*loop)[k],
                                       (*loop)[(k + 1) % 4]);
    if (inside) return along > 2.0 * planner.options.turn_radius_m;
    along *= 0.93;
    across *= 0.93;
  }
  return false;
}

double LoopLength(const std::vector<Eigen::Vector2d>& loop) {
  double length = 0.0;
  for (size_t k = 0; k < loop.size(); ++k)
    length += (loop[(k + 1) % loop.size()] - loop[k]).norm();
  return length;
}

// The tangent length R tan(turn / 2) of the arc at corner b of a -> b -> c.
double CornerCut(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                 const Eigen::Vector2d& c, double radius_m) {
  const Eigen::Vector2d in = (b - a).normalized(), out = (c - b).normalized();
  const double turn =
      std::atan2(in.x() * out.y() - in.y() * out.x(), in.dot(out));
  return radius_m * std::tan(std::min(std::abs(turn), 3.0) / 2.0);
}

// Appends `loop` flown from loop[0] over `length_m` of polyline. The last
// piece is left out when it is too short for the turn onto it.
void AppendLoop(const std::vector<Eigen::Vector2d>& loop, double length_m,
                double radius_m, std::vector<Eigen::Vector2d>* waypoints) {
  waypoints->push_back(loop[0]);
  double flown = 0.0;
  for (size_t k = 1;; ++k) {
    const Eigen::Vector2d& before = loop[(k + loop.size() - 2) % loop.size()];
    const Eigen::Vector2d& from = loop[(k - 1) % loop.size()];
    const Eigen::Vector2d& to = loop[k % loop.size()];
    const double leg = (to - from).norm();
    if (flown + leg >= length_m) {
      const double rest = length_m - flown;
      const double cut = k == 1 ? 0.0 : CornerCut(before, from, to, radius_m);
      if (rest >= cut + 1.0)
        waypoints->push_back(from + (to - from) * (rest / leg));
      return;
    }
    waypoints->push_back(to);
    flown += leg;
  }
}

// Drops waypoints until every leg holds its arcs and no corner reverses:
// the joins of take-off, loops and transits can make either.
void MakeFlyable(double radius_m, std::vector<Eigen::Vector2d>* w) {
  for (bool changed = true; changed && w->size() > 2;) {
    changed = false;
    for (size_t i = 0; i + 1 < w->size() && !changed; ++i) {
      const double cut_a =
          i == 0 ? 0.0 : CornerCut((*w)[i - 1], (*w)[i], (*w)[i + 1], radius_m);
      const double cut_b =
          i + 2 >= w->size()
              ? 0.0
              : CornerCut((*w)[i], (*w)[i + 1], (*w)[i + 2], radius_m);
      const bool reverses =
          i + 2 < w->size() &&
          ((*w)[i + 1] - (*w)[i])
                  .normalized()
                  .dot(((*w)[i + 2] - (*w)[i + 1]).normalized()) < -0.99;
      if (((*w)[i + 1] - (*w)[i]).norm() < cut_a + cut_b + 1.0 || reverses) {
        w->erase(w->begin() + (i + 2 < w->size() ? i + 1 : i));
        changed = true;
      }
    }
  }
}

// Clusters in nearest-neighbour order from the take-off point.
void OrderClusters(const Eigen::Vector2d& takeoff,
                   std::vector<PlanCluster>* clusters) {
  Eigen::Vector2d at = takeoff;
  for (size_t i = 0; i < clusters->size(); ++i) {
    size_t nearest = i;
    for (size_t j = i + 1; j < clusters->size(); ++j) {
      if (((*clusters)[j].centre_enu_m - at).norm() <
          ((*clusters)[nearest].centre_enu_m - at).norm())
        nearest = j;
    }
    std::swap((*clusters)[i], (*clusters)[nearest]);
    at = (*clusters)[i].centre_enu_m;
  }
}

// The route: take-off, then each cluster's loop flown for its time.
// *between_m: the straight legs from one cluster's last waypoint to the next
// cluster's first.
Route BuildRoute(const Planner& planner,
                 const std::vector<PlanCluster>& clusters,
                 const std::vector<std::vector<Eigen::Vector2d>>& loops,
                 double* between_m) {
  const PlanOptions& options = planner.options;
  std::vector<bool> inside(clusters.size(), false);
  inside[0] = planner.InRegion(clusters[0].radars, options.takeoff_enu_m);
  Route route;
  route.speed_mps = options.speed_mps;
  route.height_m = options.height_m;
  route.turn_radius_m = options.turn_radius_m;
  std::vector<Eigen::Vector2d>& w = route.waypoints_enu_m;
  w.push_back(options.takeoff_enu_m);
  *between_m = 0.0;
  for (size_t c = 0; c < clusters.size(); ++c) {
    // Coming from outside the cluster's coverage, enter the loop at its
    // corner nearest to where the drone comes from; from inside, at its
    // designed start.
    std::vector<Eigen::Vector2d> loop = loops[c];
    size_t nearest = 0;
    for (size_t k = 1; k < loop.size() && !inside[c]; ++k) {
      if ((loop[k] - w.back()).norm() < (loop[nearest] - w.back()).norm())
        nearest = k;
    }
    std::rotate(loop.begin(), loop.begin() + nearest, loop.end());
    if (c > 0) *between_m += (loop[0] - w.back()).norm();
    AppendLoop(loop, clusters[c].time_s * options.speed_mps,
               options.turn_radius_m, &w);
  }
  MakeFlyable(options.turn_radius_m, &w);
  return route;
}

// The time from take-off until the drone first enters the first cluster's
// common coverage (with orbits: a point of an orbit's region) (sampled every
// second).
double TimeToCoverage(const Planner& planner, const FlightPath& path,
                      const PlanCluster& first) {
  const bool orbits = first.shape == "orbits";
  for (double t = 0.0; t < path.duration_s(); t += 1.0) {
    const Eigen::Vector2d p = path.Position(t).head<2>();
    if (!orbits && planner.InRegion(first.radars, p)) return t;
    for (int r : first.owned) {
      if (orbits &&
          OrbitPointSeen(planner, first.radars, r, p, OrbitWitnesses(first)))
        return t;
    }
  }
  return path.duration_s();
}

// Names of radars, "R1, R2".
std::string Names(const Network& network, const std::vector<int>& radars) {
  std::string names;
  for (int r : radars)
    names += (names.empty() ? "" : ", ") + network.radars[r].id;
  return names;
}

// True when a radar of the cluster has a bearing-harmonic azimuth term.
bool NeedsOrbits(const BatchModel& model, const PlanCluster& cluster) {
  for (int r : cluster.radars) {
    const auto& terms = model.AzimuthTermsOf(r);
    if (terms[kHarmonic1Cos] || terms[kHarmonic1Sin] || terms[kHarmonic2Cos] ||
        terms[kHarmonic2Sin])
      return true;
  }
  return false;
}

// The clusters' loops; false with a message when a cluster's common coverage
// has no room for a pattern.
bool BuildLoops(const Planner& planner, std::vector<PlanCluster>* clusters,
                std::vector<std::vector<Eigen::Vector2d>>* loops,
                std::string* why) {
  loops->assign(clusters->size(), {});
  for (size_t c = 0; c < clusters->size(); ++c) {
    PlanCluster& cluster = (*clusters)[c];
    if (NeedsOrbits(planner.options.model, cluster)) {
      if (!OrbitLoop(planner, cluster, &(*loops)[c])) {
        *why =
            "with bearing-harmonic azimuth terms every radar needs an "
            "orbit seen by other radars, and the common coverage of " +
            Names(planner.network, cluster.radars) +
            " (outside the keep-out areas) has no room for one of radius " +
            "--min_radar_distance_m or more";
        return false;
      }
      cluster.shape = "orbits";
    } else if (cluster.radars.size() >= 3 &&
               PetalLoop(planner, cluster, &(*loops)[c])) {
      cluster.shape = "petals";
    } else if (DiamondLoop(planner, cluster, &(*loops)[c])) {
      cluster.shape = "diamond";
    } else {
      *why = "the common coverage of " +
             Names(planner.network, cluster.radars) +
             " (outside the keep-out areas) has no room for a pattern with " +
             "turns of this radius";
      return false;
    }
    cluster.loop_s = LoopLength((*loops)[c]) / planner.options.speed_mps;
  }
  return true;
}

// Each radar's floor time sigma^2 / (rate tau^2).
std::vector<double> FloorTimes(const std::vector<NominalRadar>& nominal,
                               double tau_rad) {
  std::vector<double> floor_s;
  for (const NominalRadar& n : nominal)
    floor_s.push_back(std::pow(n.azimuth_sigma_rad / tau_rad, 2) /
                      n.scan_rate_hz);
  return floor_s;
}

// The least time a cluster flies: kMinFloorShare of its radars' floor times,
// and with orbits one whole loop (a radar not circled has its harmonic
// unseparated).
double LeastTime(const PlanCluster& cluster,
                 const std::vector<double>& floor_s) {
  double least = cluster.shape == "orbits" ? cluster.loop_s : 0.0;
  for (int r : cluster.owned)
    least = std::max(least, kMinFloorShare * floor_s[r]);
  return least;
}

// Rescales each cluster's time by the worst (bound / tau)^2 of its owned
// radars, never below its LeastTime; returns the worst
// ratio bound / tau over all radars.
double RescaleTimes(const ExpectedBound& bound, double tau_rad,
                    const std::vector<double>& floor_s,
                    std::vector<PlanCluster>* clusters) {
  double worst = 0.0;
  for (PlanCluster& cluster : *clusters) {
    double scale = 0.0;
    for (int r : cluster.owned) {
      const double sigma = bound.radars[r].azimuth_bias_sigma_rad;
      const double ratio = std::isfinite(sigma) ? sigma / tau_rad : 2.0;
      worst = std::max(worst, ratio);
      scale = std::max(scale, ratio * ratio * kTimeSafety);
    }
    cluster.time_s *= std::clamp(scale, 0.5, 4.0);
    cluster.time_s = std::max(cluster.time_s, LeastTime(cluster, floor_s));
  }
  return worst;
}

// The clusters for the network; on failure the plan's status and message say
// which radars never share coverage and whether keep-out areas are why.
bool FindClusters(const Planner& planner, Plan* plan) {
  const int num_radars = static_cast<int>(planner.network.radars.size());
  std::vector<int> uncovered;
  if (ChooseClusters(CoverageGrid(planner, false), num_radars, &plan->clusters,
                     &uncovered))
    return true;
  std::vector<PlanCluster> free_clusters;
  std::vector<int> free_uncovered;
  const bool keep_out_is_why = ChooseClusters(
      CoverageGrid(planner, true), num_radars, &free_clusters, &free_uncovered);
  plan->status =
      keep_out_is_why ? PlanStatus::kBlocked : PlanStatus::kNoSharedCoverage;
  plan->message =
      keep_out_is_why
          ? "the keep-out areas cover all the coverage " +
                Names(planner.network, uncovered) + " shares with another radar"
          : "no other radar shares coverage with " +
                Names(planner.network, uncovered) +
                " at this height (detection ranges): no flight calibrates " +
                (uncovered.size() == 1 ? "it" : "them");
  return false;
}

// Why the route has its shape, for plan.json.
void Explain(const Planner& planner, Plan* plan) {
  const Network& network = planner.network;
  std::vector<std::string>& why = plan->reasons;
  why.push_back(plan->clusters.size() == 1
                    ? "one common coverage: all radars see the whole pattern"
                    : std::to_string(plan->clusters.size()) +
                          " clusters: no point is seen by all radars, so the "
                          "route visits groups that share coverage");
  for (const PlanCluster& c : plan->clusters) {
    ClassicOStringStream s;
    s << c.shape << " over the common coverage of " << Names(network, c.radars)
      << " for " << static_cast<int>(std::lround(c.time_s)) << " s ("
      << std::lround(c.time_s / std::max(c.loop_s, 1.0) * 100.0) / 100.0
      << " loops), planned for " << Names(network, c.owned) << ": "
      << (c.shape == "petals"
              ? "legs run radially to and from each radar (high radial speed), "
                "tips stay clear of the radar"
          : c.shape == "orbits"
              ? "a full circle about each radar in turn, so that every radar "
                "sees the drone at all bearings (a bearing harmonic is told "
                "apart from the bias only so), each circle seen by other "
                "radars whose ranges fix the drone"
              : "crosses the baseline, so both mirror sides of the two range "
                "circles are flown, with the lines of sight near right angles");
    why.push_back(s.str());
  }
  why.push_back(
      "the time is the floor max sigma_A^2 / (rate tau^2) rescaled by "
      "(bound / tau)^2 of the expected bound until every radar reaches tau");
}

// The route of `clusters` and its bound, as a candidate plan; the worst
// bound / tau over the radars (2 when the route does not fly).
double Evaluate(const Planner& planner,
                const std::vector<std::vector<Eigen::Vector2d>>& loops,
                const std::vector<PlanCluster>& clusters, Plan* candidate) {
  double between_m = 0.0;
  candidate->route = BuildRoute(planner, clusters, loops, &between_m);
  candidate->clusters = clusters;
  FlightPath path;
  std::string why;
  if (!FlightPath::FromRoute(candidate->route, &path, &why)) {
    candidate->message = "internal: the planned route does not fly: " + why;
    return 2.0;
  }
  candidate->bound = ComputeExpectedBound(planner.network, planner.nominal,
                                          path, planner.options.model);
  candidate->flight_s = path.duration_s();
  candidate->transit_s = TimeToCoverage(planner, path, clusters[0]) +
                         between_m / planner.options.speed_mps;
  double worst = 0.0;
  for (const ExpectedRadarBound& b : candidate->bound.radars) {
    const double ratio =
        b.azimuth_bias_sigma_rad / planner.options.target_sigma_rad;
    worst = std::max(worst, std::isfinite(ratio) ? ratio : 2.0);
  }
  return worst;
}

// Every cluster's time times `m`, never below its LeastTime.
std::vector<PlanCluster> Scaled(const std::vector<PlanCluster>& clusters,
                                const std::vector<double>& floor_s, double m) {
  std::vector<PlanCluster> scaled = clusters;
  for (PlanCluster& c : scaled) {
    c.time_s *= m;
    c.time_s = std::max(c.time_s, LeastTime(c, floor_s));
  }
  return scaled;
}

// Rescales the clusters' times by (bound / tau)^2 until every radar's expected
// bound is within tau, then scans a common factor for the shortest flight
// that reaches it (the route's length moves in steps where a short last leg
// is left out).
bool FitDurations(const Planner& planner,
                  const std::vector<std::vector<Eigen::Vector2d>>& loops,
                  const std::vector<double>& floor_s, Plan* plan) {
  const double tau = planner.options.target_sigma_rad;
  bool found = false;
  double worst_found = 0.0;
  std::vector<PlanCluster> clusters = plan->clusters;
  Plan candidate;
  auto keep = [&](double worst, int iteration) {
    if (worst > 1.0 || (found && candidate.flight_s >= plan->flight_s)) return;
    found = true;
    worst_found = worst;
    candidate.iterations = iteration;
    candidate.floor_s = plan->floor_s;
    *plan = candidate;
  };
  int iteration = 0;
  while (++iteration <= kMaxIterations) {
    const double worst = Evaluate(planner, loops, clusters, &candidate);
    keep(worst, iteration);
    if (found && worst_found > 0.985) return true;
    if (candidate.flight_s > 3.0 * planner.options.max_flight_s) break;
    RescaleTimes(candidate.bound, tau, floor_s, &clusters);
  }
  if (!found) return false;
  // The bound is not monotone in the time at the percent level (where the
  // route ends matters): scan factors of the best plan's times upwards and
  // keep the first that reaches tau.
  const std::vector<PlanCluster> best = plan->clusters;
  for (double m = 0.80; m < 0.999 && worst_found <= 0.985; m += 0.02) {
    const double worst =
        Evaluate(planner, loops, Scaled(best, floor_s, m), &candidate);
    keep(worst, ++iteration);
    if (worst <= 1.0) break;
  }
  return true;
}

// True when the flown path (rounded turns included) enters a keep-out area.
bool EntersKeepOut(const Planner& planner, const Route& route) {
  if (planner.options.keep_out_enu_m.empty()) return false;
  FlightPath path;
  std::string why;
  if (!FlightPath::FromRoute(route, &path, &why)) return true;
  const double step_s = 5.0 / planner.options.speed_mps;  // every 5 m
  for (double t = 0.0; t <= path.duration_s(); t += step_s) {
    if (planner.Blocked(path.Position(t).head<2>())) return true;
  }
  return false;
}

}  // namespace

bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon,
                   const Eigen::Vector2d& point) {
  bool inside = false;
  for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > point.y()) != (b.y() > point.y()) &&
        point.x() <
            (b.x() - a.x()) * (point.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

bool PlanOptions::Check(std::string* why) const {
  if (!(target_sigma_rad > 0.0)) {
    *why = "the target sigma must be positive";
  } else if (!(speed_mps > 0.0 && speed_mps <= 100.0)) {
    *why = "the speed must be in (0, 100] m/s";
  } else if (!(turn_radius_m > 0.0 && turn_radius_m <= 1000.0)) {
    *why = "the turn radius must be in (0, 1000] m";
  } else if (!(max_flight_s > 0.0 && max_flight_s <= 86400.0)) {
    *why = "the longest flight must be in (0, 86400] s";
  } else if (!(grid_step_m >= 5.0 && grid_step_m <= 1000.0)) {
    *why = "the grid step must be in [5, 1000] m";
  } else if (!(std::abs(height_m) <= 2e4) || !takeoff_enu_m.allFinite()) {
    *why = "the height and the take-off point must be finite";
  } else {
    return true;
  }
  return false;
}

Plan PlanCalibrationFlight(const Network& network,
                           const std::vector<NominalRadar>& nominal,
                           const PlanOptions& options) {
  Plan plan;
  const Planner planner{network, nominal, options};
  if (!FindClusters(planner, &plan)) return plan;
  OrderClusters(options.takeoff_enu_m, &plan.clusters);
  std::vector<std::vector<Eigen::Vector2d>> loops;
  if (!BuildLoops(planner, &plan.clusters, &loops, &plan.message)) {
    plan.status = PlanStatus::kBlocked;
    return plan;
  }
  const std::vector<double> floor_s =
      FloorTimes(nominal, options.target_sigma_rad);
  plan.floor_s = *std::max_element(floor_s.begin(), floor_s.end());
  for (PlanCluster& c : plan.clusters) {
    for (int r : c.owned) c.time_s = std::max(c.time_s, floor_s[r]);
    c.time_s = std::max(c.time_s, LeastTime(c, floor_s));
  }
  if (!FitDurations(planner, loops, floor_s, &plan) ||
      plan.flight_s > options.max_flight_s) {
    plan.status = PlanStatus::kUnreachable;
    ClassicOStringStream s;
    s << "the target needs a flight longer than --max_flight_s="
      << options.max_flight_s
      << " s (floor alone: " << std::lround(plan.floor_s) << " s)";
    if (plan.message.empty()) plan.message = s.str();
    return plan;
  }
  if (EntersKeepOut(planner, plan.route)) {
    plan.status = PlanStatus::kBlocked;
    plan.message =
        "the straight leg from the take-off or between clusters crosses a "
        "keep-out area (transits are not routed around them); choose another "
        "--takeoff";
    return plan;
  }
  Explain(planner, &plan);
  ClassicOStringStream s;
  s << "planned " << std::lround(plan.flight_s)
    << " s of flight for tau = " << RadToDeg(options.target_sigma_rad)
    << " deg (floor " << std::lround(plan.floor_s) << " s, transit "
    << std::lround(plan.transit_s) << " s)";
  plan.message = s.str();
  return plan;
}

}  // namespace radarcal
