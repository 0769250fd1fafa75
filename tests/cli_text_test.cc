// The command line's text helpers (tools/radarcal/text_util.h): the suggestion
// for a misspelt flag, help wrapped at 80 columns, and the progress bar's
// frames (width, no ETA before a run has finished).
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <sstream>

#include "text_util.h"

namespace radarcal::cli {
namespace {

TEST(EditDistanceTest, CountsInsertionsDeletionsAndSubstitutions) {
  EXPECT_EQ(EditDistance("", ""), 0);
  EXPECT_EQ(EditDistance("abc", ""), 3);
  EXPECT_EQ(EditDistance("output_dir", "ouput_dir"), 1);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3);
  EXPECT_EQ(EditDistance("seed", "sede"), 2);
}

TEST(ClosestNameTest, SuggestsTheNearestFlagOrNone) {
  const std::vector<std::string> flags = {
      "network", "measurements", "output_dir", "estimator", "target_height_m"};
  EXPECT_EQ(ClosestName("ouput_dir", flags), "output_dir");
  EXPECT_EQ(ClosestName("measurments", flags), "measurements");
  EXPECT_EQ(ClosestName("estimater", flags), "estimator");
  EXPECT_EQ(ClosestName("target_height", flags), "target_height_m");
  EXPECT_EQ(ClosestName("netwrk", flags), "network");
  EXPECT_EQ(ClosestName("frobnicate", flags), "");
  EXPECT_EQ(ClosestName("x", flags), "");
}

TEST(WrapTextTest, NoLineLongerThanTheWidthAndNoWordLost) {
  const std::string text =
      "drone height, ENU up in metres above the network origin; leave it "
      "unset (the default) and batch estimates the height; when given, batch "
      "holds it fixed";
  const std::string wrapped = WrapText(text, 40, "    ");
  std::istringstream lines(wrapped);
  std::string line, joined;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_LE(line.size(), 40u) << line;
    EXPECT_EQ(line.rfind("    ", 0), 0u) << line;
    joined += (joined.empty() ? "" : " ") + line.substr(4);
  }
  EXPECT_GE(count, 4);
  EXPECT_EQ(joined, text);
  // A word longer than the width stands alone rather than being cut.
  EXPECT_EQ(WrapText("a verylongword b", 6, ""), "a\nverylongword\nb");
}

TEST(ProgressBarTest, FitsTheWidthAndShowsNoEtaBeforeARunFinished) {
  for (int columns : {20, 40, 60, 80, 200}) {
    for (long done : {0L, 1L, 500L, 1000L}) {
      const std::string frame = ProgressBar(done, 1000, 0, 2.0, columns);
      EXPECT_LT(frame.size(), static_cast<size_t>(columns)) << frame;
      EXPECT_NE(frame.find(std::to_string(done) + "/1000"), std::string::npos)
          << frame;
    }
  }
  // The bar keeps its width from the first frame to the last.
  const size_t bar_end = ProgressBar(0, 1000, 0, 0.0, 80).find(']');
  for (long done : {1L, 42L, 999L, 1000L}) {
    EXPECT_EQ(ProgressBar(done, 1000, 0, 0.5, 80).find(']'), bar_end) << done;
  }
  // The first frame: nothing done yet, so no rate and no ETA of 0.
  const std::string first = ProgressBar(0, 1000, 0, 0.0, 80);
  EXPECT_NE(first.find("ETA --:--:--"), std::string::npos) << first;
  EXPECT_EQ(first.find("00:00:00"), std::string::npos) << first;
  // A resumed study: 400 runs were there, none finished here yet.
  EXPECT_NE(ProgressBar(400, 1000, 400, 3.0, 80).find("ETA --"),
            std::string::npos);
  // 100 runs in 10 s, 900 left: 10 runs/s, 90 s.
  const std::string later = ProgressBar(100, 1000, 0, 10.0, 80);
  EXPECT_NE(later.find("10.0 runs/s"), std::string::npos) << later;
  EXPECT_NE(later.find("ETA 00:01:30"), std::string::npos) << later;
  EXPECT_NE(later.find("[###"), std::string::npos) << later;
}

TEST(TerminalColumnsTest, FallsBackToColumnsThenEighty) {
  // A pipe is no terminal: the width comes from COLUMNS, else 80.
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  setenv("COLUMNS", "123", 1);
  EXPECT_EQ(TerminalColumns(fds[1]), 123);
  unsetenv("COLUMNS");
  EXPECT_EQ(TerminalColumns(fds[1]), 80);
  close(fds[0]);
  close(fds[1]);
}

}  // namespace
}  // namespace radarcal::cli
