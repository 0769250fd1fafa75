// The command line end to end: help, simulate (byte-identical for a seed),
// calibrate (both estimators, its three output files), apply (Eq. 24, other
// columns intact), crlb, and exit code 3 when the estimator relied on fails.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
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

// The CSV's rows as maps from column name to cell.
std::vector<std::map<std::string, std::string>> ReadCsv(
    const std::string& path) {
  std::istringstream in(Slurp(path));
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (header.empty()) {
      header = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i)
      row[header[i]] = i < cells.size() ? cells[i] : "";
    rows.push_back(row);
  }
  return rows;
}

// residuals.csv: the documented columns, batch's rows then the baseline's;
// each row names its measurements.csv row and line, repeats its reading, and
// measured - predicted = residual.
void CheckResiduals(const std::string& measurements_path,
                    const std::string& residuals_path) {
  const std::string text = Slurp(residuals_path);
  EXPECT_EQ(text.rfind("estimator,input_row,input_line,time_s,radar_id,"
                       "track_id,range_m,range_predicted_m,range_residual_m,"
                       "range_residual_whitened,azimuth_deg,",
                       0),
            0u)
      << text.substr(0, 300);
  const auto input = ReadCsv(measurements_path);
  const auto rows = ReadCsv(residuals_path);
  ASSERT_EQ(rows.size(), 2 * input.size());
  std::vector<std::string> lines;
  {
    std::istringstream in(Slurp(measurements_path));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  std::map<std::string, double> whitened2, azimuth2, range2;
  std::map<std::string, int> fitted;
  for (size_t i = 0; i < rows.size(); i += 37) {
    const auto& r = rows[i];
    const std::string estimator = r.at("estimator");
    EXPECT_EQ(estimator, i < input.size() ? "batch" : "epoch_average");
    const auto& m = input.at(std::stoul(r.at("input_row")));
    EXPECT_EQ(m.at("radar_id"), r.at("radar_id"));
    EXPECT_DOUBLE_EQ(std::stod(m.at("time_s")), std::stod(r.at("time_s")));
    EXPECT_EQ(m.at("range_m"), r.at("range_m"));
    EXPECT_EQ(m.at("azimuth_deg"), r.at("azimuth_deg"));
    // input_line is the 1-based line of the same row.
    const std::string& source = lines.at(std::stoul(r.at("input_line")) - 1);
    EXPECT_EQ(source.substr(0, source.find(',', source.find(',') + 1)),
              m.at("time_s") + "," + m.at("radar_id"));
    EXPECT_TRUE(r.at("elevation_deg").empty());  // a 2D flight
    if (r.at("excluded") == "1" || r.at("outlier") == "1") continue;
    const double range = std::stod(r.at("range_residual_m"));
    const double azimuth = std::stod(r.at("azimuth_residual_deg"));
    EXPECT_NEAR(
        std::stod(r.at("range_m")) - std::stod(r.at("range_predicted_m")),
        range, 2e-6);
    EXPECT_NEAR(
        std::remainder(std::stod(r.at("azimuth_deg")) -
                           std::stod(r.at("azimuth_predicted_deg")) - azimuth,
                       360.0),
        0.0, 2e-6);
    ++fitted[estimator];
    azimuth2[estimator] += azimuth * azimuth;
    range2[estimator] += range * range;
    // The network states no sigmas: only batch, which estimates them, has
    // whitened residuals.
    EXPECT_EQ(r.at("azimuth_residual_whitened").empty(),
              estimator == "epoch_average")
        << estimator;
    if (estimator == "batch")
      whitened2[estimator] +=
          std::pow(std::stod(r.at("azimuth_residual_whitened")), 2);
  }
  for (const char* estimator : {"batch", "epoch_average"}) {
    ASSERT_GT(fitted[estimator], 40) << estimator;
    // Azimuth noise of 0.8 to 1.4 deg; the baseline's slant ranges carry its
    // assumed elevation's error (metres), batch's only the noise (~1 m).
    const double azimuth_rms =
        std::sqrt(azimuth2[estimator] / fitted[estimator]);
    EXPECT_GT(azimuth_rms, 0.6) << estimator;
    EXPECT_LT(azimuth_rms, 1.8) << estimator;
    EXPECT_LT(std::sqrt(range2[estimator] / fitted[estimator]),
              std::string(estimator) == "batch" ? 1.6 : 15.0)
        << estimator;
  }
  // Whitened inlier residuals have unit variance.
  EXPECT_NEAR(whitened2["batch"] / fitted["batch"], 1.0, 0.4);
}

// trajectory.csv: one row per knot on the stated grid, with positive sigmas
// that grow toward the ends of the flight, where fewer readings fix a knot.
void CheckTrajectory(const nlohmann::json& result, const std::string& path) {
  const auto rows = ReadCsv(path);
  ASSERT_EQ(static_cast<int>(rows.size()), result["knots"].get<int>());
  const double interval = result["knot_interval_s"].get<double>();
  const double start = result["segments"][0]["start_s"].get<double>();
  EXPECT_TRUE(result["trajectory_time_s"].is_string());
  for (size_t k = 0; k < rows.size(); k += 50)
    EXPECT_NEAR(std::stod(rows[k].at("time_s")), start + k * interval, 1e-6);
  const auto sigma = [&](size_t k, const char* c) {
    return std::stod(rows[k].at(c));
  };
  for (const char* c : {"sigma_east_m", "sigma_north_m", "sigma_up_m"}) {
    for (size_t k = 0; k < rows.size(); k += 25) {
      EXPECT_GT(sigma(k, c), 0.0) << c << " knot " << k;
      EXPECT_LT(sigma(k, c), 50.0) << c << " knot " << k;
    }
  }
  const size_t middle = rows.size() / 2;
  EXPECT_GT(sigma(0, "sigma_east_m"), sigma(middle, "sigma_east_m"));
  // A few metres at most in the middle of a 2 km square of 1 m radars.
  EXPECT_LT(sigma(middle, "sigma_east_m"), 3.0);
  EXPECT_LT(sigma(middle, "sigma_north_m"), 3.0);
}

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
  // --target_height_m says what leaving it unset does (help text wrapped:
  // compare with the line breaks and indents taken out).
  std::string joined;
  std::istringstream words(calibrate.out);
  for (std::string word; words >> word;) joined += word + " ";
  EXPECT_NE(joined.find("--target_height_m (double or empty, default: \"\") "
                        "drone height, ENU up in metres above the network "
                        "origin; leave it unset (the default) and batch "
                        "estimates the height"),
            std::string::npos)
      << joined;
}

