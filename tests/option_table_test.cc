// The option tables are the one source of every estimator default: each field
// reads and writes its struct member, the command line shows the struct's
// default for every flag, and study.json lists every setting.
#include "radarcal/estimators/option_table.h"

#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "radarcal/study/study.h"
#include "test_util.h"

namespace radarcal {
namespace {

// A well-formed value different from `text` for a field of `type`.
std::string OtherValue(OptionType type, const std::string& text,
                       const std::string& name) {
  switch (type) {
    case OptionType::kDouble:
      return OptionNumberText(std::stod(text) + 0.125);
    case OptionType::kInt:
      return std::to_string(std::stoi(text) + 3);
    case OptionType::kBool:
      return text == "true" ? "false" : "true";
    case OptionType::kOptionalDouble:
      return text.empty() ? "42.5" : "";
    case OptionType::kString:
      if (name == "loss") return text == "cauchy" ? "huber" : "cauchy";
      if (name == "linear_solver") return "cgnr";
      if (name == "baseline_height_model") return "known_height";
      if (name == "covariance") return text == "model" ? "sandwich" : "model";
      if (name == "solver") return text == "ceres" ? "banded" : "ceres";
      if (name == "azimuth_model")
        return text == "constant" ? "harmonic,range" : "constant";
      if (name == "height_model")
        return text == "constant" ? "profile" : "constant";
      if (name == "model") return text == "auto" ? "constant" : "auto";
      break;
  }
  ADD_FAILURE() << "no other value for " << name;
  return text;
}

template <typename Options>
void ExpectEveryFieldReadsAndWritesItsMember(
    const OptionTable<Options>& table) {
  const Options defaults;
  for (const OptionField<Options>& field : table) {
    SCOPED_TRACE(field.name);
    Options options;
    std::string why;
    const std::string text = field.get(defaults);
    ASSERT_TRUE(field.set(text, &options, &why)) << why;
    EXPECT_EQ(field.get(options), text);
    const std::string other = OtherValue(field.type, text, field.name);
    ASSERT_TRUE(field.set(other, &options, &why)) << why;
    EXPECT_EQ(field.get(options), other);
    // Only this field moved (model sets the components that have a
    // setting of their own: it is applied first, they override it).
    const std::set<std::string> components = {"height_model", "azimuth_model"};
    for (const OptionField<Options>& rest : table) {
      if (rest.name != field.name &&
          !(field.name == "model" && components.count(rest.name) > 0)) {
        EXPECT_EQ(rest.get(options), rest.get(defaults)) << rest.name;
      }
    }
    EXPECT_FALSE(field.set("x1", &options, &why));
  }
}

TEST(OptionTable, EveryFieldReadsAndWritesItsOwnMember) {
  ExpectEveryFieldReadsAndWritesItsMember(BatchOptionTable());
  ExpectEveryFieldReadsAndWritesItsMember(EpochAverageOptionTable());
}

TEST(OptionTable, NamesAreUniqueAcrossTables) {
  std::map<std::string, int> seen;
  for (const auto& f : BatchOptionTable()) ++seen[f.name];
  for (const auto& f : EpochAverageOptionTable()) ++seen[f.name];
  for (const auto& [name, count] : seen) EXPECT_EQ(count, 1) << name;
}

TEST(OptionTable, TheLibraryDefaultIsTheMeasuredLoss) {
  EXPECT_EQ(FindOption(BatchOptionTable(), "loss")->get(BatchOptions()),
            "mixture");
}

// `radarcal help <command>` prints "--name (type, default: X)" for every flag;
// each table field's printed default must be its struct's default.
class OptionTableCli : public testing::TempDirTest {
 protected:
  std::map<std::string, std::string> HelpDefaults(const std::string& command) {
    const testing::CliResult result = RunCli({"help", command});
    EXPECT_EQ(result.code, 0) << result.err;
    std::map<std::string, std::string> defaults;
    const std::regex line(R"(^  --(\w+) \(([^,]+), default: (.*)\)$)");
    std::istringstream in(result.out);
    for (std::string text; std::getline(in, text);) {
      std::smatch m;
      if (std::regex_match(text, m, line)) defaults[m[1]] = m[3];
    }
    return defaults;
  }

  template <typename Options>
  void ExpectHelpShowsStructDefaults(const OptionTable<Options>& table,
                                     const std::string& command) {
    const std::map<std::string, std::string> shown = HelpDefaults(command);
    const Options defaults;
    for (const OptionField<Options>& field : table) {
      SCOPED_TRACE(command + " --" + field.name);
      ASSERT_EQ(shown.count(field.name), 1u);
      const std::string text = field.get(defaults);
      const std::string& flag = shown.at(field.name);
      if (field.type == OptionType::kDouble) {
        EXPECT_EQ(std::stod(flag), std::stod(text));
      } else {
        EXPECT_EQ(flag, text.empty() ? "\"\"" : text);
      }
    }
  }
};

TEST_F(OptionTableCli, FlagDefaultsAreTheStructDefaults) {
  for (const char* command : {"calibrate", "study", "demo"}) {
    ExpectHelpShowsStructDefaults(BatchOptionTable(), command);
    ExpectHelpShowsStructDefaults(EpochAverageOptionTable(), command);
  }
  ExpectHelpShowsStructDefaults(BatchOptionTable(), "crlb");
  ExpectHelpShowsStructDefaults(BatchOptionTable(), "bench");
}

TEST(OptionTable, StudyJsonListsEverySetting) {
  const Problem problem = testing::LoadProblem("paper_4radar");
  StudyOptions options;
  options.baseline.target_height_m = 20.0;
  const nlohmann::json config =
      nlohmann::json::parse(StudyConfigJson("text", problem, options));
  for (const auto& field : BatchOptionTable())
    EXPECT_TRUE(config["batch"].contains(field.name)) << field.name;
  for (const auto& field : EpochAverageOptionTable())
    EXPECT_TRUE(config["epoch_average"].contains(field.name)) << field.name;
  EXPECT_EQ(config["batch"]["solver_threads"], 1);
  EXPECT_EQ(config["epoch_average"]["target_height_m"], 20.0);
}

}  // namespace
}  // namespace radarcal
