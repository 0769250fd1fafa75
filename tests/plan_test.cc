// Route planning: the expected bound of a route against the bound at the truth
// of simulated flights of it, the floor sigma_A / sqrt(N) in the known-track
// case, the route files (route.csv, mission.plan) and the planner.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "radarcal/core/angles.h"
#include "radarcal/io/csv.h"
#include "radarcal/plan/expected_bound.h"
#include "radarcal/plan/route_files.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/simulated_crlb.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::LoadProblem;
using testing::SimulateOrFail;

// The paper's 3-radar problem with every radar's sensor fixed: sigmas 1 m and
// 1 deg, the rates of the square network's helper (2, 1, 1.5 Hz).
Problem FixedPaperProblem(double range_sigma_m) {
  Problem problem = LoadProblem("paper_3radar");
  const double rates[] = {2.0, 1.0, 1.5};
  for (size_t r = 0; r < problem.radars.size(); ++r) {
    SensorModel& s = problem.radars[r].sensor;
    s.range_sigma_m = Distribution::Fixed(range_sigma_m);
    s.azimuth_sigma_deg = Distribution::Fixed(1.0);
    s.scan_rate_hz = Distribution::Fixed(rates[r]);
  }
  return problem;
}

FlightPath PathOf(const Route& route) {
  FlightPath path;
  std::string error;
  EXPECT_TRUE(FlightPath::FromRoute(route, &path, &error)) << error;
  return path;
}

TEST(ExpectedBound, MatchesTheBoundAtTheTruthOverSeeds) {
  const Problem problem = FixedPaperProblem(1.0);
  const FlightPath path = PathOf(problem.route);
  const BatchModel model;
  const ExpectedBound expected = ComputeExpectedBound(
      NetworkOfProblem(problem), NominalFromProblem(problem), path, model);
  ASSERT_FALSE(expected.singular);
  constexpr int kSeeds = 6;
  std::vector<double> mean_square(problem.radars.size(), 0.0);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    const CrlbResult truth = CrlbAtTruth(SimulateOrFail(problem, seed), model);
    for (size_t r = 0; r < mean_square.size(); ++r)
      mean_square[r] += std::pow(truth.azimuth_bias_sigma_rad[r], 2) / kSeeds;
  }
  for (size_t r = 0; r < mean_square.size(); ++r) {
    const double ratio =
        expected.radars[r].azimuth_bias_sigma_rad / std::sqrt(mean_square[r]);
    EXPECT_NEAR(ratio, 1.0, 0.02) << problem.radars[r].id;
    // Inside the common coverage the whole flight: the bound is near the
    // floor, never below it.
    EXPECT_GE(expected.radars[r].azimuth_bias_sigma_rad,
              expected.radars[r].floor_rad);
    EXPECT_LT(expected.radars[r].azimuth_bias_sigma_rad,
              1.2 * expected.radars[r].floor_rad);
  }
}

TEST(ExpectedBound, KnownTrackReachesTheFloor) {
  // Ranges of a micrometre fix the track: the bound is sigma_A / sqrt(N), and
  // N is the rate times the flight time.
  const Problem problem = FixedPaperProblem(1e-6);
  const FlightPath path = PathOf(problem.route);
  BatchModel model;
  model.target_height_m = 20.0;
  const std::vector<NominalRadar> nominal = NominalFromProblem(problem);
  const ExpectedBound expected =
      ComputeExpectedBound(NetworkOfProblem(problem), nominal, path, model);
  for (size_t r = 0; r < nominal.size(); ++r) {
    const ExpectedRadarBound& b = expected.radars[r];
    EXPECT_EQ(b.detections,
              static_cast<int>(std::floor(
                  path.duration_s() * nominal[r].scan_rate_hz + 0.5)));
    EXPECT_NEAR(b.floor_rad, DegToRad(1.0) / std::sqrt(b.detections), 1e-15);
    EXPECT_NEAR(b.azimuth_bias_sigma_rad / b.floor_rad, 1.0, 1e-3);
  }
}

