// A host program with a German locale (LC_NUMERIC by setlocale, and
// std::locale::global): radarcal must read and write the same numbers as in
// the C locale. Everything is produced once in the C locale, then again under
// de_DE.UTF-8 (generated into the build tree by localedef; LOCPATH points at
// it), and compared byte for byte: a flight written and read back, both
// estimators' calibration.json, the residual and trajectory tables, study.json,
// a run record and the study summary.
#include <gtest/gtest.h>

#include <clocale>
#include <cstdio>
#include <cstdlib>
#include <locale>
#include <sstream>
#include <string>

#include "radarcal/core/number_text.h"
#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/epoch_average.h"
#include "radarcal/estimators/option_table.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/tables_io.h"
#include "radarcal/sim/problem.h"
#include "radarcal/sim/simulator.h"
#include "radarcal/study/statistics.h"
#include "radarcal/study/study.h"
#include "test_util.h"

namespace radarcal {
namespace {

const char kGerman[] = "de_DE.UTF-8";

// Every text output of one flight, computed in the current locale.
struct Outputs {
  std::string network_json, measurements_csv, reread_csv;
  std::string calibration_json, residuals_csv, trajectory_csv;
  std::string study_json, record_line, summary_md, summary_json;
  double first_range_m = 0.0;
};

Outputs Produce(const std::string& folder) {
  Outputs o;
  Problem problem;
  std::string error;
  const std::string path =
      testing::kSourceDir + "/problems/stress_short_90s.json";
  EXPECT_TRUE(ReadProblem(path, &problem, &error)) << error;
  SimulatedFlight flight;
  EXPECT_TRUE(Simulate(problem, 7, SimulateOptions(), &flight, &error))
      << error;
  o.network_json = NetworkToJson(flight.log.network);
  o.measurements_csv = MeasurementsToCsv(flight.log);
  // Read back the files of the C locale's run (written by the first call).
  FlightLog log;
  EXPECT_TRUE(ReadFlightLog(folder + "/network.json",
                            folder + "/measurements.csv", &log, &error))
      << error;
  o.reread_csv = MeasurementsToCsv(log);
  o.first_range_m = log.measurements.at(0).range_m;
  BatchResult batch = CalibrateBatch(log, BatchOptions());
  EpochAverageOptions baseline;
  baseline.target_height_m = problem.route.height_m;
  Calibration epochs = CalibrateEpochAverage(log, baseline).calibration;
  batch.calibration.solve_time_s = epochs.solve_time_s = 0.0;  // wall times
  o.calibration_json =
      CalibrationsToJson(log.network, {batch.calibration, epochs});
  o.residuals_csv = ResidualsToCsv(log, "batch", batch.residuals);
  o.trajectory_csv = TrajectoryToCsv(batch.trajectory);
  StudyOptions study;
  study.runs = 1;
  study.threads = 1;
  study.baseline = baseline;
  o.study_json = StudyConfigJson("{}", problem, study);
  RunRecord record = RunOneFlight(problem, study, 0);
  for (EstimatorOutcome& outcome : record.outcomes) outcome.solve_ms = 0.0;
  o.record_line = RecordToJsonLine(record);
  const StudySummary summary = Summarize(problem.name, {record});
  o.summary_md = SummaryToMarkdown(summary, nullptr);
  o.summary_json = SummaryToJson(summary, nullptr);
  return o;
}

class Locale : public testing::TempDirTest {};

TEST_F(Locale, AGermanHostReadsAndWritesTheSameNumbers) {
  const std::string folder = Dir("flight");
  std::string error;
  ASSERT_TRUE(EnsureDirectory(folder, &error)) << error;
  // In the C locale: the flight's files, then every output.
  {
    Problem problem;
    ASSERT_TRUE(
        ReadProblem(testing::kSourceDir + "/problems/stress_short_90s.json",
                    &problem, &error));
    SimulatedFlight flight;
    ASSERT_TRUE(Simulate(problem, 7, SimulateOptions(), &flight, &error));
    ASSERT_TRUE(WriteFileAtomically(folder + "/network.json",
                                    NetworkToJson(flight.log.network), &error));
    ASSERT_TRUE(WriteFileAtomically(folder + "/measurements.csv",
                                    MeasurementsToCsv(flight.log), &error));
  }
  const Outputs c_locale = Produce(folder);

  // The host switches to German: C (printf, strtod) and C++ (streams).
  ASSERT_NE(std::setlocale(LC_ALL, kGerman), nullptr)
      << kGerman << " is not available (LOCPATH=" << std::getenv("LOCPATH")
      << "): tests/CMakeLists.txt generates it with localedef";
  std::locale::global(std::locale(kGerman));
  char printed[32];
  std::snprintf(printed, sizeof(printed), "%.2f", 0.25);
  std::ostringstream streamed;
  streamed << 0.25;
  ASSERT_EQ(std::string(printed), "0,25") << "the C locale did not switch";
  ASSERT_EQ(streamed.str(), "0,25") << "the C++ locale did not switch";

  const Outputs german = Produce(folder);
  std::setlocale(LC_ALL, "C");
  std::locale::global(std::locale::classic());

  EXPECT_EQ(german.network_json, c_locale.network_json);
  EXPECT_EQ(german.measurements_csv, c_locale.measurements_csv);
  EXPECT_EQ(german.reread_csv, c_locale.reread_csv);
  EXPECT_EQ(german.first_range_m, c_locale.first_range_m);
  EXPECT_EQ(german.calibration_json, c_locale.calibration_json);
  EXPECT_EQ(german.residuals_csv, c_locale.residuals_csv);
  EXPECT_EQ(german.trajectory_csv, c_locale.trajectory_csv);
  EXPECT_EQ(german.study_json, c_locale.study_json);
  EXPECT_EQ(german.record_line, c_locale.record_line);
  EXPECT_EQ(german.summary_md, c_locale.summary_md);
  EXPECT_EQ(german.summary_json, c_locale.summary_json);
  EXPECT_NE(c_locale.calibration_json.find("."), std::string::npos);
}

TEST(NumberText, IgnoresTheGlobalLocale) {
  ASSERT_NE(std::setlocale(LC_ALL, kGerman), nullptr);
  std::locale::global(std::locale(kGerman));
  double value = 0.0;
  EXPECT_TRUE(ParseDouble("0.258435", &value));
  EXPECT_EQ(value, 0.258435);
  EXPECT_FALSE(ParseDouble("0,258435", &value));
  EXPECT_EQ(FixedText(0.25, 6), "0.250000");
  EXPECT_EQ(ShortestText(1234567.5), "1234567.5");
  ClassicOStringStream stream;
  stream << 1234567.5;
  EXPECT_EQ(stream.str(), "1.23457e+06");
  BatchOptions options;
  std::string why;
  ASSERT_TRUE(
      FindOption(BatchOptionTable(), "loss_scale")->set("2.75", &options, &why))
      << why;
  EXPECT_EQ(options.loss_scale, 2.75);
  std::setlocale(LC_ALL, "C");
  std::locale::global(std::locale::classic());
}

}  // namespace
}  // namespace radarcal
