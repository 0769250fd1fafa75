// The bad-input rule of the radarcal command line, one test per case of the
// manifest tests/data/bad/cases.tsv (its header documents the format): bad
// input or usage exits with the expected code, the first stderr line is the
// expected "path:line: reason" (or "path:/json/pointer: reason", or a usage
// reason), a bad input file gives exactly one stderr line, stdout stays empty,
// and nothing at all is left in the case's output folder. Also checks the
// manifest itself (well formed, >= 30 cases, every corpus file used, every
// named file present) and that the good companion files are accepted, so that
// each case fails for its one bad file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace radarcal {
namespace {

namespace fs = std::filesystem;

const std::string kBadDir = std::string(RADARCAL_TEST_DATA_DIR) + "/bad";
const std::string kGoodDir = std::string(RADARCAL_TEST_DATA_DIR) + "/good";
const std::string kManifestPath = kBadDir + "/cases.tsv";
constexpr size_t kMinCases = 30;

struct BadInputCase {
  std::string name;
  std::string args;  // with {bad}, {good}, {out}
  int exit_code = 0;
  std::string stderr_prefix;  // with {bad}, {good}, {out}
  int manifest_line = 0;
};

// How gtest (and so the ctest test list) shows a case: where it is defined.
void PrintTo(const BadInputCase& c, std::ostream* os) {
  *os << "cases.tsv:" << c.manifest_line;
}

struct Manifest {
  std::vector<BadInputCase> cases;
  std::vector<std::string> errors;  // "cases.tsv:line: what is wrong"
};

std::vector<std::string> Split(const std::string& text, char separator,
                               bool keep_empty) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) {
    if (keep_empty || !part.empty()) parts.push_back(part);
  }
  if (keep_empty && !text.empty() && text.back() == separator)
    parts.push_back("");
  return parts;
}

Manifest ParseManifest() {
  Manifest manifest;
  std::ifstream in(kManifestPath);
  if (!in) {
    manifest.errors.push_back(kManifestPath + ":0: cannot open");
    return manifest;
  }
  std::set<std::string> names;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    auto error = [&](const std::string& what) {
      manifest.errors.push_back("cases.tsv:" + std::to_string(number) + ": " +
                                what);
    };
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#')
      continue;
    const std::vector<std::string> fields = Split(line, '\t', true);
    if (fields.size() != 4) {
      error("expected 4 tab-separated fields, got " +
            std::to_string(fields.size()));
      continue;
    }
    BadInputCase c;
    c.name = fields[0];
    c.args = fields[1];
    c.stderr_prefix = fields[3];
    c.manifest_line = number;
    bool name_ok = !c.name.empty();
    for (const char ch : c.name) {
      name_ok = name_ok &&
                (std::islower(static_cast<unsigned char>(ch)) ||
                 std::isdigit(static_cast<unsigned char>(ch)) || ch == '_');
    }
    if (!name_ok) {
      error("case name '" + c.name + "' must be [a-z0-9_]+");
      continue;
    }
    if (!names.insert(c.name).second) {
      error("duplicate case name '" + c.name + "'");
      continue;
    }
    const std::string& code = fields[2];
    if (code.empty() ||
        code.find_first_not_of("0123456789") != std::string::npos) {
      error("exit code '" + code + "' is not a number");
      continue;
    }
    c.exit_code = std::stoi(code);
    if (c.stderr_prefix.empty()) {
      error("empty expected stderr line");
      continue;
    }
    manifest.cases.push_back(std::move(c));
  }
  return manifest;
}

const Manifest& LoadManifest() {
  static const Manifest* const manifest = new Manifest(ParseManifest());
  return *manifest;
}

std::string ReplaceAll(std::string text, const std::string& token,
                       const std::string& value) {
  for (size_t at = text.find(token); at != std::string::npos;
       at = text.find(token, at + value.size())) {
    text.replace(at, token.size(), value);
  }
  return text;
}

