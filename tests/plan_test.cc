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
#include "radarcal/plan/planner.h"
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

// The reader on a text in memory (the fuzz harness's entry): the name's
// ending picks the format, and messages carry the name.
TEST_F(RouteFilesTest, TextAndFileReadAlike) {
  const Network network = OriginNetwork();
  const std::string plan =
      MissionPlanJson(ZigZag(), *network.origin, Eigen::Vector3d(-800, 0, 0));
  RouteReadOptions options;
  options.turn_radius_m = 40.0;
  Route from_file, from_text;
  std::string error;
  ASSERT_TRUE(ReadRouteFile(WriteFile("text.plan", plan), network, options,
                            &from_file, &error))
      << error;
  ASSERT_TRUE(
      ParseRouteText(plan, "x.plan", network, options, &from_text, &error))
      << error;
  ExpectSameRoute(from_file, from_text, 0.0);
  EXPECT_FALSE(
      ParseRouteText(plan, "x.csv", network, options, &from_text, &error));
  EXPECT_EQ(error.rfind("x.csv:", 0), 0u) << error;
  ASSERT_TRUE(ParseRouteText("east_m,north_m\n0,0\n100,0\n", "r.csv", network,
                             options, &from_text, &error))
      << error;
  EXPECT_EQ(from_text.waypoints_enu_m.size(), 2u);
  EXPECT_FALSE(ParseRouteText("east_m,north_m\n0,0\n100,x\n", "r.csv", network,
                              options, &from_text, &error));
  EXPECT_EQ(error, "r.csv:3: north_m is not a finite number");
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

TEST_F(RouteFilesTest, KeepOutGeoJsonGivesEnuPolygonsOrAPointer) {
  const GeodeticPoint origin = *OriginNetwork().origin;
  std::vector<std::vector<Eigen::Vector2d>> polygons;
  std::string error;
  const std::string good =
      WriteFile("good.geojson",
                R"({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {}, "geometry": {"type": "Polygon",
         "coordinates": [[[18.6466, 54.3520], [18.6620, 54.3520],
                          [18.6620, 54.3610], [18.6466, 54.3520]]]}},
        {"type": "Feature", "geometry": {"type": "MultiPolygon",
         "coordinates": [[[[18.60, 54.30], [18.61, 54.30], [18.61, 54.31],
                           [18.60, 54.30]]]]}}]})");
  ASSERT_TRUE(ReadKeepOutGeoJson(good, origin, &polygons, &error)) << error;
  ASSERT_EQ(polygons.size(), 2u);
  ASSERT_EQ(polygons[0].size(), 4u);
  EXPECT_NEAR(polygons[0][0].norm(), 0.0, 0.01);  // the origin itself
  // 0.0154 deg of longitude at 54.35 N is about 1 km east.
  EXPECT_NEAR(polygons[0][1].x(), 1000.0, 5.0);
  EXPECT_NEAR(polygons[0][1].y(), 0.0, 1.0);
  const std::string point = WriteFile(
      "point.geojson",
      R"({"type": "FeatureCollection", "features": [{"type": "Feature",
          "geometry": {"type": "Point", "coordinates": [18.6, 54.3]}}]})");
  EXPECT_FALSE(ReadKeepOutGeoJson(point, origin, &polygons, &error));
  EXPECT_EQ(error, point +
                       ":/features/0/geometry: keep-out areas must be Polygon "
                       "or MultiPolygon geometries, got \"Point\"");
  const std::string ring = WriteFile(
      "ring.geojson",
      R"({"type": "Polygon", "coordinates": [[[18.6, 54.3], [18.7, 95],
          [18.7, 54.4], [18.6, 54.3]]]})");
  EXPECT_FALSE(ReadKeepOutGeoJson(ring, origin, &polygons, &error));
  EXPECT_EQ(
      error,
      ring + ":/coordinates/0/1: must be [lon_deg, lat_deg] within range");
}

// Radars at the given ENU points (2 m up), 1 m / 1 deg, 1 Hz, 2.5 km.
Network NetworkAt(const std::vector<Eigen::Vector2d>& points,
                  std::vector<NominalRadar>* nominal) {
  Network network;
  nominal->clear();
  for (size_t r = 0; r < points.size(); ++r) {
    RadarSite site;
    site.id = "R" + std::to_string(r + 1);
    site.position_enu_m = {points[r].x(), points[r].y(), 2.0};
    network.radars.push_back(site);
    NominalRadar n;
    n.azimuth_sigma_rad = DegToRad(1.0);
    n.detection_range_m = 2500.0;
    nominal->push_back(n);
  }
  return network;
}

