// Multi-target scenes: the friend's detections are those of the problem
// without the scene, every radar numbers its own tracks, each track follows
// one object, and the file's errors are reported with their pointer.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "radarcal/sim/problem.h"
#include "radarcal/sim/simulator.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;
using testing::SimulateOrFail;

TEST(Scene, FriendRowsAreTheCleanFlightsRows) {
  const Problem clean = LoadProblem("paper_4radar");
  for (const char* name : {"scene_second_drone", "scene_flock", "scene_road",
                           "scene_false_tracks", "scene_broken_tracks"}) {
    SCOPED_TRACE(name);
    const Problem scene = LoadProblem(name);
    ASSERT_TRUE(scene.scene.enabled);
    const SimulatedFlight a = SimulateOrFail(clean, 3);
    const SimulatedFlight b = SimulateOrFail(scene, 3);
    ASSERT_EQ(b.object.size(), b.log.measurements.size());
    std::vector<Measurement> friend_rows;
    for (size_t i = 0; i < b.object.size(); ++i) {
      EXPECT_FALSE(b.log.measurements[i].track_id.empty());
      if (b.object[i] == 0) friend_rows.push_back(b.log.measurements[i]);
    }
    ASSERT_EQ(friend_rows.size(), a.log.measurements.size());
    for (size_t i = 0; i < friend_rows.size(); ++i) {
      EXPECT_EQ(friend_rows[i].time_s, a.log.measurements[i].time_s);
      EXPECT_EQ(friend_rows[i].radar, a.log.measurements[i].radar);
      EXPECT_EQ(friend_rows[i].range_m, a.log.measurements[i].range_m);
      EXPECT_EQ(friend_rows[i].azimuth_rad, a.log.measurements[i].azimuth_rad);
    }
    EXPECT_GT(b.log.measurements.size(), a.log.measurements.size() - 1);
  }
}

TEST(Scene, TracksArePerRadarAndFollowOneObject) {
  const SimulatedFlight f =
      SimulateOrFail(LoadProblem("scene_second_drone"), 5);
  std::map<std::pair<int, std::string>, std::set<int>> objects;
  std::map<int, std::set<std::string>> friend_tracks;
  for (size_t i = 0; i < f.object.size(); ++i) {
    const Measurement& m = f.log.measurements[i];
    objects[{m.radar, m.track_id}].insert(f.object[i]);
    if (f.object[i] == 0) friend_tracks[m.radar].insert(m.track_id);
  }
  for (const auto& [key, set] : objects) EXPECT_EQ(set.size(), 1u);
  ASSERT_EQ(friend_tracks.size(), 4u);
  for (const auto& [radar, tracks] : friend_tracks) {
    EXPECT_GE(tracks.size(), 3u);
    EXPECT_LE(tracks.size(), 10u + 2u);          // + a break at a long gap
    EXPECT_EQ(objects.count({radar, "1"}), 1u);  // every radar has a "1"
  }
  EXPECT_EQ(f.object_labels.at(1), "second_drone");
  const SimulatedFlight g =
      SimulateOrFail(LoadProblem("scene_second_drone"), 5);
  ASSERT_EQ(g.log.measurements.size(), f.log.measurements.size());
  for (size_t i = 0; i < f.object.size(); ++i) {
    EXPECT_EQ(g.log.measurements[i].track_id, f.log.measurements[i].track_id);
    EXPECT_EQ(g.log.measurements[i].range_m, f.log.measurements[i].range_m);
  }
}

TEST(Scene, FalseTracksAreSeenByOneRadarOnly) {
  const SimulatedFlight f =
      SimulateOrFail(LoadProblem("scene_false_tracks"), 2);
  std::map<int, std::set<int>> radars_of;
  int false_rows = 0;
  for (size_t i = 0; i < f.object.size(); ++i) {
    radars_of[f.object[i]].insert(f.log.measurements[i].radar);
    if (f.object[i] > 0) ++false_rows;
  }
  EXPECT_GT(false_rows, 100);
  for (const auto& [object, radars] : radars_of) {
    if (object > 0) EXPECT_EQ(radars.size(), 1u) << object;
  }
}

TEST(Scene, BadSceneIsReportedWithItsPointer) {
  const std::string source =
      testing::kSourceDir + "/problems/scene_second_drone.json";
  nlohmann::json base = nlohmann::json::parse(testing::Slurp(source));
  struct Case {
    const char* pointer;
    nlohmann::json value;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"/scene/targets/0/random", nlohmann::json::object(),
       "/scene/targets/0: give exactly one of"},
      {"/scene/targets/0/count", 0, "/scene/targets/0/count: must lie in"},
      {"/scene/friend_track_pieces",
       {5, 2},
       "/scene/friend_track_pieces: must be [low, high]"},
      {"/scene/false_tracks",
       {{"rate_per_min", -1}},
       "/scene/false_tracks/rate_per_min"},
      {"/scene/colour", "red", "/scene/colour"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer);
    nlohmann::json j = base;
    j[nlohmann::json::json_pointer(c.pointer)] = c.value;
    const std::string path = ::testing::TempDir() + "/bad_scene.json";
    std::ofstream(path) << j.dump();
    Problem problem;
    std::string error;
    EXPECT_FALSE(ReadProblem(path, &problem, &error));
    EXPECT_NE(error.find(c.expected), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace radarcal
