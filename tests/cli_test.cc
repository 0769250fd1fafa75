// The command line end to end: help, simulate (byte-identical for a seed),
// calibrate (both estimators, its three output files), apply (Eq. 24, other
// columns intact), crlb, and exit code 3 when the estimator relied on fails.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "radarcal/core/angles.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::Slurp;

class CliTest : public testing::TempDirTest {
 protected:
  testing::CliResult Run(const std::vector<std::string>& args) {
    return RunCli(args);
  }
};

TEST_F(CliTest, HelpListsCommandsAndFlagsWithDefaults) {
  const testing::CliResult help = Run({"--help"});
  EXPECT_EQ(help.code, 0);
  for (const char* command : {"demo", "simulate", "calibrate", "apply", "study",
                              "merge", "crlb", "bench"}) {
    EXPECT_NE(help.out.find(command), std::string::npos) << command;
  }
  const testing::CliResult calibrate = Run({"help", "calibrate"});
  EXPECT_EQ(calibrate.code, 0);
  EXPECT_NE(calibrate.out.find("--estimator (string, default: batch)"),
            std::string::npos)
      << calibrate.out;
  EXPECT_NE(calibrate.out.find("--knot_interval_s (double, default: 1)"),
            std::string::npos);
  EXPECT_NE(calibrate.out.find("seconds"), std::string::npos);
  EXPECT_EQ(Run({"frobnicate"}).code, 2);
  EXPECT_EQ(Run({}).code, 2);
}

TEST_F(CliTest, SimulateIsByteIdenticalForASeedAndDiffersAcrossSeeds) {
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(Run({"simulate", "--seed=9", "--output_dir=" + Dir(name)}).code,
              0);
  }
  ASSERT_EQ(Run({"simulate", "--seed=10", "--output_dir=" + Dir("c")}).code, 0);
  for (const char* file : {"network.json", "measurements.csv", "truth.json",
                           "trajectory_truth.csv"}) {
    const std::string a = Slurp(Dir("a") + "/" + file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_EQ(a, Slurp(Dir("b") + "/" + file)) << file;
  }
  EXPECT_NE(Slurp(Dir("a") + "/measurements.csv"),
            Slurp(Dir("c") + "/measurements.csv"));
  EXPECT_NE(Slurp(Dir("a") + "/truth.json"), Slurp(Dir("c") + "/truth.json"));
}