std::string Substitute(const std::string& text, const std::string& out_dir) {
  return ReplaceAll(
      ReplaceAll(ReplaceAll(text, "{bad}", kBadDir), "{good}", kGoodDir),
      "{out}", out_dir);
}

std::string ReadAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

struct RunResult {
  int exit_code = -1;  // 128 + signal when the CLI crashed
  std::string out;
  std::string err;
};

// Runs the radarcal CLI in `working_dir` with stdin from /dev/null and stdout
// and stderr captured separately into files under `capture_dir`.
RunResult RunCli(const std::vector<std::string>& args,
                 const fs::path& working_dir, const fs::path& capture_dir) {
  RunResult result;
  const std::string out_path = (capture_dir / "stdout").string();
  const std::string err_path = (capture_dir / "stderr").string();
  std::vector<std::string> argv_strings = {RADARCAL_BINARY};
  argv_strings.insert(argv_strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : argv_strings) argv.push_back(s.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addchdir_np(&actions, working_dir.c_str());
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, RADARCAL_BINARY, &actions, nullptr,
                                  argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    result.err = "posix_spawn failed: " + std::to_string(spawned);
    return result;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    result.exit_code = 128 + WTERMSIG(status);
  }
  result.out = ReadAll(out_path);
  result.err = ReadAll(err_path);
  return result;
}

// Every file and folder below `dir`, relative to it, one per line.
std::string ListEntries(const fs::path& dir) {
  std::string list;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return list;
  for (const fs::directory_entry& entry :
       fs::recursive_directory_iterator(dir, ec)) {
    list += fs::relative(entry.path(), dir).string() +
            (entry.is_directory() ? "/" : "") + "\n";
  }
  return list;
}

// A fresh, empty {out} folder and a capture folder beside it per test.
class CliRunTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* info =
        ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "_" +
                       info->name() + "_" + std::to_string(::getpid());
    for (char& ch : name) {
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    }
    root_ = fs::temp_directory_path() / ("radarcal_cli_bad_input_" + name);
    fs::remove_all(root_);
    out_dir_ = root_ / "out";
    capture_dir_ = root_ / "capture";
    fs::create_directories(out_dir_);
    fs::create_directories(capture_dir_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // An estimation failure (exit 3): one stderr line per failed estimator,
  // and the only output is run/calibration.json, every result failed and
  // without a single correction.
  void ExpectOnlyFailedCalibration(const RunResult& result) {
    for (const std::string& line : Split(result.err, '\n', false)) {
      EXPECT_EQ(line.rfind("radarcal: ", 0), 0u) << line;
    }
    EXPECT_EQ(ListEntries(out_dir_), "run/\nrun/calibration.json\n");
    const nlohmann::json calibration = nlohmann::json::parse(
        ReadAll((out_dir_ / "run" / "calibration.json").string()), nullptr,
        false);
    ASSERT_TRUE(calibration.is_object());
    for (const nlohmann::json& r : calibration.at("results")) {
      EXPECT_EQ(r.at("status"), "failed");
      for (const nlohmann::json& radar : r.at("radars")) {
        EXPECT_TRUE(radar.at("azimuth_correction_deg").is_null());
      }
    }
  }

  RunResult Run(const std::string& args) {
    return RunCli(Split(Substitute(args, out_dir_.string()), ' ', false),
                  out_dir_, capture_dir_);
  }

  fs::path root_, out_dir_, capture_dir_;
};

class CliBadInputTest : public CliRunTest,
                        public ::testing::WithParamInterface<BadInputCase> {};