// Every help line fits 80 columns (counted in characters, not bytes).
TEST_F(CliTest, HelpLinesWrapAtEightyColumns) {
  std::vector<std::vector<std::string>> calls = {{"--help"}};
  for (const char* command :
       {"demo", "simulate", "import", "calibrate", "apply", "study",
        "friend_study", "merge", "crlb", "plan", "bench"}) {
    calls.push_back({"help", command});
  }
  for (const auto& call : calls) {
    const testing::CliResult help = Run(call);
    ASSERT_EQ(help.code, 0) << call.back();
    std::istringstream lines(help.out);
    int count = 0;
    for (std::string line; std::getline(lines, line); ++count) {
      size_t characters = 0;
      for (unsigned char c : line) characters += (c & 0xC0) != 0x80;
      EXPECT_LE(characters, 80u) << call.back() << ": " << line;
    }
    EXPECT_GT(count, 5) << call.back();
  }
}

// The study's progress bar: redrawn at most ~10 times a second, every frame
// within the terminal's width (COLUMNS here: stderr is a file), and no ETA
// before the first run has finished.
TEST_F(CliTest, ProgressBarIsThrottledFitsTheWidthAndStartsWithoutEta) {
  setenv("COLUMNS", "52", 1);
  const auto start = std::chrono::steady_clock::now();
  const testing::CliResult study =
      Run({"study",
           "--problem=" + std::string(RADARCAL_SOURCE_DIR) +
               "/problems/stress_short_90s.json",
           "--runs=60", "--threads=2", "--with_crlb=false", "--progress=bar",
           "--output_dir=" + Dir("study")});
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  unsetenv("COLUMNS");
  ASSERT_EQ(study.code, 0) << study.err;
  std::vector<std::string> frames;
  std::stringstream bar(study.err);
  for (std::string frame; std::getline(bar, frame, '\r');) {
    while (!frame.empty() && (frame.back() == ' ' || frame.back() == '\n'))
      frame.pop_back();
    if (!frame.empty()) frames.push_back(frame);
  }
  ASSERT_GE(frames.size(), 2u) << study.err;
  EXPECT_NE(frames.front().find("0/60 runs"), std::string::npos)
      << frames.front();
  EXPECT_NE(frames.front().find("ETA --:--:--"), std::string::npos)
      << frames.front();
  EXPECT_NE(frames.back().find("60/60 runs"), std::string::npos)
      << frames.back();
  for (const std::string& frame : frames) EXPECT_LT(frame.size(), 52u) << frame;
  // 60 runs finish one by one in about a second; the bar shows at most 10 a
  // second (plus the first and the last frame), far fewer than the 61 frames
  // an unthrottled bar draws.
  EXPECT_LE(frames.size(), 2 + static_cast<size_t>(10.0 * wall_s) + 1)
      << frames.size() << " frames in " << wall_s << " s";
}