TEST(ExpectedBound, NominalOfDrawnSensorsIsTheirRootMeanSquare) {
  const Problem problem = LoadProblem("paper_3radar");
  const NominalRadar n = NominalFromProblem(problem)[0];
  // choice{0.8, 1.0, 1.2, 1.4} deg, {0.6, 0.8, 1.0, 1.2} m, {2, 1, 1.5, 0.5}
  EXPECT_NEAR(RadToDeg(n.azimuth_sigma_rad), std::sqrt(5.04 / 4.0), 1e-9);
  EXPECT_NEAR(n.range_sigma_m, std::sqrt(3.44 / 4.0), 1e-9);
  EXPECT_NEAR(n.scan_rate_hz, 4.0 / (0.5 + 1.0 + 1.0 / 1.5 + 2.0), 1e-9);
  EXPECT_EQ(n.detection_range_m, 2500.0);
}

TEST(ExpectedBound, OutOfRangeRadarHasNoDetections) {
  Problem problem = FixedPaperProblem(1.0);
  problem.faults.detection_range_m = 1300.0;
  problem.radars[2].position_enu_m = {0.0, 5000.0, 2.0};
  const ExpectedBound expected = ComputeExpectedBound(
      NetworkOfProblem(problem), NominalFromProblem(problem),
      PathOf(problem.route), BatchModel());
  EXPECT_EQ(expected.radars[2].detections, 0);
  EXPECT_TRUE(std::isnan(expected.radars[2].floor_rad));
  EXPECT_GT(expected.radars[0].detections, 0);
  EXPECT_LT(expected.radars[0].coverage_s, PathOf(problem.route).duration_s());
}

// A network about an origin near Gdansk, and a zig-zag route over it.
Network OriginNetwork() {
  Network network;
  network.origin = GeodeticPoint{54.3520, 18.6466, 12.0};
  for (int r = 0; r < 3; ++r) {
    RadarSite site;
    site.id = "R" + std::to_string(r + 1);
    site.position_enu_m = {1000.0 * std::cos(2.1 * r),
                           1000.0 * std::sin(2.1 * r), 2.0};
    network.radars.push_back(site);
  }
  return network;
}

Route ZigZag() {
  Route route;
  route.waypoints_enu_m = {{-500, -300}, {400, -200}, {-300, 400}, {600, 700}};
  route.speed_mps = 8.0;
  route.height_m = 25.0;
  route.turn_radius_m = 40.0;
  return route;
}

class RouteFilesTest : public testing::TempDirTest {
 protected:
  std::string WriteFile(const std::string& name, const std::string& text) {
    std::ofstream(Dir(name)) << text;
    return Dir(name);
  }
  // Reads `path` with a 40 m turn radius; the error when it fails.
  std::string ReadError(const std::string& path) {
    RouteReadOptions options;
    options.turn_radius_m = 40.0;
    Route route;
    std::string error;
    EXPECT_FALSE(ReadRouteFile(path, OriginNetwork(), options, &route, &error));
    return error;
  }
};

void ExpectSameRoute(const Route& a, const Route& b, double tolerance_m) {
  ASSERT_EQ(a.waypoints_enu_m.size(), b.waypoints_enu_m.size());
  for (size_t i = 0; i < a.waypoints_enu_m.size(); ++i) {
    EXPECT_NEAR((a.waypoints_enu_m[i] - b.waypoints_enu_m[i]).norm(), 0.0,
                tolerance_m)
        << i;
  }
  EXPECT_NEAR(a.speed_mps, b.speed_mps, 1e-3);
  EXPECT_NEAR(a.height_m, b.height_m, std::max(tolerance_m, 1e-3));
  EXPECT_TRUE(b.heights_m.empty());
}

TEST_F(RouteFilesTest, RouteCsvRoundTripsWithSpeedFromTheTimes) {
  const Network network = OriginNetwork();
  const Route route = ZigZag();
  const std::string csv = RouteCsv(route, PathOf(route), network.origin);
  RouteReadOptions options;
  options.turn_radius_m = 40.0;
  Route back;
  std::string error;
  ASSERT_TRUE(ReadRouteFile(WriteFile("route.csv", csv), network, options,
                            &back, &error))
      << error;
  ExpectSameRoute(route, back, 0.006);
  // The WGS-84 columns alone give the same route.
  std::string geodetic = "lat_deg,lon_deg,height_m,time_s\n";
  CsvTable table;
  ASSERT_TRUE(ReadCsv(Dir("route.csv"), &table, &error));
  for (const CsvRow& row : table.rows) {
    geodetic += row.fields[5] + "," + row.fields[6] + "," + row.fields[7] +
                "," + row.fields[1] + "\n";
  }
  ASSERT_TRUE(ReadRouteFile(WriteFile("geo.csv", geodetic), network, options,
                            &back, &error))
      << error;
  ExpectSameRoute(route, back, 0.01);
}

