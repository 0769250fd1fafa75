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
#include <sstream>
#include <thread>

#include "radarcal/core/angles.h"
#include "radarcal/io/file_util.h"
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
  double sum2 = 0.0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    // The last column, azimuth_model, is empty for the baseline (getline
    // drops a trailing empty cell).
    ASSERT_EQ(f.size(), f[3] == "batch" ? 15u : 14u) << line;
    if (f[3] != "batch") continue;
    EXPECT_EQ(f[14], "constant");
    const double after = std::stod(f[8]);
    sum2 += after * after;
    ++rows;
    // improvement_pct = (|before| - |after|) / |before| * 100
    const double before = std::stod(f[7]);
    EXPECT_NEAR(std::stod(f[10]),
                (std::abs(before) - std::abs(after)) / std::abs(before) * 100,
                2e-3 + 1e-4 * std::abs(std::stod(f[10])));
  }
  EXPECT_EQ(rows, 1200);
  EXPECT_NEAR(std::sqrt(sum2 / rows), batch.all.rms_deg, 1e-5);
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

}  // namespace
}  // namespace radarcal
