// Multi-target scenes (sim/scene.h): other targets and false tracks scanned by
// the same radars with the same sensor model, then every radar's detections
// cut into tracks and numbered by that radar's own tracker.
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "radarcal/core/angles.h"
#include "radarcal/sim/simulator.h"

namespace radarcal {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Stream index bases below kSceneStreamOffset's: radar r's scans of object k
// draw from DeriveSeed(DeriveSeed(seed, base + r + 1), k).
constexpr std::uint64_t kSceneObjectScans = 0x100;
constexpr std::uint64_t kSceneFalseTracks = 0x1000;
constexpr std::uint64_t kSceneTrackBreaks = 0x2000;

// One object of the scene besides the friend: a target that every radar may
// see, or a false track that only `only_radar` reports.
struct SceneObject {
  std::string label;
  FlightPath path;
  double start_s = 0.0;
  UniformRange track_pieces{1.0, 1.0};
  int only_radar = -1;  // -1: every radar
};

double Draw(const UniformRange& range, Rng* rng) {
  return range.low + (range.high - range.low) * rng->Uniform();
}

// A straight leg from `start` (ENU, up = height) heading `heading_rad`
// (clockwise from north) at `speed_mps` for `duration_s`.
FlightPath StraightLeg(const Eigen::Vector2d& start, double height_m,
                       double heading_rad, double speed_mps,
                       double duration_s) {
  Route route;
  const double length_m = std::max(speed_mps * duration_s, 1.0);
  route.waypoints_enu_m = {
      start, start + length_m * Eigen::Vector2d(std::sin(heading_rad),
                                                std::cos(heading_rad))};
  route.speed_mps = std::max(speed_mps, 0.01);
  route.height_m = height_m;
  route.turn_radius_m = 0.0;
  FlightPath path;
  std::string why;
  FlightPath::FromRoute(route, &path, &why);  // two distinct points: valid
  return path;
}

// The scene's targets, in file order (copy by copy), drawn from `rng`.
void AddTargets(const Scene& scene, double flight_s, Rng* rng,
                std::vector<SceneObject>* objects) {
  for (const SceneTarget& target : scene.targets) {
    for (int copy = 0; copy < target.count; ++copy) {
      SceneObject object;
      object.label = target.label;
      object.track_pieces = target.track_pieces;
      if (!target.random) {
        std::string why;
        FlightPath::FromRoute(target.route, &object.path, &why);
        object.start_s = target.start_s + copy * target.spacing_s;
      } else {
        const Eigen::Vector2d start(
            target.area_min.x() +
                (target.area_max.x() - target.area_min.x()) * rng->Uniform(),
            target.area_min.y() +
                (target.area_max.y() - target.area_min.y()) * rng->Uniform());
        const double heading_rad = 2.0 * kPi * rng->Uniform();
        const double speed_mps = Draw(target.speed_mps, rng);
        const double height_m = Draw(target.height_m, rng);
        const double duration_s = Draw(target.duration_s, rng);
        object.path =
            StraightLeg(start, height_m, heading_rad, speed_mps, duration_s);
        object.start_s = std::max(flight_s - duration_s, 0.0) * rng->Uniform();
      }
      objects->push_back(object);
    }
  }
}

// Radar r's false tracks: a Poisson number over the flight, each a straight
// leg about the radar that only it reports.
void AddFalseTracks(const FalseTrackModel& model, const ProblemRadar& radar,
                    int r, double flight_s, Rng* rng,
                    std::vector<SceneObject>* objects) {
  if (model.rate_per_min <= 0.0) return;
  const double mean = model.rate_per_min * flight_s / 60.0;
  // Poisson by exponential gaps (inverse transform of uniforms).
  double sum = 0.0;
  for (;;) {
    sum += -std::log(1.0 - rng->Uniform());
    if (sum > mean) break;
    SceneObject object;
    object.label = "false_track";
    object.only_radar = r;
    const double range_m = Draw(model.range_m, rng);
    const double bearing_rad = 2.0 * kPi * rng->Uniform();
    const Eigen::Vector2d start =
        radar.position_enu_m.head<2>() +
        range_m * Eigen::Vector2d(std::sin(bearing_rad), std::cos(bearing_rad));
    const double heading_rad = 2.0 * kPi * rng->Uniform();
    const double speed_mps = Draw(model.speed_mps, rng);
    const double duration_s = Draw(model.duration_s, rng);
    const double height_m = radar.position_enu_m.z() + 60.0 * rng->Uniform();
    object.path =
        StraightLeg(start, height_m, heading_rad, speed_mps, duration_s);
    object.start_s = std::max(flight_s - duration_s, 0.0) * rng->Uniform();
    objects->push_back(object);
  }
}

// One piece of one object's detections on one radar (row indices).
struct Piece {
  double start_s = 0.0;
  int object = 0;
  std::vector<size_t> rows;
};

// Cuts one object's rows on one radar (time order) into pieces: at every gap
// longer than kTrackBreakGapS, and at n - 1 distinct random rows (n uniform
// in the object's track_pieces, at most one piece per 5 detections).
void CutIntoPieces(const std::vector<size_t>& rows,
                   const std::vector<Measurement>& all, int object,
                   const UniformRange& pieces, Rng* rng,
                   std::vector<Piece>* out) {
  if (rows.empty()) return;
  const int low = static_cast<int>(pieces.low);
  const int high = static_cast<int>(pieces.high);
  int n = low + rng->Index(high - low + 1);
  n = std::max(1, std::min<int>(n, static_cast<int>(rows.size()) / 5));
  std::set<size_t> cuts;
  while (static_cast<int>(cuts.size()) < n - 1)
    cuts.insert(
        1 + static_cast<size_t>(rng->Index(static_cast<int>(rows.size()) - 1)));
  for (size_t i = 1; i < rows.size(); ++i) {
    if (all[rows[i]].time_s - all[rows[i - 1]].time_s > kTrackBreakGapS)
      cuts.insert(i);
  }
  Piece piece;
  piece.object = object;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (cuts.count(i) != 0) {
      out->push_back(piece);
      piece.rows.clear();
    }
    if (piece.rows.empty()) piece.start_s = all[rows[i]].time_s;
    piece.rows.push_back(rows[i]);
  }
  out->push_back(piece);
}

