// Multi-target scenes (problems/README.md, "Scenes"): besides the friend drone
// that flies the problem's route, a scene holds other targets (a second drone,
// a flock of slow targets, vehicles on a road), false tracks that one radar
// alone reports, and track breaks. Every radar numbers its own tracks
// ("1", "2", ... in order of their first detection), so track "7" of one radar
// has nothing to do with track "7" of another. A target's detections on a
// radar are split into pieces (track breaks) at random detections and at every
// gap longer than kTrackBreakGapS.
//
// Random streams: the scene's own draws (random targets, false track counts
// and shapes) and every (radar, target) scan stream derive from
// kSceneStreamOffset, so the friend's detections are those of the same
// problem without a scene, number for number. The problem file reads a scene
// (sim/problem.h) and the simulator flies it (sim/simulator.h, AddScene).
#ifndef RADARCAL_SIM_SCENE_H_
#define RADARCAL_SIM_SCENE_H_

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "radarcal/sim/route.h"

namespace radarcal {

inline constexpr std::uint64_t kSceneStreamOffset = 0x30000;
// A radar's tracker drops a track not seen for this long (s).
inline constexpr double kTrackBreakGapS = 10.0;

// A closed interval a scene draws uniformly from.
struct UniformRange {
  double low = 0.0;
  double high = 0.0;
};

// One group of other targets: either `count` copies of a route (copy i starts
// at start_s + i * spacing_s: vehicles on a road, a second drone), or `count`
// random straight legs inside an area (a flock of slow targets).
struct SceneTarget {
  std::string label;  // "second_drone", "bird", "car", ...
  bool random = false;
  Route route;  // not random: the route flown
  double start_s = 0.0;
  double spacing_s = 0.0;
  int count = 1;
  // random: a start point uniform in the box [area_min, area_max] (ENU m),
  // heading uniform, and these uniform draws.
  Eigen::Vector2d area_min = Eigen::Vector2d::Zero();
  Eigen::Vector2d area_max = Eigen::Vector2d::Zero();
  UniformRange speed_mps{1.0, 5.0};
  UniformRange height_m{5.0, 50.0};
  UniformRange duration_s{60.0, 300.0};
  // Pieces each radar's track of one target is broken into (integers).
  UniformRange track_pieces{1.0, 1.0};
};

// Tracks of nothing: per radar a Poisson number (rate_per_min over the
// flight), each a straight leg of its own that only this radar reports.
struct FalseTrackModel {
  double rate_per_min = 0.0;
  UniformRange duration_s{3.0, 20.0};
  UniformRange speed_mps{0.0, 20.0};
  UniformRange range_m{100.0, 2400.0};  // start slant range from the radar
};

struct Scene {
  bool enabled = false;  // the problem has a "scene": every row gets a track
  UniformRange friend_track_pieces{1.0, 1.0};
  std::vector<SceneTarget> targets;
  FalseTrackModel false_tracks;
};

}  // namespace radarcal

#endif  // RADARCAL_SIM_SCENE_H_
