// Helpers shared by the test suites: a fresh temporary folder per test,
// whole-file reads, loading a shipped problem, simulating it, and running the
// radarcal CLI.
#ifndef RADARCAL_TESTS_TEST_UTIL_H_
#define RADARCAL_TESTS_TEST_UTIL_H_

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/model_choice.h"
#include "radarcal/sim/simulator.h"

extern char** environ;

namespace radarcal::testing {

inline const std::string kSourceDir = RADARCAL_SOURCE_DIR;

// The whole file, or "" when it cannot be read.
inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// problems/<name>.json, read or the test fails.
inline Problem LoadProblem(const std::string& name) {
  Problem problem;
  std::string error;
  EXPECT_TRUE(
      ReadProblem(kSourceDir + "/problems/" + name + ".json", &problem, &error))
      << error;
  return problem;
}

// Four radars R1..R4 at the corners of the paper's 2 km square, antennas 2 m
// up (R3's at r3_up_m), scanning at 2, 1, 1.5 and 0.5 Hz, with the default
// sensor otherwise; no route yet.
inline Problem SquareNetworkProblem(const std::string& name,
                                    double r3_up_m = 2.0) {
  Problem problem;
  problem.name = name;
  const std::vector<Eigen::Vector3d> antennas = {{-1000, -1000, 2},
                                                 {1000, -1000, 2},
                                                 {1000, 1000, r3_up_m},
                                                 {-1000, 1000, 2}};
  const double rates[] = {2.0, 1.0, 1.5, 0.5};
  for (size_t i = 0; i < antennas.size(); ++i) {
    ProblemRadar radar;
    radar.id = "R" + std::to_string(i + 1);
    radar.position_enu_m = antennas[i];
    radar.sensor.scan_rate_hz = Distribution::Fixed(rates[i]);
    problem.radars.push_back(radar);
  }
  return problem;
}

inline SimulatedFlight SimulateOrFail(const Problem& problem,
                                      std::uint64_t seed) {
  SimulatedFlight flight;
  std::string error;
  EXPECT_TRUE(Simulate(problem, seed, SimulateOptions(), &flight, &error))
      << error;
  return flight;
}

// The batch estimator with every model component held (--model=constant):
// for tests of one stated model, or of the estimator before --model=auto.
inline BatchOptions ConstantModelOptions() {
  BatchOptions options;
  std::string why;
  EXPECT_TRUE(ParseModelOption("constant", &options.model, &why)) << why;
  return options;
}

struct CliResult {
  int code = -1;  // exit code, -1 when killed by a signal
  std::string out, err;
};

// Starts the radarcal binary with `args`, stdout and stderr to the given files.
inline pid_t SpawnCli(std::vector<std::string> args,
                      const std::string& out_path,
                      const std::string& err_path) {
  args.insert(args.begin(), RADARCAL_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ),
            0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// A test fixture with its own empty temporary folder, removed afterwards.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("radarcal_" +
         std::string(
             ::testing::UnitTest::GetInstance()->current_test_info()->name()) +
         "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string Dir(const std::string& name) const {
    return (dir_ / name).string();
  }

  // Runs the CLI to completion.
  CliResult RunCli(const std::vector<std::string>& args) {
    const std::string out = Dir(".stdout"), err = Dir(".stderr");
    const pid_t pid = SpawnCli(args, out, err);
    int status = 0;
    waitpid(pid, &status, 0);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out),
            Slurp(err)};
  }

  std::filesystem::path dir_;
};

}  // namespace radarcal::testing

#endif  // RADARCAL_TESTS_TEST_UTIL_H_
