// io/data_dir: the bundled data is found where it was given, from the
// environment, or at the fixed places beside the binary, never above them.
#include "radarcal/io/data_dir.h"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>

#include "test_util.h"

namespace radarcal {
namespace {

namespace fs = std::filesystem;

class DataDirTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    unsetenv(kDataDirEnvironment);
  }
  void TearDown() override {
    unsetenv(kDataDirEnvironment);
    TempDirTest::TearDown();
  }
  // A data folder (problems/ and data/) at `path`.
  std::string MakeData(const std::string& path) {
    fs::create_directories(Dir(path) + "/problems");
    fs::create_directories(Dir(path) + "/data");
    return Dir(path);
  }
};

TEST_F(DataDirTest, FindsTheInstallPrefixBesideTheBinary) {
  const std::string share = MakeData("prefix/share/radarcal");
  fs::create_directories(Dir("prefix/bin"));
  std::string dir, why;
  ASSERT_TRUE(
      FindDataDir("", Dir("prefix/bin/radarcal"), kDataBesideCli, &dir, &why))
      << why;
  EXPECT_TRUE(fs::equivalent(dir, share));
}

TEST_F(DataDirTest, NeverLooksAboveTheFixedPlaces) {
  // A prefix moved into a tree that has data of its own two levels up.
  MakeData("share/radarcal");
  fs::create_directories(Dir("tree/prefix/bin"));
  std::string dir, why;
  EXPECT_FALSE(FindDataDir("", Dir("tree/prefix/bin/radarcal"), kDataBesideCli,
                           &dir, &why));
  EXPECT_NE(why.find("not found"), std::string::npos) << why;
  EXPECT_NE(why.find("--data_dir"), std::string::npos) << why;
  EXPECT_NE(why.find(kDataDirEnvironment), std::string::npos) << why;
}

TEST_F(DataDirTest, TheFlagThenTheEnvironmentWin) {
  MakeData("prefix/share/radarcal");
  const std::string env = MakeData("from_env");
  const std::string flag = MakeData("from_flag");
  const std::string binary = Dir("prefix/bin/radarcal");
  setenv(kDataDirEnvironment, env.c_str(), 1);
  std::string dir, why;
  ASSERT_TRUE(FindDataDir(flag, binary, kDataBesideCli, &dir, &why)) << why;
  EXPECT_EQ(dir, flag);
  ASSERT_TRUE(FindDataDir("", binary, kDataBesideCli, &dir, &why)) << why;
  EXPECT_EQ(dir, env);
}

TEST_F(DataDirTest, AGivenFolderWithoutDataIsAnError) {
  MakeData("prefix/share/radarcal");
  fs::create_directories(Dir("empty"));
  std::string dir, why;
  EXPECT_FALSE(FindDataDir(Dir("empty"), Dir("prefix/bin/radarcal"),
                           kDataBesideCli, &dir, &why));
  EXPECT_EQ(why, "--data_dir " + Dir("empty") +
                     ": not a radarcal data folder (it needs problems/ and "
                     "data/)");
  setenv(kDataDirEnvironment, Dir("empty").c_str(), 1);
  EXPECT_FALSE(
      FindDataDir("", Dir("prefix/bin/radarcal"), kDataBesideCli, &dir, &why));
  EXPECT_EQ(why.rfind(kDataDirEnvironment, 0), 0u) << why;
}

TEST_F(DataDirTest, TheRunningExecutableIsThisTest) {
  EXPECT_EQ(fs::path(RunningExecutablePath()).filename(), "data_dir_test");
}

}  // namespace
}  // namespace radarcal