TEST_P(CliBadInputTest, Case) {
  const BadInputCase& c = GetParam();
  const std::string command = "radarcal " + Substitute(c.args, out_dir_);
  const RunResult result = Run(c.args);
  SCOPED_TRACE("cases.tsv:" + std::to_string(c.manifest_line) + ": " + command +
               "\n--- stderr ---\n" + result.err + "--- stdout ---\n" +
               result.out + "---");

  EXPECT_EQ(result.exit_code, c.exit_code);
  const std::string first_line = result.err.substr(0, result.err.find('\n'));
  const std::string expected = Substitute(c.stderr_prefix, out_dir_);
  EXPECT_EQ(first_line.substr(0, expected.size()), expected)
      << "the first stderr line must start with the expected text";
  if (c.exit_code == 3) {
    ExpectOnlyFailedCalibration(result);
    return;
  }
  const bool usage = c.name.rfind("usage_", 0) == 0;
  if (!usage) {
    EXPECT_EQ(result.err, first_line + "\n")
        << "bad input must give exactly one line on stderr";
  }
  EXPECT_EQ(result.out, "") << "nothing may be printed on stdout";
  EXPECT_EQ(ListEntries(out_dir_), "")
      << "the output folder must stay empty (no outputs, temporaries or "
         "folders)";
}

INSTANTIATE_TEST_SUITE_P(BadInput, CliBadInputTest,
                         ::testing::ValuesIn(LoadManifest().cases),
                         [](const ::testing::TestParamInfo<BadInputCase>& p) {
                           return p.param.name;
                         });

TEST(CliBadInputManifestTest, IsWellFormed) {
  for (const std::string& error : LoadManifest().errors) ADD_FAILURE() << error;
}

TEST(CliBadInputManifestTest, HasAtLeast30Cases) {
  EXPECT_GE(LoadManifest().cases.size(), kMinCases);
}

// An unused corpus file is a case someone forgot; a named file that does not
// exist (other than the deliberate no_such_* ones) is a typo in the manifest.
TEST(CliBadInputManifestTest, EveryCorpusFileIsUsedAndEveryNamedFileExists) {
  std::set<std::string> named;
  for (const BadInputCase& c : LoadManifest().cases) {
    for (const std::string& token : Split(c.args, ' ', false)) {
      const size_t equals = token.find('=');
      const std::string value =
          equals == std::string::npos ? token : token.substr(equals + 1);
      if (value.rfind("{bad}/", 0) != 0 && value.rfind("{good}/", 0) != 0)
        continue;
      named.insert(fs::path(Substitute(value, "")).lexically_normal().string());
      if (fs::path(value).filename().string().rfind("no_such_", 0) != 0) {
        EXPECT_TRUE(fs::exists(Substitute(value, "")))
            << c.name << " names a missing file: " << value;
      }
    }
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(kBadDir)) {
    const std::string path = entry.path().lexically_normal().string();
    if (entry.path().filename() == "cases.tsv") continue;
    EXPECT_EQ(named.count(path), 1u)
        << "no case uses " << entry.path().filename();
  }
}

// The companions in tests/data/good are valid, so each case fails because of
// its one bad file; and files written to {out} are seen by ListEntries.
using CliGoodCompanionsTest = CliRunTest;

TEST_F(CliGoodCompanionsTest, AreAcceptedByEveryCommand) {
  RunResult r =
      Run("simulate --problem={good}/problem.json --seed=1 "
          "--output_dir={out}/sim");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r =
      Run("calibrate --network={good}/network.json "
          "--measurements={good}/measurements.csv --output_dir={out}/run "
          "--estimator=both");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r =
      Run("apply --calibration={good}/calibration.json "
          "--measurements={good}/measurements.csv "
          "--output={out}/corrected.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  r =
      Run("import --format=asterix048 --input={good}/flight_asterix.ast "
          "--network={good}/network_asterix.json --output_dir={out}/imp");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string entries = ListEntries(out_dir_);
  for (const char* file :
       {"sim/network.json", "sim/measurements.csv", "sim/truth.json",
        "run/calibration.json", "corrected.csv", "imp/measurements.csv"}) {
    EXPECT_NE(entries.find(std::string(file) + "\n"), std::string::npos)
        << file << " missing from:\n"
        << entries;
  }
}

}  // namespace
}  // namespace radarcal