TEST_F(CliTest, CalibrateBothThenApplyCorrectsTheAzimuths) {
  ASSERT_EQ(Run({"simulate", "--seed=3", "--output_dir=" + Dir("sim")}).code,
            0);
  const testing::CliResult calibrate =
      Run({"calibrate", "--network=" + Dir("sim") + "/network.json",
           "--measurements=" + Dir("sim") + "/measurements.csv",
           "--output_dir=" + Dir("out"), "--estimator=both", "--epoch_deltas"});
  ASSERT_EQ(calibrate.code, 0) << calibrate.err;
  EXPECT_NE(calibrate.out.find("batch corr"), std::string::npos);
  const nlohmann::json calibration =
      nlohmann::json::parse(Slurp(Dir("out") + "/calibration.json"));
  const nlohmann::json truth =
      nlohmann::json::parse(Slurp(Dir("sim") + "/truth.json"));
  ASSERT_EQ(calibration["results"].size(), 2u);
  EXPECT_EQ(calibration["results"][0]["estimator"], "batch");
  EXPECT_EQ(calibration["results"][1]["estimator"], "epoch_average");
  for (const nlohmann::json& result : calibration["results"]) {
    EXPECT_EQ(result["status"], "converged");
    for (size_t r = 0; r < 4; ++r) {
      const double correction = result["radars"][r]["azimuth_correction_deg"];
      const double expected = truth["radars"][r]["expected_correction_deg"];
      EXPECT_NEAR(correction, expected, 0.25)
          << result["estimator"] << " radar " << r;
      EXPECT_GT(
          result["radars"][r]["azimuth_correction_sigma_deg"].get<double>(),
          0.0);
    }
  }
  EXPECT_EQ(Slurp(Dir("out") + "/trajectory.csv")
                .rfind("time_s,east_m,north_m,up_m", 0),
            0u);
  EXPECT_EQ(
      Slurp(Dir("out") + "/residuals.csv")
          .rfind("time_s,radar_id,range_residual_m,azimuth_residual_deg", 0),
      0u);
  EXPECT_EQ(Slurp(Dir("out") + "/epoch_deltas.csv")
                .rfind("time_s,radar_id,delta_deg", 0),
            0u);

  const testing::CliResult apply =
      Run({"apply", "--calibration=" + Dir("out") + "/calibration.json",
           "--measurements=" + Dir("sim") + "/measurements.csv",
           "--output=" + Dir("corrected.csv")});
  ASSERT_EQ(apply.code, 0) << apply.err;
  // Every row keeps its time, radar and range; its azimuth moves by that
  // radar's correction (Eq. 24), so the corrected azimuth is the noisy true
  // azimuth.
  std::istringstream before(Slurp(Dir("sim") + "/measurements.csv"));
  std::istringstream after(Slurp(Dir("corrected.csv")));
  std::string a, b;
  std::getline(before, a);
  std::getline(after, b);
  EXPECT_EQ(a, b);
  std::map<std::string, double> correction;
  for (const nlohmann::json& r : calibration["results"][0]["radars"]) {
    correction[r["id"]] = r["azimuth_correction_deg"];
  }
  int rows = 0;
  while (std::getline(before, a) && std::getline(after, b)) {
    const size_t cut_a = a.rfind(','), cut_b = b.rfind(',');
    EXPECT_EQ(a.substr(0, cut_a), b.substr(0, cut_b));
    const std::string radar = a.substr(
        a.find(',') + 1, a.find(',', a.find(',') + 1) - a.find(',') - 1);
    const double delta =
        std::stod(b.substr(cut_b + 1)) - std::stod(a.substr(cut_a + 1));
    EXPECT_NEAR(std::remainder(delta - correction[radar], 360.0), 0.0, 2e-9)
        << a;
    ++rows;
  }
  EXPECT_GT(rows, 2000);
}

TEST_F(CliTest, CrlbForAProblemAndForALog) {
  const testing::CliResult problem =
      Run({"crlb", "--seed=2", "--output_dir=" + Dir("c")});
  ASSERT_EQ(problem.code, 0) << problem.err;
  const nlohmann::json bound =
      nlohmann::json::parse(Slurp(Dir("c") + "/crlb.json"));
  ASSERT_EQ(bound["radars"].size(), 4u);
  for (const nlohmann::json& r : bound["radars"]) {
    EXPECT_GT(r["crlb_deg"].get<double>(), 0.01);
    EXPECT_LT(r["crlb_deg"].get<double>(), 0.2);
  }
  ASSERT_EQ(Run({"simulate", "--seed=2", "--output_dir=" + Dir("sim")}).code,
            0);
  const testing::CliResult log =
      Run({"crlb", "--network=" + Dir("sim") + "/network.json",
           "--measurements=" + Dir("sim") + "/measurements.csv",
           "--output_dir=" + Dir("d")});
  ASSERT_EQ(log.code, 0) << log.err;
  const nlohmann::json at_estimate =
      nlohmann::json::parse(Slurp(Dir("d") + "/crlb.json"));
  for (size_t r = 0; r < 4; ++r) {
    // The bound at the estimate with estimated sigmas is close to the one at
    // the truth.
    EXPECT_NEAR(at_estimate["radars"][r]["crlb_deg"].get<double>() /
                    bound["radars"][r]["crlb_deg"].get<double>(),
                1.0, 0.15);
  }
}