// Warnings go to stderr, the table to stdout, and ids of any length keep the
// table's columns aligned.
TEST_F(CliTest, WarningsOnStderrAndLongIdsKeepTheTableAligned) {
  ASSERT_EQ(Run({"simulate", "--seed=4", "--output_dir=" + Dir("sim")}).code,
            0);
  // Rename the radars (ids of 2 to 27 characters) and give one a magnetic
  // north, which calibrate warns about.
  const std::vector<std::string> ids = {"A", "radar-north-east-mast-2026", "R3",
                                        "a_much_longer_radar_id_0004"};
  FlightLog log;
  std::string error;
  ASSERT_TRUE(ReadFlightLog(Dir("sim") + "/network.json",
                            Dir("sim") + "/measurements.csv", &log, &error))
      << error;
  for (size_t r = 0; r < ids.size(); ++r) log.network.radars[r].id = ids[r];
  log.network.radars[2].north_datum = "magnetic";
  ASSERT_TRUE(WriteNetwork(Dir("network.json"), log.network, &error));
  ASSERT_TRUE(WriteMeasurements(Dir("measurements.csv"), log, &error));
  const testing::CliResult result =
      Run({"calibrate", "--network=" + Dir("network.json"),
           "--measurements=" + Dir("measurements.csv"),
           "--output_dir=" + Dir("out"), "--estimator=both"});
  ASSERT_EQ(result.code, 0) << result.err;
  EXPECT_EQ(result.out.find("warning"), std::string::npos) << result.out;
  EXPECT_NE(result.err.find("radarcal: warning: batch: radar R3: north datum "
                            "is magnetic"),
            std::string::npos)
      << result.err;
  // The header and the four radar rows: the same length, and every "|"
  // column separator at the same place.
  std::istringstream lines(result.out);
  std::vector<std::string> table(5);
  for (std::string& line : table) std::getline(lines, line);
  std::vector<size_t> bars;
  for (size_t i = 0; i < table[0].size(); ++i) {
    if (table[0][i] == '|') bars.push_back(i);
  }
  ASSERT_EQ(bars.size(), 2u) << table[0];
  for (size_t r = 1; r < table.size(); ++r) {
    EXPECT_EQ(table[r].size(), table[0].size()) << table[r];
    for (size_t bar : bars) EXPECT_EQ(table[r][bar], '|') << table[r];
    EXPECT_NE(table[r].find(ids[r - 1] + " "), std::string::npos) << table[r];
  }
  // crlb's table too: the header and every radar row end at the same column.
  const testing::CliResult crlb =
      Run({"crlb", "--network=" + Dir("network.json"),
           "--measurements=" + Dir("measurements.csv")});
  ASSERT_EQ(crlb.code, 0) << crlb.err;
  std::istringstream crlb_lines(crlb.out);
  std::vector<std::string> rows(6);
  for (std::string& line : rows) std::getline(crlb_lines, line);
  for (size_t r = 2; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), rows[1].size()) << rows[r];
    EXPECT_NE(rows[r].find(ids[r - 2] + " "), std::string::npos) << rows[r];
  }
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
  CheckResiduals(Dir("sim") + "/measurements.csv",
                 Dir("out") + "/residuals.csv");
  CheckTrajectory(calibration["results"][0], Dir("out") + "/trajectory.csv");
  EXPECT_EQ(calibration["schema_version"], 2);
  EXPECT_EQ(calibration["network"]["radars"][3]["radar_id"], "R4");
  EXPECT_TRUE(calibration["results"][0]["solver"].contains("lm_iterations"));
  EXPECT_TRUE(
      calibration["results"][1]["solver"].contains("gauss_newton_iterations"));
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
    correction[r["radar_id"]] = r["azimuth_correction_deg"];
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

