// The Monte Carlo study: its statistics on a small study, and the guarantees a
// long study relies on: byte-identical runs.csv after a SIGKILL and --resume,
// for any
// --threads, and for shards merged; clear errors for bad folders and settings.
#include "radarcal/study/study.h"

#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "radarcal/core/angles.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/schema.h"
#include "radarcal/study/records.h"
#include "radarcal/study/statistics.h"
#include "test_util.h"

namespace radarcal {
namespace {

using testing::kSourceDir;
using testing::Slurp;

class StudyTest : public testing::TempDirTest {
 protected:
  void Load(const std::string& problem_name) {
    path_ = kSourceDir + "/problems/" + problem_name + ".json";
    std::string error;
    ASSERT_TRUE(ReadFileToString(path_, &text_, &error)) << error;
    ASSERT_TRUE(ReadProblem(path_, &problem_, &error)) << error;
    options_.baseline.target_height_m = problem_.route.height_m;
  }

  bool Run(const StudyOptions& options, const std::string& dir,
           bool resume = false, std::string* error = nullptr) {
    std::string local;
    return RunStudy(problem_, text_, options, nullptr, dir, resume, nullptr,
                    error ? error : &local);
  }

  // Runs the CLI with its output discarded; returns its exit status.
  int Cli(const std::vector<std::string>& args) { return RunCli(args).code; }