PlanOptions Target(double tau_deg) {
  PlanOptions options;
  options.target_sigma_rad = DegToRad(tau_deg);
  options.grid_step_m = 100.0;
  return options;
}

void ExpectReachesTarget(const Plan& plan, double tau_deg) {
  ASSERT_EQ(plan.status, PlanStatus::kOk) << plan.message;
  for (const ExpectedRadarBound& b : plan.bound.radars) {
    EXPECT_LE(b.azimuth_bias_sigma_rad, DegToRad(tau_deg));
  }
  FlightPath path = PathOf(plan.route);
  EXPECT_NEAR(path.duration_s(), plan.flight_s, 1e-9);
}

TEST(Planner, CommonCoverageFliesPetalsNearTheFloor) {
  std::vector<NominalRadar> nominal;
  const Network network = NetworkAt(
      {{-1000, -1000}, {1000, -1000}, {1000, 1000}, {-1000, 1000}}, &nominal);
  nominal[2].scan_rate_hz = 0.5;  // the slowest radar sets the time
  const Plan plan = PlanCalibrationFlight(network, nominal, Target(0.1));
  ExpectReachesTarget(plan, 0.1);
  ASSERT_EQ(plan.clusters.size(), 1u);
  EXPECT_EQ(plan.clusters[0].shape, "petals");
  EXPECT_EQ(plan.clusters[0].radars.size(), 4u);
  // floor: (1 deg / 0.1 deg)^2 / 0.5 Hz = 200 s.
  EXPECT_NEAR(plan.floor_s, 200.0, 1e-9);
  EXPECT_GE(plan.flight_s, plan.floor_s);
  EXPECT_LE(plan.flight_s, 1.15 * (plan.floor_s + plan.transit_s));
  // The slowest radar sits at the target, the others are better.
  EXPECT_GT(plan.bound.radars[2].azimuth_bias_sigma_rad, DegToRad(0.095));
  EXPECT_LT(plan.bound.radars[0].azimuth_bias_sigma_rad, DegToRad(0.08));
}

// With a bearing harmonic in the model the petals cannot separate it from the
// bias (each radar sees a quarter of its bearings); the planner flies an
// orbit about each radar, and one loop of them brings every bound under tau
// where the petals' bound stays many times above it.
TEST(Planner, HarmonicModelFliesAnOrbitAboutEachRadar) {
  std::vector<NominalRadar> nominal;
  const Network network = NetworkAt(
      {{-1000, -1000}, {1000, -1000}, {1000, 1000}, {-1000, 1000}}, &nominal);
  PlanOptions options = Target(0.1);
  std::string why;
  ASSERT_TRUE(ParseAzimuthModelOption("harmonic", &options.model, &why));
  const Plan plan = PlanCalibrationFlight(network, nominal, options);
  ExpectReachesTarget(plan, 0.1);
  ASSERT_EQ(plan.clusters.size(), 1u);
  EXPECT_EQ(plan.clusters[0].shape, "orbits");
  // Each radar sees the drone at every bearing: no gap of 90 deg or more.
  const FlightPath path = PathOf(plan.route);
  for (const RadarSite& radar : network.radars) {
    std::vector<double> bearings;
    for (double t = 0.0; t < path.duration_s(); t += 2.0) {
      const Eigen::Vector3d d = path.Position(t) - radar.position_enu_m;
      if (d.norm() < 2500.0) bearings.push_back(std::atan2(d.x(), d.y()));
    }
    std::sort(bearings.begin(), bearings.end());
    double gap = bearings.front() + 2.0 * M_PI - bearings.back();
    for (size_t i = 1; i < bearings.size(); ++i)
      gap = std::max(gap, bearings[i] - bearings[i - 1]);
    EXPECT_LT(RadToDeg(gap), 90.0) << radar.id;
  }
  // The constant model's plan, petals, leaves the harmonic unseparated.
  const Plan petals = PlanCalibrationFlight(network, nominal, Target(0.1));
  ASSERT_EQ(petals.status, PlanStatus::kOk);
  const ExpectedBound bound = ComputeExpectedBound(
      network, nominal, PathOf(petals.route), options.model);
  for (const ExpectedRadarBound& b : bound.radars)
    EXPECT_GT(b.azimuth_bias_sigma_rad, DegToRad(0.3));
}

