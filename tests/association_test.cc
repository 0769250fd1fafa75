// Association of every radar's tracks with the friend drone: a second drone
// is rejected, broken tracks are joined, two equally long targets are an
// ambiguity (exit 3), a log without track ids is bad input (exit 2).
#include "radarcal/estimators/association.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "radarcal/core/angles.h"
#include "radarcal/sim/telemetry_sim.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;
using testing::SimulateOrFail;

// Friend rows kept and other rows taken.
struct Shares {
  int friend_rows = 0, friend_kept = 0, other_rows = 0, other_taken = 0;
};

Shares Count(const SimulatedFlight& flight, const Association& a) {
  Shares s;
  for (size_t i = 0; i < flight.object.size(); ++i) {
    const bool is_friend = flight.object[i] == 0;
    (is_friend ? s.friend_rows : s.other_rows) += 1;
    if (a.row_chosen[i]) (is_friend ? s.friend_kept : s.other_taken) += 1;
  }
  return s;
}

TEST(Association, RejectsASecondDroneAndJoinsBrokenTracks) {
  const SimulatedFlight flight =
      SimulateOrFail(LoadProblem("scene_second_drone"), 1);
  const Association a = AssociateFriend(flight.log, AssociationOptions());
  ASSERT_TRUE(a.ok()) << a.message;
  const Shares s = Count(flight, a);
  EXPECT_GT(s.other_rows, 1000);
  EXPECT_EQ(s.other_taken, 0);
  EXPECT_EQ(s.friend_kept, s.friend_rows);
  FlightLog with_log = flight.log;
  with_log.telemetry.fixes.resize(2);
  const FlightLog friend_log = FriendRows(with_log, a);
  EXPECT_EQ(static_cast<int>(friend_log.measurements.size()), s.friend_rows);
  EXPECT_EQ(friend_log.telemetry.fixes.size(), 2u);  // the drone log goes on
  // The friend's 3-10 pieces per radar are all chosen.
  int chosen = 0;
  for (const TrackAssessment& t : a.tracks) chosen += t.chosen ? 1 : 0;
  EXPECT_GE(chosen, 4 * 3);
  for (const TrackAssessment& t : a.tracks) {
    if (!t.chosen) EXPECT_FALSE(t.reason.empty());
  }
  // The compass-free vote finds every radar's bias to a fraction of a degree.
  for (size_t r = 0; r < flight.truth.radars.size(); ++r) {
    EXPECT_LT(std::abs(WrapToPi(a.vote_bias_rad[r] -
                                flight.truth.radars[r].azimuth_bias_rad)),
              DegToRad(0.5));
  }
}

TEST(Association, WithADroneLogIsAMatchingAgainstIt) {
  const SimulatedFlight flight =
      SimulateOrFail(LoadProblem("scene_second_drone"), 6);
  FlightLog log = flight.log;
  TelemetrySimOptions options;
  options.clock_offset_s = 10.0;
  log.telemetry = SimulateTelemetry(flight.path, 6, options);
  const Association a = AssociateFriend(log, AssociationOptions());
  ASSERT_TRUE(a.ok()) << a.message;
  EXPECT_EQ(a.message, "matched against the drone log");
  const Shares s = Count(flight, a);
  EXPECT_EQ(s.other_taken, 0);
  EXPECT_EQ(s.friend_kept, s.friend_rows);
}

TEST(Association, SpeedHintRejectsTheOthers) {
  const SimulatedFlight flight = SimulateOrFail(LoadProblem("scene_road"), 2);
  AssociationOptions options;
  options.min_speed_mps = 7.0;
  options.max_speed_mps = 13.0;
  const Association a = AssociateFriend(flight.log, options);
  ASSERT_TRUE(a.ok()) << a.message;
  int by_speed = 0;
  for (const TrackAssessment& t : a.tracks) by_speed += t.reason == "speed";
  EXPECT_GE(by_speed, 4 * 8 / 2);  // most car tracks (15 m/s) by the hint
  EXPECT_EQ(Count(flight, a).other_taken, 0);
}

// scene_second_drone with the second drone flying the friend's route
// mirrored north-south, as long as the friend.
nlohmann::json TwinDroneScene() {
  nlohmann::json j = nlohmann::json::parse(testing::Slurp(
      testing::kSourceDir + "/problems/scene_second_drone.json"));
  nlohmann::json route = j["route"];
  for (auto& point : route["waypoints_enu_m"]) {
    point[1] = -point[1].get<double>();
  }
  j["scene"]["targets"][0]["route"] = route;
  j["scene"]["targets"][0]["start_s"] = 0;
  return j;
}

TEST(Association, TwoEquallyLongTargetsAreAmbiguous) {
  const std::string path = ::testing::TempDir() + "/twin_scene.json";
  std::ofstream(path) << TwinDroneScene().dump();
  Problem problem;
  std::string error;
  ASSERT_TRUE(ReadProblem(path, &problem, &error)) << error;
  const SimulatedFlight flight = SimulateOrFail(problem, 4);
  const Association a = AssociateFriend(flight.log, AssociationOptions());
  EXPECT_EQ(a.status, AssociationStatus::kAmbiguous) << a.message;
  EXPECT_NE(a.message.find("either could be the friend"), std::string::npos);
  for (bool chosen : a.row_chosen) EXPECT_FALSE(chosen);
}

class AssociationCli : public testing::TempDirTest {};

TEST_F(AssociationCli, AmbiguityExitsThreeAndBadInputTwo) {
  const std::string problem = Dir("twin.json");
  std::ofstream(problem) << TwinDroneScene().dump();
  ASSERT_EQ(RunCli({"simulate", "--problem=" + problem, "--seed=4",
                    "--output_dir=" + Dir("sim")})
                .code,
            0);
  const std::string network = "--network=" + Dir("sim/network.json");
  const testing::CliResult ambiguous =
      RunCli({"calibrate", "--friend=auto", network,
              "--measurements=" + Dir("sim/measurements.csv"),
              "--output_dir=" + Dir("out")});
  EXPECT_EQ(ambiguous.code, 3) << ambiguous.err;
  EXPECT_NE(ambiguous.err.find("ambiguous"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(Dir("out/association.json")));
  EXPECT_FALSE(std::filesystem::exists(Dir("out/calibration.json")));
  // Without track ids: bad input, path:line, nothing written.
  std::ofstream(Dir("plain.csv"))
      << "time_s,radar_id,range_m,azimuth_deg\n0,R1,1000,10\n1,R2,900,20\n";
  const testing::CliResult plain = RunCli(
      {"calibrate", "--friend=auto", network,
       "--measurements=" + Dir("plain.csv"), "--output_dir=" + Dir("out2")});
  EXPECT_EQ(plain.code, 2);
  EXPECT_NE(plain.err.find("plain.csv:2: no track_id"), std::string::npos)
      << plain.err;
  EXPECT_FALSE(std::filesystem::exists(Dir("out2")));
}

}  // namespace
}  // namespace radarcal