  std::string path_, text_;
  Problem problem_;
  StudyOptions options_;
};

TEST_F(StudyTest, StatisticsOfASmallStudy) {
  Load("paper_4radar");
  options_.runs = 300;
  options_.seed = 11;
  options_.threads = 2;
  ASSERT_TRUE(Run(options_, Dir("s")));
  std::vector<RunRecord> records;
  int skipped = 0;
  std::string error;
  ASSERT_TRUE(
      ReadRecords(Dir("s") + "/records.jsonl", &records, &skipped, &error))
      << error;
  ASSERT_EQ(records.size(), 300u);
  EXPECT_EQ(skipped, 0);
  const StudySummary summary = Summarize("paper_4radar", records);
  ASSERT_EQ(summary.estimators.size(), 2u);
  for (const EstimatorSummary& e : summary.estimators) {
    EXPECT_EQ(e.failed_runs, 0) << e.estimator;
    // Biases uniform in +-15 deg: 60% of them exceed 6 deg before; none after.
    EXPECT_NEAR(e.all.share_above_6_before, 0.6, 0.05);
    EXPECT_EQ(e.all.share_above_6_after, 0.0);
    EXPECT_NEAR(e.all.mean_deg, 0.0, 0.01);
    EXPECT_LT(e.all.rms_deg, 0.07) << e.estimator;
    EXPECT_NEAR(e.all.nees, 1.0, 0.3) << e.estimator;
  }
  const EstimatorSummary& batch = summary.estimators[0];
  EXPECT_EQ(batch.estimator, "batch");
  EXPECT_LT(batch.all.efficiency, 1.15);
  // The summary agrees with runs.csv recomputed independently.
  std::istringstream csv(Slurp(Dir("s") + "/runs.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("run,seed,radar_id,estimator,", 0), 0u);
  std::map<std::string, size_t> column;
  {
    std::stringstream header(line);
    for (std::string name; std::getline(header, name, ',');)
      column.emplace(name, column.size());
  }
  ASSERT_EQ(column.size(), RunsColumns().size());
  double sum2 = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    // The last columns, azimuth_model and height_model, are empty for the
    // baseline (getline drops the trailing empty cell).
    const bool is_batch = f[column["estimator"]] == "batch";
    ASSERT_EQ(f.size(), is_batch ? column.size() : column.size() - 1) << line;
    auto number = [&](const char* name) { return std::stod(f[column[name]]); };
    // error_deg = estimated - true correction, and the true correction is
    // minus the true bias, whichever the estimator.
    EXPECT_NEAR(number("true_correction_deg"), -number("true_bias_deg"), 1e-6);
    EXPECT_NEAR(
        number("error_deg"),
        number("azimuth_correction_deg") - number("true_correction_deg"), 2e-6)
        << line;
    // The iterations sit in the estimator's own column, the other is empty.
    EXPECT_EQ(f[column["lm_iterations"]].empty(), !is_batch) << line;
    EXPECT_EQ(f[column["gauss_newton_iterations"]].empty(), is_batch) << line;
    EXPECT_GE(number("detections"), 300) << line;  // 0.5 Hz, 640 s
    EXPECT_LE(number("detections_used") + number("outliers"),
              number("detections"))
        << line;
    if (!is_batch) {
      EXPECT_EQ(number("outliers"), 0) << line;
      continue;
    }
    // Batch fits every detection: used or outlier.
    EXPECT_EQ(number("detections_used") + number("outliers"),
              number("detections"))
        << line;
    EXPECT_EQ(f[column["azimuth_model"]], "constant");
    EXPECT_EQ(f[column["height_model"]], "auto: constant");  // the default
    EXPECT_TRUE(std::set<std::string>({"constant", "range_bias", "clock_offset",
                                       "range_bias+clock_offset"})
                    .count(f[column["nuisance_model"]]))
        << line;
    const double after = number("error_deg");
    sum2 += after * after;
    ++rows;
    // improvement_pct = (|before| - |after|) / |before| * 100
    const double before = number("true_bias_deg");
    const double improvement = number("improvement_pct");
    EXPECT_NEAR(improvement,
                (std::abs(before) - std::abs(after)) / std::abs(before) * 100,
                2e-3 + 1e-4 * std::abs(improvement));
  }
  EXPECT_EQ(rows, 1200);
  EXPECT_NEAR(std::sqrt(sum2 / rows), batch.all.rms_deg, 1e-5);
  // summary.json carries the schema, and per radar the mean correction and
  // counts.
  const nlohmann::json json =
      nlohmann::json::parse(Slurp(Dir("s") + "/summary.json"));
  EXPECT_EQ(json["schema_version"], kSchemaVersion);
  const nlohmann::json& r1 = json["estimators"][0]["radars"][0];
  EXPECT_EQ(r1["radar_id"], "R1");
  EXPECT_GE(r1["detections_mean"].get<double>(), 300.0);
  EXPECT_LE(r1["detections_used_mean"].get<double>(),
            r1["detections_mean"].get<double>());
  EXPECT_GE(r1["outliers_total"].get<double>(), 0.0);
  EXPECT_TRUE(r1["azimuth_correction_mean_deg"].is_number());
  for (const char* file :
       {"summary.json", "summary.md", "histograms.csv", "timings.csv"}) {
    EXPECT_TRUE(std::filesystem::file_size(Dir("s") + "/" + file) > 0) << file;
  }
}

TEST_F(StudyTest, ThreadCountDoesNotChangeTheBytes) {
  Load("stress_short_90s");
  options_.runs = 40;
  options_.threads = 1;
  ASSERT_TRUE(Run(options_, Dir("one")));
  options_.threads = 3;
  ASSERT_TRUE(Run(options_, Dir("three")));
  for (const char* file :
       {"runs.csv", "summary.json", "summary.md", "histograms.csv"}) {
    EXPECT_EQ(Slurp(Dir("one") + "/" + file), Slurp(Dir("three") + "/" + file))
        << file;
  }
}

TEST_F(StudyTest, ShardsMergedEqualOneStudy) {
  Load("stress_short_90s");
  options_.runs = 41;
  options_.threads = 2;
  ASSERT_TRUE(Run(options_, Dir("whole")));
  std::vector<std::string> shards;
  for (int k = 0; k < 3; ++k) {
    StudyOptions shard = options_;
    shard.shard_index = k;
    shard.shard_count = 3;
    shards.push_back(Dir("shard" + std::to_string(k)));
    ASSERT_TRUE(Run(shard, shards.back()));
  }
  std::string error;
  ASSERT_TRUE(MergeStudies({shards[2], shards[0], shards[1]}, nullptr,
                           Dir("merged"), &error))
      << error;
  for (const char* file : {"runs.csv", "summary.json", "summary.md",
                           "histograms.csv", "study.json"}) {
    EXPECT_EQ(Slurp(Dir("whole") + "/" + file),
              Slurp(Dir("merged") + "/" + file))
        << file;
  }
  // A missing shard is an error, not a smaller study.
  EXPECT_FALSE(
      MergeStudies({shards[0], shards[1]}, nullptr, Dir("partial"), &error));
  EXPECT_NE(error.find("missing"), std::string::npos) << error;
}

TEST_F(StudyTest, ResumeAfterATornCheckpointLineIsIdentical) {
  Load("stress_short_90s");
  options_.runs = 30;
  options_.threads = 2;
  ASSERT_TRUE(Run(options_, Dir("whole")));
  ASSERT_TRUE(Run(options_, Dir("cut")));
  // Keep 11 complete lines and half of the 12th: a kill in the middle of a
  // write.
  const std::string records = Slurp(Dir("cut") + "/records.jsonl");
  size_t end = 0;
  for (int i = 0; i < 11; ++i) end = records.find('\n', end) + 1;
  const size_t torn = end + (records.find('\n', end) - end) / 2;
  std::ofstream(Dir("cut") + "/records.jsonl", std::ios::binary)
      << records.substr(0, torn);
  std::filesystem::remove(Dir("cut") + "/runs.csv");
  ASSERT_TRUE(Run(options_, Dir("cut"), true));
  EXPECT_EQ(Slurp(Dir("whole") + "/runs.csv"), Slurp(Dir("cut") + "/runs.csv"));
}

TEST_F(StudyTest, SigkillThenResumeIsIdentical) {
  const std::string problem = kSourceDir + "/problems/stress_short_90s.json";
  const std::vector<std::string> common = {"study", "--problem=" + problem,
                                           "--runs=300", "--seed=5",
                                           "--progress=none"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  ASSERT_EQ(Cli(with({"--threads=2", "--output_dir=" + Dir("whole")})), 0);
  const pid_t pid =
      testing::SpawnCli(with({"--threads=2", "--output_dir=" + Dir("killed")}),
                        "/dev/null", "/dev/null");
  // Kill it once some runs are on disk.
  const std::string records = Dir("killed") + "/records.jsonl";
  for (int wait = 0; wait < 2000; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (std::filesystem::exists(records) &&
        std::filesystem::file_size(records) > 4000)
      break;
  }
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status))
      << "the study finished before it could be killed";
  EXPECT_FALSE(std::filesystem::exists(Dir("killed") + "/runs.csv"));
  ASSERT_EQ(
      Cli(with({"--threads=1", "--resume", "--output_dir=" + Dir("killed")})),
      0);
  EXPECT_EQ(Slurp(Dir("whole") + "/runs.csv"),
            Slurp(Dir("killed") + "/runs.csv"));
  EXPECT_EQ(Slurp(Dir("whole") + "/summary.json"),
            Slurp(Dir("killed") + "/summary.json"));
}

TEST_F(StudyTest, BadFoldersAndSettingsAreClearErrors) {
  Load("stress_short_90s");
  options_.runs = 5;
  std::string error;
  std::ofstream(Dir("a_file")) << "x";
  EXPECT_FALSE(Run(options_, Dir("a_file"), false, &error));
  EXPECT_NE(error.find("not a directory"), std::string::npos) << error;
  ASSERT_TRUE(Run(options_, Dir("s")));
  EXPECT_FALSE(Run(options_, Dir("s"), false, &error));
  EXPECT_NE(error.find("already holds a study"), std::string::npos) << error;
  StudyOptions other = options_;
  other.seed = 99;
  EXPECT_FALSE(Run(other, Dir("s"), true, &error));
  EXPECT_NE(error.find("different settings"), std::string::npos) << error;
  EXPECT_FALSE(Run(options_, Dir("empty"), true, &error));
  EXPECT_NE(error.find("no study to resume"), std::string::npos) << error;
  // Through the command line: exit code 2.
  EXPECT_EQ(Cli({"study",
                 "--problem=" + kSourceDir +
                     "/tests/data/bad/problem_unknown_key.json",
                 "--runs=3", "--output_dir=" + Dir("cli")}),
            2);
  EXPECT_FALSE(std::filesystem::exists(Dir("cli")));
  EXPECT_EQ(
      Cli({"study", "--runs=3", "--shard=3/2", "--output_dir=" + Dir("cli")}),
      2);
  EXPECT_EQ(Cli({"study", "--runs=3", "--output_dir=" + Dir("a_file")}), 2);
}

// A record of two radars and both estimators, by hand.
RunRecord HandRecord(long run, double error0_deg, double error1_deg) {
  RunRecord record;
  record.run = run;
  record.seed = 100 + run;
  for (const char* id : {"A", "B"}) {
    RadarTruth t;
    t.id = id;
    t.azimuth_bias_rad = DegToRad(10.0);
    t.range_sigma_m = 1.0;
    t.azimuth_sigma_rad = DegToRad(1.0);
    t.scan_rate_hz = 1.0;
    record.truth.push_back(t);
    record.crlb_deg.push_back(0.05);
  }
  for (const char* estimator : {"batch", "epoch_average"}) {
    EstimatorOutcome o;
    o.estimator = estimator;
    o.converged = true;
    o.iterations_key =
        o.estimator == "batch" ? "lm_iterations" : "gauss_newton_iterations";
    o.iterations = 7;
    o.error_deg = {error0_deg, error1_deg};
    o.azimuth_correction_deg = {-10.0 + error0_deg, -10.0 + error1_deg};
    o.azimuth_correction_sigma_deg = {0.05, 0.06};
    o.detections = {900, 800};
    o.detections_used = {890, 800};
    o.outliers = {10, 0};
    record.outcomes.push_back(o);
  }
  return record;
}

// records.jsonl is in degrees with _deg names and radar_id, and reads back.
TEST(RecordsTest, JsonLineIsInDegreesAndRoundTrips) {
  const RunRecord record = HandRecord(3, 0.25, -0.5);
  const std::string line = RecordToJsonLine(record);
  const nlohmann::json j = nlohmann::json::parse(line);
  EXPECT_EQ(j["radars"][0]["radar_id"], "A");
  EXPECT_DOUBLE_EQ(j["radars"][0]["azimuth_bias_deg"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(j["radars"][0]["azimuth_sigma_deg"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(j["outcomes"][0]["error_deg"][1].get<double>(), -0.5);
  EXPECT_EQ(j["outcomes"][0]["lm_iterations"], 7);
  EXPECT_EQ(j["outcomes"][1]["gauss_newton_iterations"], 7);
  EXPECT_EQ(line.find("_rad"), std::string::npos) << line;
  RunRecord back;
  ASSERT_TRUE(RecordFromJsonLine(line, &back));
  EXPECT_EQ(RecordToJsonLine(back), line);
  // A schema 1 line (radians) is not taken for a run.
  EXPECT_FALSE(RecordFromJsonLine(
      R"({"run":0,"seed":1,"radars":[{"id":"A","bias_rad":0.1,)"
      R"("range_sigma_m":1,"azimuth_sigma_rad":0.01,"scan_rate_hz":1,)"
      R"("crlb_rad":null}],"outcomes":[{"estimator":"batch",)"
      R"("converged":true,"iterations":3,"solve_ms":1,"error_rad":[0],)"
      R"("sigma_rad":[0]}]})",
      &back));
}

// Every bin is written, empty ones too, between an underflow and an overflow
// bin; nothing is clamped into the edge bins.
TEST(HistogramsTest, EveryBinAndExplicitUnderflowAndOverflow) {
  // error_fine_deg has 0.01 deg bins over [-1, 1): 5 deg is overflow, -3 deg
  // underflow, 0.005 deg in bin [0, 0.01).
  const std::vector<RunRecord> records = {HandRecord(0, 5.0, 0.005),
                                          HandRecord(1, -3.0, 0.005),
                                          HandRecord(2, 0.005, 0.005)};
  std::istringstream csv(HistogramsCsv(records));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "estimator,radar_id,quantity,bin_low,bin_high,count");
  std::map<std::string, int> bins, total;
  std::map<std::string, std::string> fine_a;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    ASSERT_EQ(f.size(), 6u) << line;
    const std::string key = f[0] + "/" + f[1] + "/" + f[2];
    ++bins[key];
    total[key] += std::stoi(f[5]);
    if (key == "batch/A/error_fine_deg" && f[5] != "0")
      fine_a[f[3] + ".." + f[4]] = f[5];
  }
  // 200 bins and the two outside.
  EXPECT_EQ(bins["batch/A/error_fine_deg"], 202);
  EXPECT_EQ(bins["epoch_average/B/error_deg"], 362);
  EXPECT_EQ(total["batch/A/error_fine_deg"], 3);
  EXPECT_EQ(total["batch/B/true_bias_deg"], 3);
  const std::map<std::string, std::string> expected = {
      {"-inf..-1.00", "1"}, {"0.00..0.01", "1"}, {"1.00..inf", "1"}};
  EXPECT_EQ(fine_a, expected);
}

}  // namespace
}  // namespace radarcal