TEST(Planner, SeparatePairsAreVisitedInTurn) {
  std::vector<NominalRadar> nominal;
  const Network network =
      NetworkAt({{-1000, 0}, {1000, 0}, {9000, 0}, {11000, 0}}, &nominal);
  PlanOptions options = Target(0.1);
  options.takeoff_enu_m = {12000, 500};
  const Plan plan = PlanCalibrationFlight(network, nominal, options);
  ExpectReachesTarget(plan, 0.1);
  ASSERT_EQ(plan.clusters.size(), 2u);
  // Nearest first from the take-off in the east.
  EXPECT_EQ(plan.clusters[0].radars, (std::vector<int>{2, 3}));
  EXPECT_EQ(plan.clusters[1].radars, (std::vector<int>{0, 1}));
  for (const PlanCluster& c : plan.clusters) EXPECT_EQ(c.shape, "diamond");
  // From the take-off to the first pair, then about 10 km to the second.
  EXPECT_GT(plan.transit_s, 900.0);
  EXPECT_LE(plan.flight_s, 1.15 * (2.0 * plan.floor_s + plan.transit_s));
}

TEST(Planner, RefusesWhatNoFlightCanDo) {
  std::vector<NominalRadar> nominal;
  const Network network =
      NetworkAt({{-1000, 0}, {1000, 0}, {20000, 0}}, &nominal);
  Plan plan = PlanCalibrationFlight(network, nominal, Target(0.1));
  EXPECT_EQ(plan.status, PlanStatus::kNoSharedCoverage);
  EXPECT_NE(plan.message.find("with R3 at this height"), std::string::npos)
      << plan.message;

  const Network pair = NetworkAt({{-1000, 0}, {1000, 0}}, &nominal);
  PlanOptions options = Target(0.05);
  options.max_flight_s = 300.0;  // the floor alone is 400 s
  plan = PlanCalibrationFlight(pair, nominal, options);
  EXPECT_EQ(plan.status, PlanStatus::kUnreachable);
  EXPECT_NE(plan.message.find("floor alone: 400 s"), std::string::npos)
      << plan.message;

  options = Target(0.1);
  options.keep_out_enu_m = {
      {{-5000, -5000}, {5000, -5000}, {5000, 5000}, {-5000, 5000}}};
  plan = PlanCalibrationFlight(pair, nominal, options);
  EXPECT_EQ(plan.status, PlanStatus::kBlocked);
  EXPECT_NE(plan.message.find("keep-out"), std::string::npos) << plan.message;
}

TEST(Planner, KeepOutAreasAreAvoided) {
  std::vector<NominalRadar> nominal;
  const Network network = NetworkAt(
      {{-1000, -1000}, {1000, -1000}, {1000, 1000}, {-1000, 1000}}, &nominal);
  PlanOptions options = Target(0.1);
  // The southern half of the square is kept out.
  const std::vector<Eigen::Vector2d> south = {
      {-3000, -3000}, {3000, -3000}, {3000, -100}, {-3000, -100}};
  options.keep_out_enu_m = {south};
  options.takeoff_enu_m = {0, 500};
  Plan plan = PlanCalibrationFlight(network, nominal, options);
  ExpectReachesTarget(plan, 0.1);
  const FlightPath path = PathOf(plan.route);
  for (double t = 0.0; t < path.duration_s(); t += 1.0)
    EXPECT_FALSE(InsidePolygon(south, path.Position(t).head<2>())) << t;
  // A take-off beyond the area: the straight transit would cross it.
  options.takeoff_enu_m = {0, -2000};
  plan = PlanCalibrationFlight(network, nominal, options);
  EXPECT_EQ(plan.status, PlanStatus::kBlocked);
  EXPECT_NE(plan.message.find("crosses a keep-out area"), std::string::npos);
}

TEST(Planner, InsidePolygonUsesTheEvenOddRule) {
  const std::vector<Eigen::Vector2d> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(InsidePolygon(square, {1, 1}));
  EXPECT_FALSE(InsidePolygon(square, {3, 1}));
  EXPECT_FALSE(InsidePolygon(square, {1, -0.1}));
}

class PlanCliTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    std::ofstream(Dir("network.json"))
        << R"({"origin": {"lat_deg": 54.352, "lon_deg": 18.6466, "height_m": 10},
 "radars": [{"id": "R1", "east_m": -1000, "north_m": -1000, "up_m": 2},
  {"id": "R2", "east_m": 1000, "north_m": -1000, "up_m": 2},
  {"id": "R3", "east_m": 0, "north_m": 1000, "up_m": 2,
   "azimuth_sigma_deg": 1.5}]})";
  }
  // crlb_deg of every radar in a plan.json or crlb.json.
  std::vector<double> Bounds(const std::string& path) {
    std::vector<double> bounds;
    const nlohmann::json json = nlohmann::json::parse(testing::Slurp(path));
    for (const auto& r : json["radars"])
      bounds.push_back(r["crlb_deg"].get<double>());
    return bounds;
  }
};

TEST_F(PlanCliTest, PlanWritesAFlyableRouteWhoseBoundCrlbConfirms) {
  const std::string network = "--network=" + Dir("network.json");
  const testing::CliResult plan =
      RunCli({"plan", network, "--target_sigma_deg=0.1", "--scan_rate_hz=1.5",
              "--output_dir=" + Dir("plan")});
  ASSERT_EQ(plan.code, 0) << plan.err;
  for (const char* file : {"route.csv", "mission.plan", "route.kml",
                           "plan.json", "problem.json"}) {
    EXPECT_TRUE(std::filesystem::exists(Dir("plan/") + file)) << file;
  }
  const std::vector<double> planned = Bounds(Dir("plan/plan.json"));
  ASSERT_EQ(planned.size(), 3u);
  for (double b : planned) EXPECT_LE(b, 0.1);
  // R3 is the noisiest: it sets the time and sits at the target.
  EXPECT_GT(planned[2], 0.095);
  for (const char* route : {"route.csv", "mission.plan"}) {
    const testing::CliResult crlb =
        RunCli({"crlb", network, "--route=" + Dir("plan/") + route,
                "--scan_rate_hz=1.5", "--output_dir=" + Dir(route)});
    ASSERT_EQ(crlb.code, 0) << crlb.err;
    const std::vector<double> bound = Bounds(Dir(route) + "/crlb.json");
    for (size_t r = 0; r < bound.size(); ++r)
      EXPECT_NEAR(bound[r] / planned[r], 1.0, 0.01) << route << " " << r;
  }
  const testing::CliResult sim =
      RunCli({"simulate", network, "--route=" + Dir("plan/mission.plan"),
              "--scan_rate_hz=1.5", "--output_dir=" + Dir("sim")});
  ASSERT_EQ(sim.code, 0) << sim.err;
  EXPECT_TRUE(std::filesystem::exists(Dir("sim/measurements.csv")));
  const testing::CliResult study =
      RunCli({"simulate", "--problem=" + Dir("plan/problem.json"),
              "--output_dir=" + Dir("sim2")});
  EXPECT_EQ(study.code, 0) << study.err;
}

TEST_F(PlanCliTest, RefusalsExitWithCode2AndWriteNothing) {
  const std::string network = "--network=" + Dir("network.json");
  testing::CliResult r =
      RunCli({"plan", network, "--target_sigma_deg=0.05", "--max_flight_s=100",
              "--output_dir=" + Dir("out")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("longer than --max_flight_s=100 s"), std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(Dir("out")));
  std::ofstream(Dir("bad.csv")) << "east_m,north_m\n0,0\n10,nan\n";
  r = RunCli({"crlb", network, "--route=" + Dir("bad.csv")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(Dir("bad.csv") + ":3: north_m is not a finite number"),
            std::string::npos)
      << r.err;
  r = RunCli({"plan", network, "--target_sigma_deg=0.1", "--takeoff=54.3,nope",
              "--output_dir=" + Dir("out")});
  EXPECT_EQ(r.code, 2);
  // A keep-out area over the whole network.
  std::ofstream(Dir("all.geojson"))
      << R"({"type": "Polygon", "coordinates": [[[18.5, 54.2], [18.8, 54.2],
             [18.8, 54.5], [18.5, 54.5], [18.5, 54.2]]]})";
  r = RunCli({"plan", network, "--target_sigma_deg=0.1",
              "--keep_out=" + Dir("all.geojson"),
              "--output_dir=" + Dir("out")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("plan: the keep-out areas cover all the coverage"),
            std::string::npos)
      << r.err;
  // Detection ranges too short for any two radars to share coverage.
  r = RunCli({"plan", network, "--target_sigma_deg=0.1",
              "--detection_range_m=500", "--output_dir=" + Dir("out")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no other radar shares coverage with R1, R2, R3"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(std::filesystem::exists(Dir("out")));
}

}  // namespace
}  // namespace radarcal