// Every radar numbers its pieces "1", "2", ... by first detection.
void NumberTracks(const Problem& problem, std::uint64_t seed,
                  const std::vector<SceneObject>& objects,
                  SimulatedFlight* flight) {
  std::vector<Measurement>& rows = flight->log.measurements;
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    std::map<int, std::vector<size_t>> by_object;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (rows[i].radar == static_cast<int>(r))
        by_object[flight->object[i]].push_back(i);
    }
    const std::uint64_t radar_seed =
        DeriveSeed(seed, kSceneStreamOffset + kSceneTrackBreaks + r + 1);
    std::vector<Piece> pieces;
    for (const auto& [object, object_rows] : by_object) {
      Rng rng(DeriveSeed(radar_seed, static_cast<std::uint64_t>(object)));
      const UniformRange range = object == 0 ? problem.scene.friend_track_pieces
                                             : objects[object - 1].track_pieces;
      CutIntoPieces(object_rows, rows, object, range, &rng, &pieces);
    }
    std::stable_sort(
        pieces.begin(), pieces.end(),
        [](const Piece& a, const Piece& b) { return a.start_s < b.start_s; });
    for (size_t p = 0; p < pieces.size(); ++p) {
      for (size_t row : pieces[p].rows)
        rows[row].track_id = std::to_string(p + 1);
    }
  }
}

}  // namespace

void AddScene(const Problem& problem, std::uint64_t seed,
              SimulatedFlight* flight) {
  const double flight_s = flight->path.duration_s();
  Rng rng(DeriveSeed(seed, kSceneStreamOffset));
  std::vector<SceneObject> objects;
  AddTargets(problem.scene, flight_s, &rng, &objects);
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    Rng false_rng(
        DeriveSeed(seed, kSceneStreamOffset + kSceneFalseTracks + r + 1));
    AddFalseTracks(problem.scene.false_tracks, problem.radars[r],
                   static_cast<int>(r), flight_s, &false_rng, &objects);
  }
  // The friend's rows first, then each object's, then one stable sort by
  // time: the friend's rows keep their order.
  std::vector<Measurement> rows = flight->log.measurements;
  std::vector<int> object_of(rows.size(), 0);
  std::vector<bool> clutter = flight->clutter;
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    const std::uint64_t radar_seed =
        DeriveSeed(seed, kSceneStreamOffset + kSceneObjectScans + r + 1);
    for (size_t k = 0; k < objects.size(); ++k) {
      const SceneObject& object = objects[k];
      if (object.only_radar >= 0 && object.only_radar != static_cast<int>(r))
        continue;
      ScanTarget(problem.radars[r], static_cast<int>(r),
                 flight->truth.radars[r], object.path, object.start_s, flight_s,
                 problem.faults, DeriveSeed(radar_seed, k + 1), &rows);
      object_of.resize(rows.size(), static_cast<int>(k + 1));
      clutter.resize(rows.size(), false);
    }
  }
  std::vector<size_t> order(rows.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return rows[a].time_s < rows[b].time_s;
  });
  flight->log.measurements.clear();
  flight->clutter.clear();
  flight->object.clear();
  for (size_t i : order) {
    flight->log.measurements.push_back(rows[i]);
    flight->clutter.push_back(clutter[i]);
    flight->object.push_back(object_of[i]);
  }
  flight->object_labels = {"friend"};
  for (const SceneObject& object : objects)
    flight->object_labels.push_back(object.label);
  NumberTracks(problem, seed, objects, flight);
}

}  // namespace radarcal
