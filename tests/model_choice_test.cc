// --model (issue 13): its grammar and errors, per-component flags that
// override it, --model=constant as the estimator before auto (bit for bit),
// and the automatic choice of each radar's range bias and clock offset: taken
// on a flight with that fault on one radar, for that radar only, and not on a
// clean flight.
#include "radarcal/estimators/model_choice.h"

#include <gtest/gtest.h>

#include <cmath>

#include "radarcal/estimators/batch.h"
#include "radarcal/estimators/option_table.h"
#include "radarcal/sim/simulator.h"
#include "test_util.h"

namespace radarcal {
namespace {

BatchModel Parsed(const std::string& text) {
  BatchModel model;
  std::string why;
  EXPECT_TRUE(ParseModelOption(text, &model, &why)) << text << ": " << why;
  return model;
}

TEST(ModelOption, DefaultIsAutoForEveryComponent) {
  const BatchModel model;
  EXPECT_EQ(model.model, "auto");
  EXPECT_TRUE(model.auto_height_model);
  EXPECT_TRUE(model.auto_azimuth_model);
  EXPECT_TRUE(model.auto_range_bias);
  EXPECT_TRUE(model.auto_time_offset);
}

TEST(ModelOption, ConstantHoldsEveryComponent) {
  const BatchModel model = Parsed("constant");
  EXPECT_FALSE(model.auto_height_model || model.height_profile);
  EXPECT_FALSE(model.auto_azimuth_model || model.HasAzimuthTerms());
  EXPECT_FALSE(model.auto_range_bias || model.AnyRangeBias());
  EXPECT_FALSE(model.auto_time_offset || model.AnyTimeOffset());
}

TEST(ModelOption, ListEstimatesItsTermsAndHoldsTheRest) {
  const BatchModel all = Parsed("profile,harmonic,range_bias,clock_offset");
  EXPECT_TRUE(all.height_profile);
  EXPECT_FALSE(all.auto_height_model);
  EXPECT_EQ(AzimuthModelName(all.azimuth_terms), "harmonic");
  EXPECT_FALSE(all.auto_azimuth_model);
  EXPECT_TRUE(all.estimate_range_bias && all.estimate_time_offset);
  EXPECT_FALSE(all.auto_range_bias || all.auto_time_offset);

  const BatchModel two = Parsed("harmonic2,range");
  EXPECT_EQ(AzimuthModelName(two.azimuth_terms), "harmonic2,range");
  EXPECT_FALSE(two.height_profile || two.auto_height_model);
  EXPECT_FALSE(two.estimate_range_bias || two.auto_range_bias);
}

TEST(ModelOption, AutoInAListChoosesTheComponentsNotListed) {
  const BatchModel model = Parsed("auto,range_bias");
  EXPECT_TRUE(model.estimate_range_bias);
  EXPECT_FALSE(model.auto_range_bias);
  EXPECT_TRUE(model.auto_time_offset);
  EXPECT_TRUE(model.auto_height_model);
  EXPECT_TRUE(model.auto_azimuth_model);
  const BatchModel profile = Parsed("profile,auto");
  EXPECT_TRUE(profile.height_profile);
  EXPECT_FALSE(profile.auto_height_model);
  EXPECT_TRUE(profile.auto_range_bias);
}

TEST(ModelOption, RejectsWhatIsNotInTheGrammar) {
  for (const char* text :
       {"", "tilted", "constant,profile", "profile,constant", "auto,", ",auto",
        "range_bias,range_bias", "Auto", "profile;harmonic"}) {
    BatchModel model;
    model.knot_interval_s = 0.5;
    std::string why;
    EXPECT_FALSE(ParseModelOption(text, &model, &why)) << text;
    EXPECT_NE(why.find("model: "), std::string::npos) << why;
    EXPECT_EQ(model.knot_interval_s, 0.5) << "a failed parse changed it";
    EXPECT_TRUE(model.auto_range_bias) << "a failed parse changed it";
  }
}

// The option table applies model first (its order), so a component's own
// setting given with it wins, whatever order they were written in.
TEST(ModelOption, ExplicitComponentSettingsOverrideIt) {
  const OptionTable<BatchOptions>& table = BatchOptionTable();
  ASSERT_EQ(table.front().name, "model");
  auto apply =
      [&](const std::vector<std::pair<std::string, std::string>>& settings) {
        BatchOptions o;
        std::string why;
        for (const OptionField<BatchOptions>& field : table) {
          for (const auto& [name, text] : settings) {
            if (name == field.name)
              EXPECT_TRUE(field.set(text, &o, &why)) << why;
          }
        }
        return o.model;
      };
  const BatchModel on = apply({{"estimate_range_bias", "true"},
                               {"height_model", "profile"},
                               {"model", "constant"}});
  EXPECT_TRUE(on.estimate_range_bias);
  EXPECT_FALSE(on.auto_range_bias);
  EXPECT_TRUE(on.height_profile);
  EXPECT_FALSE(on.auto_time_offset || on.estimate_time_offset);
  EXPECT_FALSE(on.auto_azimuth_model);

  const BatchModel off = apply({{"estimate_time_offset", "false"},
                                {"azimuth_model", "constant"},
                                {"model", "auto"}});
  EXPECT_FALSE(off.auto_time_offset || off.estimate_time_offset);
  EXPECT_FALSE(off.auto_azimuth_model);
  EXPECT_TRUE(off.auto_range_bias);
  EXPECT_TRUE(off.auto_height_model);
  EXPECT_EQ(table.front().get(BatchOptions()), "auto");
}

BatchOptions Constant() {
  BatchOptions o;
  std::string why;
  EXPECT_TRUE(ParseModelOption("constant", &o.model, &why)) << why;
  return o;
}

// paper_4radar with one radar's fault; seeds and sizes with wide margins.
SimulatedFlight FaultyFlight(bool range_bias, std::uint64_t seed) {
  Problem problem = testing::LoadProblem("paper_4radar");
  SensorModel& r2 = problem.radars[1].sensor;
  if (range_bias) {
    r2.range_bias_m = Distribution::Fixed(2.0);  // ~20 test sigmas
  } else {
    r2.time_offset_s = Distribution::Fixed(0.2);  // ~30 test sigmas
  }
  return testing::SimulateOrFail(problem, seed);
}

void ExpectChosenForR2Only(const SimulatedFlight& flight, bool range_bias) {
  const BatchResult result = CalibrateBatch(flight.log, BatchOptions());
  const Calibration& c = result.calibration;
  ASSERT_TRUE(c.IsUsable()) << c.message;
  const char* term = range_bias ? "range_bias" : "clock_offset";
  EXPECT_EQ(c.nuisance_model,
            std::string("auto: R2 ") + term + "; the others constant");
  for (int r = 0; r < 4; ++r) {
    const RadarCalibration& rc = c.radars[r];
    EXPECT_EQ(std::isfinite(range_bias ? rc.range_bias_m : rc.time_offset_s),
              r == 1)
        << rc.id;
  }
  const RadarCalibration& r2 = c.radars[1];
  if (range_bias) {
    EXPECT_NEAR(r2.range_bias_m, 2.0, 5.0 * r2.range_bias_sigma_m);
  } else {
    EXPECT_NEAR(r2.time_offset_s, 0.2, 5.0 * r2.time_offset_sigma_s);
  }
  ASSERT_FALSE(c.model_tests.empty());
  const ModelTest& test = c.model_tests.back();
  EXPECT_EQ(test.term, term);
  EXPECT_EQ(test.radar, "R2");
  EXPECT_TRUE(test.kept);
  EXPECT_LT(test.p_value, 1e-6);
  EXPECT_LT(test.inflation, 1.5);
  // The bound is of the model fitted.
  const BatchModel fitted = FittedModel(BatchOptions().model, c);
  EXPECT_EQ(
      range_bias ? fitted.EstimatesRangeBias(1) : fitted.EstimatesTimeOffset(1),
      true);
  EXPECT_FALSE(range_bias ? fitted.EstimatesRangeBias(0)
                          : fitted.EstimatesTimeOffset(0));

  // The constant model carries the fault into the biases.
  const Calibration held = CalibrateBatch(flight.log, Constant()).calibration;
  ASSERT_TRUE(held.IsUsable());
  EXPECT_TRUE(held.nuisance_model.empty());
  EXPECT_TRUE(std::isnan(held.radars[1].range_bias_m));
}

TEST(ModelChoice, AutoEstimatesARangeBiasWhereThereIsOne) {
  ExpectChosenForR2Only(FaultyFlight(true, 3), true);
}

TEST(ModelChoice, AutoEstimatesAClockOffsetWhereThereIsOne) {
  ExpectChosenForR2Only(FaultyFlight(false, 3), false);
}

// A clean flight: nothing is added, and the result is the constant model's,
// bit for bit.
TEST(ModelChoice, AutoAddsNothingToACleanFlight) {
  const SimulatedFlight clean =
      testing::SimulateOrFail(testing::LoadProblem("paper_4radar"), 3);
  const Calibration chosen =
      CalibrateBatch(clean.log, BatchOptions()).calibration;
  const Calibration held = CalibrateBatch(clean.log, Constant()).calibration;
  ASSERT_TRUE(chosen.IsUsable());
  EXPECT_EQ(chosen.nuisance_model, "auto: constant for every radar");
  EXPECT_TRUE(chosen.model_tests.empty());
  EXPECT_EQ(chosen.height_model, "auto: constant");
  for (int r = 0; r < 4; ++r) {
    EXPECT_TRUE(std::isnan(chosen.radars[r].range_bias_m));
    EXPECT_TRUE(std::isnan(chosen.radars[r].time_offset_s));
    EXPECT_EQ(chosen.radars[r].azimuth_correction_rad,
              held.radars[r].azimuth_correction_rad);
    EXPECT_EQ(chosen.radars[r].azimuth_correction_sigma_rad,
              held.radars[r].azimuth_correction_sigma_rad);
  }
}

// --model=constant writes the calibration.json the estimator wrote before
// auto existed, when every component was held by its own default flag.
class ModelCliTest : public testing::TempDirTest {};

TEST_F(ModelCliTest, ConstantIsTheEstimatorBeforeAuto) {
  const std::string flight = Dir("flight");
  ASSERT_EQ(RunCli({"simulate",
                    "--problem=" + testing::kSourceDir +
                        "/problems/paper_4radar.json",
                    "--seed=4", "--output_dir=" + flight})
                .code,
            0);
  auto calibrate = [&](const std::string& out, std::vector<std::string> flags) {
    std::vector<std::string> args = {
        "calibrate", "--network=" + flight + "/network.json",
        "--measurements=" + flight + "/measurements.csv",
        "--output_dir=" + Dir(out)};
    args.insert(args.end(), flags.begin(), flags.end());
    const testing::CliResult run = RunCli(args);
    EXPECT_EQ(run.code, 0) << run.err;
    return Dir(out) + "/calibration.json";
  };
  const std::string constant = calibrate("constant", {"--model=constant"});
  const std::string components = calibrate(
      "components",
      {"--height_model=constant", "--azimuth_model=constant",
       "--estimate_range_bias=false", "--estimate_time_offset=false"});
  const std::string script = testing::kSourceDir + "/tests/same_calibration.py";
  EXPECT_EQ(std::system(("/usr/bin/python3 " + script + " " + constant + " " +
                         components)
                            .c_str()),
            0);
  const std::string text = testing::Slurp(constant);
  EXPECT_EQ(text.find("nuisance_model"), std::string::npos);
  EXPECT_EQ(text.find("\"height_model\": \"constant\"") != std::string::npos,
            true);
  // The default chooses: its summary says so.
  const std::string automatic = calibrate("auto", {});
  EXPECT_NE(testing::Slurp(automatic).find(
                "\"nuisance_model\": \"auto: constant for every radar\""),
            std::string::npos);
}

}  // namespace
}  // namespace radarcal