TEST_F(CliTest, EstimationFailureExitsThreeWithNoNumbers) {
  std::ofstream(Dir("network.json")) << R"({"radars": [
      {"id": "A", "east_m": 0, "north_m": 0, "up_m": 2},
      {"id": "B", "east_m": 1000, "north_m": 0, "up_m": 2}]})";
  std::ofstream csv(Dir("measurements.csv"));
  csv << "time_s,radar_id,range_m,azimuth_deg\n";
  for (int i = 0; i < 20; ++i)
    csv << i << ",A,800,10\n" << 100 + i << ",B,700,300\n";
  csv.close();
  const testing::CliResult result =
      Run({"calibrate", "--network=" + Dir("network.json"),
           "--measurements=" + Dir("measurements.csv"),
           "--output_dir=" + Dir("out")});
  EXPECT_EQ(result.code, 3) << result.out << result.err;
  const nlohmann::json calibration =
      nlohmann::json::parse(Slurp(Dir("out") + "/calibration.json"));
  EXPECT_EQ(calibration["results"][0]["status"], "failed");
  EXPECT_TRUE(calibration["results"][0]["radars"][0]["azimuth_correction_deg"]
                  .is_null());
  EXPECT_FALSE(std::filesystem::exists(Dir("out") + "/trajectory.csv"));
}

// With two estimators the exit code follows batch, the one the user relies
// on; a baseline that cannot run is reported in its own result and on stderr.
class TwoEstimatorExitTest : public CliTest {
 protected:
  // The paper 4-radar flight of seed 3 in `folder`; with `split`, R1 keeps only
  // the second half of its detections and R4 only the first, so at no time do
  // all four radars have readings around it (no common epoch for the paper's
  // method), while three always see the drone together (enough for batch).
  void WriteFlight(const std::string& folder, bool split) {
    flight_ = testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 3);
    FlightLog log = flight_.log;
    if (split) {
      const double half_s = flight_.truth.flight_duration_s / 2.0;
      std::vector<Measurement> kept;
      for (const Measurement& m : log.measurements) {
        const std::string& id = log.network.radars[m.radar].id;
        if ((id == "R1" && m.time_s < half_s) ||
            (id == "R4" && m.time_s > half_s))
          continue;
        kept.push_back(m);
      }
      log.measurements = kept;
    }
    std::filesystem::create_directories(Dir(folder));
    std::string error;
    ASSERT_TRUE(
        WriteNetwork(Dir(folder) + "/network.json", log.network, &error))
        << error;
    ASSERT_TRUE(
        WriteMeasurements(Dir(folder) + "/measurements.csv", log, &error))
        << error;
  }

  testing::CliResult Calibrate(const std::string& folder,
                               const std::string& estimator,
                               const std::string& out,
                               const std::string& extra = "") {
    std::vector<std::string> args = {
        "calibrate", "--network=" + Dir(folder) + "/network.json",
        "--measurements=" + Dir(folder) + "/measurements.csv",
        "--output_dir=" + Dir(out), "--estimator=" + estimator};
    if (!extra.empty()) args.push_back(extra);
    return Run(args);
  }

  nlohmann::json Results(const std::string& out) {
    return nlohmann::json::parse(Slurp(Dir(out) + "/calibration.json"))
        .at("results");
  }

  SimulatedFlight flight_;
};