TEST_F(RouteFilesTest, MissionPlanRoundTrips) {
  const Network network = OriginNetwork();
  const Route route = ZigZag();
  const std::string plan =
      MissionPlanJson(route, *network.origin, Eigen::Vector3d(-800, 0, 0));
  nlohmann::json json = nlohmann::json::parse(plan);
  EXPECT_EQ(json["fileType"], "Plan");
  EXPECT_EQ(json["mission"]["cruiseSpeed"], 8.0);
  // Takeoff, speed, 4 waypoints, return to launch.
  ASSERT_EQ(json["mission"]["items"].size(), 7u);
  EXPECT_EQ(json["mission"]["items"][0]["command"], 22);
  EXPECT_EQ(json["mission"]["items"][2]["command"], 16);
  // Relative to a home at the origin's height (the ENU plane rises above the
  // ellipsoid by d^2 / 2R, 5 cm at 800 m).
  EXPECT_NEAR(json["mission"]["items"][2]["params"][6].get<double>(), 25.0,
              0.1);
  EXPECT_NEAR(json["mission"]["plannedHomePosition"][2].get<double>(), 12.0,
              0.1);
  RouteReadOptions options;
  options.turn_radius_m = 40.0;
  Route back;
  std::string error;
  ASSERT_TRUE(ReadRouteFile(WriteFile("mission.plan", plan), network, options,
                            &back, &error))
      << error;
  ExpectSameRoute(route, back, 1e-6);
}

TEST_F(RouteFilesTest, BadRoutesNameTheFileAndTheLine) {
  EXPECT_EQ(ReadError(WriteFile("a.csv", "east_m,north_m\n0,0\n100,x\n")),
            Dir("a.csv") + ":3: north_m is not a finite number");
  EXPECT_EQ(ReadError(WriteFile("b.csv", "# route\nx_m,y_m\n0,0\n")),
            Dir("b.csv") +
                ":2: needs columns east_m,north_m (ENU) or lat_deg,lon_deg "
                "(WGS-84)");
  EXPECT_EQ(ReadError(WriteFile("c.csv", "east_m,north_m\n0,0\n")),
            Dir("c.csv") + ":0: a route needs 2 or more waypoints");
  EXPECT_EQ(
      ReadError(WriteFile("d.csv", "east_m,north_m,time_s\n0,0,5\n100,0,5\n")),
      Dir("d.csv") + ":3: time_s must increase from row to row");
  EXPECT_NE(ReadError(WriteFile("e.csv", "east_m,north_m\n0,0\n100,0\n0,0\n"))
                .find(":0: route: the route reverses direction at waypoint 1"),
            std::string::npos);
  nlohmann::json plan = nlohmann::json::parse(
      MissionPlanJson(ZigZag(), *OriginNetwork().origin, {0, 0, 0}));
  plan["mission"]["items"][3]["command"] = 19;  // loiter
  EXPECT_EQ(ReadError(WriteFile("f.plan", plan.dump())),
            Dir("f.plan") +
                ":/mission/items/3/command: unsupported MAVLink command 19 "
                "(waypoint 16, takeoff 22, speed 178, return 20, land 21)");
  plan["mission"]["items"][3]["command"] = 16;
  plan["mission"]["items"][3]["frame"] = 10;
  EXPECT_NE(ReadError(WriteFile("g.plan", plan.dump()))
                .find(":/mission/items/3/frame: only frames"),
            std::string::npos);
  plan["fileType"] = "Mission";
  EXPECT_EQ(ReadError(WriteFile("h.plan", plan.dump())),
            Dir("h.plan") +
                ":/fileType: must be \"Plan\" (a QGroundControl plan file)");
}

}  // namespace
}  // namespace radarcal