// --height_model=auto on a climbing drone's log: calibrate takes the profile
// and says so, and crlb at the estimate is the bound of the profile model.
TEST_F(CliTest, HeightProfileInCalibrationAndCrlb) {
  const std::string problem =
      testing::kSourceDir + "/problems/stress_climb.json";
  ASSERT_EQ(Run({"simulate", "--problem=" + problem, "--seed=2",
                 "--output_dir=" + Dir("sim")})
                .code,
            0);
  const std::vector<std::string> log = {
      "--network=" + Dir("sim") + "/network.json",
      "--measurements=" + Dir("sim") + "/measurements.csv",
      "--height_model=auto"};
  std::vector<std::string> calibrate = {"calibrate", "--estimator=batch",
                                        "--output_dir=" + Dir("c")};
  calibrate.insert(calibrate.end(), log.begin(), log.end());
  const testing::CliResult fitted = Run(calibrate);
  ASSERT_EQ(fitted.code, 0) << fitted.err;
  EXPECT_NE(fitted.out.find("height model: auto: profile"), std::string::npos)
      << fitted.out;
  const nlohmann::json calibration =
      nlohmann::json::parse(Slurp(Dir("c") + "/calibration.json"));
  EXPECT_EQ(calibration["results"][0]["height_model"].get<std::string>().rfind(
                "auto: profile", 0),
            0u);
  std::vector<std::string> crlb = {"crlb", "--output_dir=" + Dir("b")};
  crlb.insert(crlb.end(), log.begin(), log.end());
  const testing::CliResult bound = Run(crlb);
  ASSERT_EQ(bound.code, 0) << bound.err;
  const nlohmann::json json =
      nlohmann::json::parse(Slurp(Dir("b") + "/crlb.json"));
  EXPECT_EQ(json["height_model"], "profile");
  for (const nlohmann::json& r : json["radars"]) {
    EXPECT_GT(r["crlb_deg"].get<double>(), 0.02);
    EXPECT_LT(r["crlb_deg"].get<double>(), 0.1);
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
                               const std::string& extra = "",
                               const std::string& more = "") {
    std::vector<std::string> args = {
        "calibrate", "--network=" + Dir(folder) + "/network.json",
        "--measurements=" + Dir(folder) + "/measurements.csv",
        "--output_dir=" + Dir(out), "--estimator=" + estimator};
    if (!extra.empty()) args.push_back(extra);
    if (!more.empty()) args.push_back(more);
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
  const testing::CliResult both = Calibrate(
      "full", "both", "out", "--max_iterations=1", "--model=constant");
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