TEST_F(TwoEstimatorExitTest, BaselineThatCannotRunExitsZeroWhenBatchWorks) {
  WriteFlight("split", true);
  const testing::CliResult both = Calibrate("split", "both", "out");
  EXPECT_EQ(both.code, 0) << both.out << both.err;
  EXPECT_NE(both.err.find("radarcal: epoch_average failed: no common epochs"),
            std::string::npos)
      << both.err;
  EXPECT_EQ(both.err.find("batch failed"), std::string::npos) << both.err;
  const nlohmann::json results = Results("out");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0]["estimator"], "batch");
  EXPECT_EQ(results[0]["status"], "converged");
  EXPECT_EQ(results[1]["estimator"], "epoch_average");
  EXPECT_EQ(results[1]["status"], "failed");
  EXPECT_NE(results[1]["message"].get<std::string>().find("no common epochs"),
            std::string::npos);
  for (size_t r = 0; r < 4; ++r) {
    const double expected = RadToDeg(-flight_.truth.radars[r].azimuth_bias_rad);
    EXPECT_NEAR(results[0]["radars"][r]["azimuth_correction_deg"].get<double>(),
                expected, 0.25)
        << "radar " << r;
    EXPECT_TRUE(results[1]["radars"][r]["azimuth_correction_deg"].is_null());
  }
  EXPECT_TRUE(std::filesystem::exists(Dir("out") + "/trajectory.csv"));
  EXPECT_TRUE(std::filesystem::exists(Dir("out") + "/residuals.csv"));

  // Asked for alone, the baseline is what the user relies on.
  const testing::CliResult alone = Calibrate("split", "epoch_average", "alone");
  EXPECT_EQ(alone.code, 3) << alone.out << alone.err;
  EXPECT_EQ(Results("alone")[0]["status"], "failed");
}

TEST_F(TwoEstimatorExitTest, BatchFailureExitsThreeEvenWhenTheBaselineWorks) {
  WriteFlight("full", false);
  // One Levenberg-Marquardt iteration cannot converge on this flight.
  const testing::CliResult both =
      Calibrate("full", "both", "out", "--max_iterations=1");
  EXPECT_EQ(both.code, 3) << both.out << both.err;
  EXPECT_EQ(both.err.rfind("radarcal: batch failed: ", 0), 0u) << both.err;
  EXPECT_EQ(both.err.find("epoch_average failed"), std::string::npos)
      << both.err;
  const nlohmann::json results = Results("out");
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0]["status"], "failed");
  EXPECT_EQ(results[1]["status"], "converged");
  EXPECT_FALSE(std::filesystem::exists(Dir("out") + "/trajectory.csv"));
}

// Out of memory is a message and exit 3, not an abort, and the output folder
// the command would have created is not left behind. The child runs with its
// address space capped far below what this 500,000-row flight needs.
TEST_F(CliTest, OutOfMemoryExitsThreeAndLeavesNoFolder) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space, so "
                  "an address-space cap cannot stand for a small memory here";
#endif
  Problem problem = testing::LoadProblem("paper_4radar");
  for (ProblemRadar& radar : problem.radars)
    radar.sensor.scan_rate_hz = Distribution::Fixed(10.0);
  std::vector<Eigen::Vector2d>& w = problem.route.waypoints_enu_m;
  const std::vector<Eigen::Vector2d> loop(w.begin() + 1, w.end() - 1);
  w.pop_back();
  for (int lap = 0; lap < 19; ++lap)
    w.insert(w.end(), loop.begin(), loop.end());
  w.push_back({39.0, 600.0});
  const SimulatedFlight flight = testing::SimulateOrFail(problem, 1);
  ASSERT_GT(flight.log.measurements.size(), 500000u);
  std::string error;
  ASSERT_TRUE(WriteNetwork(Dir("network.json"), flight.log.network, &error));
  ASSERT_TRUE(WriteMeasurements(Dir("measurements.csv"), flight.log, &error));
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit cap = {160u << 20, 160u << 20};
    setrlimit(RLIMIT_AS, &cap);
    const int err =
        open(Dir(".stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(err, 2);
    const int out = open("/dev/null", O_WRONLY);
    dup2(out, 1);
    const std::string network = "--network=" + Dir("network.json");
    const std::string measurements =
        "--measurements=" + Dir("measurements.csv");
    const std::string output = "--output_dir=" + Dir("out");
    execl(RADARCAL_BINARY, RADARCAL_BINARY, "calibrate", network.c_str(),
          measurements.c_str(), output.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 3);
  EXPECT_EQ(Slurp(Dir(".stderr")),
            "radarcal: calibrate: out of memory (the input is too large for "
            "this machine's memory)\n");
  EXPECT_FALSE(std::filesystem::exists(Dir("out")));
}

}  // namespace
}  // namespace radarcal
