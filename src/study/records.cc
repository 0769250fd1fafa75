// Run records: JSON lines for the checkpoint, tidy CSV for notebooks.
#include "radarcal/study/records.h"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/format.h"
#include "radarcal/io/json.h"

namespace radarcal {
namespace {

double NumberFrom(const nlohmann::json& j) {
  return j.is_number() ? j.get<double>() : kNaN;
}

// Six significant digits, locale-independent; "" for NaN (p-values reach
// 1e-300, so fixed decimals will not do).
std::string Significant(double value) {
  if (!std::isfinite(value)) return "";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value,
                                    std::chars_format::general, 6);
  return std::string(buffer, result.ptr);
}

// A diagnostic number as the checkpoint keeps it: six significant digits
// (what diagnostics.csv prints), null for NaN.
nlohmann::ordered_json Rounded(double value) {
  const std::string text = Significant(value);
  return text.empty() ? nlohmann::ordered_json(nullptr)
                      : nlohmann::ordered_json(NumberOf(text));
}

// Per radar a list of [test, p, conditional p, failed, effect, sigma].
nlohmann::ordered_json DiagnosticsToJson(
    const std::vector<std::vector<DiagnosticOutcome>>& diagnostics) {
  nlohmann::ordered_json radars = nlohmann::ordered_json::array();
  for (const std::vector<DiagnosticOutcome>& tests : diagnostics) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const DiagnosticOutcome& d : tests) {
      list.push_back({d.test, Rounded(d.p_value),
                      Rounded(d.conditional_p_value), d.failed ? 1 : 0,
                      Rounded(d.effect), Rounded(d.effect_sigma)});
    }
    radars.push_back(list);
  }
  return radars;
}

std::vector<std::vector<DiagnosticOutcome>> DiagnosticsFromJson(
    const nlohmann::json& radars) {
  std::vector<std::vector<DiagnosticOutcome>> diagnostics;
  for (const nlohmann::json& tests : radars) {
    std::vector<DiagnosticOutcome> list;
    for (const nlohmann::json& t : tests) {
      DiagnosticOutcome d;
      d.test = t.at(0).get<std::string>();
      d.p_value = NumberFrom(t.at(1));
      d.conditional_p_value = NumberFrom(t.at(2));
      d.failed = t.at(3).get<int>() != 0;
      d.effect = NumberFrom(t.at(4));
      d.effect_sigma = NumberFrom(t.at(5));
      list.push_back(d);
    }
    diagnostics.push_back(std::move(list));
  }
  return diagnostics;
}

}  // namespace

namespace {

// The file keys an outcome's iterations may have (Calibration).
constexpr const char* kIterationKeys[] = {"lm_iterations",
                                          "gauss_newton_iterations"};

nlohmann::ordered_json Numbers(const std::vector<double>& values) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (double v : values) list.push_back(JsonNumberOrNull(v));
  return list;
}

std::vector<double> NumbersFrom(const nlohmann::json& list) {
  std::vector<double> values;
  for (const nlohmann::json& v : list) values.push_back(NumberFrom(v));
  return values;
}

nlohmann::ordered_json OutcomeToJson(const EstimatorOutcome& o) {
  nlohmann::ordered_json e;
  e["estimator"] = o.estimator;
  e["converged"] = o.converged;
  e[o.iterations_key] = o.iterations;
  e["solve_ms"] = o.solve_ms;
  e["azimuth_correction_deg"] = Numbers(o.azimuth_correction_deg);
  e["error_deg"] = Numbers(o.error_deg);
  e["azimuth_correction_sigma_deg"] = Numbers(o.azimuth_correction_sigma_deg);
  e["detections"] = o.detections;
  e["detections_used"] = o.detections_used;
  e["outliers"] = o.outliers;
  if (!o.azimuth_models.empty()) e["azimuth_models"] = o.azimuth_models;
  if (!o.height_model.empty()) e["height_model"] = o.height_model;
  if (!o.nuisance_models.empty()) e["nuisance_models"] = o.nuisance_models;
  if (!o.diagnostics.empty())
    e["diagnostics"] = DiagnosticsToJson(o.diagnostics);
  return e;
}

// Throws nlohmann::json::exception on a missing key or a wrong type.
EstimatorOutcome OutcomeFromJson(const nlohmann::json& e, size_t radars,
                                 bool* complete) {
  EstimatorOutcome o;
  o.estimator = e.at("estimator").get<std::string>();
  o.converged = e.at("converged").get<bool>();
  for (const char* key : kIterationKeys) {
    if (!e.contains(key)) continue;
    o.iterations_key = key;
    o.iterations = e.at(key).get<int>();
  }
  o.solve_ms = e.at("solve_ms").get<double>();
  o.azimuth_correction_deg = NumbersFrom(e.at("azimuth_correction_deg"));
  o.error_deg = NumbersFrom(e.at("error_deg"));
  o.azimuth_correction_sigma_deg =
      NumbersFrom(e.at("azimuth_correction_sigma_deg"));
  o.detections = e.at("detections").get<std::vector<int>>();
  o.detections_used = e.at("detections_used").get<std::vector<int>>();
  o.outliers = e.at("outliers").get<std::vector<int>>();
  if (e.contains("diagnostics"))
    o.diagnostics = DiagnosticsFromJson(e.at("diagnostics"));
  if (e.contains("azimuth_models"))
    o.azimuth_models = e.at("azimuth_models").get<std::vector<std::string>>();
  if (e.contains("height_model"))
    o.height_model = e.at("height_model").get<std::string>();
  if (e.contains("nuisance_models")) {
    o.nuisance_models = e.at("nuisance_models").get<std::vector<std::string>>();
  }
  const auto sized = [radars](size_t n) { return n == radars; };
  *complete = o.iterations_key != "iterations" &&
              sized(o.azimuth_correction_deg.size()) &&
              sized(o.error_deg.size()) &&
              sized(o.azimuth_correction_sigma_deg.size()) &&
              sized(o.detections.size()) && sized(o.detections_used.size()) &&
              sized(o.outliers.size()) &&
              (o.diagnostics.empty() || sized(o.diagnostics.size())) &&
              (o.azimuth_models.empty() || sized(o.azimuth_models.size())) &&
              (o.nuisance_models.empty() || sized(o.nuisance_models.size()));
  return o;
}

}  // namespace

std::string RecordToJsonLine(const RunRecord& record) {
  nlohmann::ordered_json j;
  j["run"] = record.run;
  j["seed"] = record.seed;
  j["radars"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < record.truth.size(); ++r) {
    const RadarTruth& t = record.truth[r];
    j["radars"].push_back({{"radar_id", t.id},
                           {"azimuth_bias_deg", RadToDeg(t.azimuth_bias_rad)},
                           {"range_sigma_m", t.range_sigma_m},
                           {"azimuth_sigma_deg", RadToDeg(t.azimuth_sigma_rad)},
                           {"scan_rate_hz", t.scan_rate_hz},
                           {"crlb_deg", JsonNumberOrNull(record.crlb_deg[r])}});
  }
  j["outcomes"] = nlohmann::ordered_json::array();
  for (const EstimatorOutcome& o : record.outcomes)
    j["outcomes"].push_back(OutcomeToJson(o));
  return j.dump();
}

bool RecordFromJsonLine(const std::string& line, RunRecord* record) {
  nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  try {
    RunRecord r;
    r.run = j.at("run").get<long>();
    r.seed = j.at("seed").get<std::uint64_t>();
    for (const nlohmann::json& radar : j.at("radars")) {
      RadarTruth t;
      t.id = radar.at("radar_id").get<std::string>();
      t.azimuth_bias_rad = DegToRad(radar.at("azimuth_bias_deg").get<double>());
      t.range_sigma_m = radar.at("range_sigma_m").get<double>();
      t.azimuth_sigma_rad =
          DegToRad(radar.at("azimuth_sigma_deg").get<double>());
      t.scan_rate_hz = radar.at("scan_rate_hz").get<double>();
      r.truth.push_back(t);
      r.crlb_deg.push_back(NumberFrom(radar.at("crlb_deg")));
    }
    for (const nlohmann::json& e : j.at("outcomes")) {
      bool complete = false;
      r.outcomes.push_back(OutcomeFromJson(e, r.truth.size(), &complete));
      if (!complete) return false;
    }
    if (r.truth.empty() || r.outcomes.empty()) return false;
    *record = std::move(r);
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

double ImprovementPercent(double before, double after) {
  const double magnitude = std::abs(before);
  if (!(magnitude > 0.0) || !std::isfinite(after)) return kNaN;
  return (magnitude - std::abs(after)) / magnitude * 100.0;
}

const std::vector<std::string>& RunsColumns() {
  static const std::vector<std::string> columns = {
      "run",
      "seed",
      "radar_id",
      "estimator",
      "range_sigma_m",
      "azimuth_sigma_deg",
      "scan_rate_hz",
      "true_bias_deg",
      "true_correction_deg",
      "azimuth_correction_deg",
      "azimuth_correction_sigma_deg",
      "error_deg",
      "improvement_pct",
      "crlb_deg",
      "status",
      "detections",
      "detections_used",
      "outliers",
      "lm_iterations",
      "gauss_newton_iterations",
      "azimuth_model",
      "height_model",
      "nuisance_model"};
  return columns;
}

namespace {

// The iteration count under its own column, the other column empty.
void IterationCells(const EstimatorOutcome& o, CsvLine* line) {
  for (const char* key : kIterationKeys) {
    if (o.iterations_key == key) {
      line->Integer(o.iterations);
    } else {
      line->Text("");
    }
  }
}

}  // namespace

std::string RunsCsv(const std::vector<RunRecord>& records) {
  std::string csv = CsvHeader(RunsColumns());
  CsvLine line;
  for (const RunRecord& record : records) {
    for (const EstimatorOutcome& o : record.outcomes) {
      for (size_t r = 0; r < record.truth.size(); ++r) {
        const RadarTruth& t = record.truth[r];
        const double error = o.converged ? o.error_deg[r] : kNaN;
        line.Integer(record.run)
            .Text(std::to_string(record.seed))
            .Text(t.id)
            .Text(o.estimator)
            .Fixed(t.range_sigma_m, 3)
            .Fixed(RadToDeg(t.azimuth_sigma_rad), 3)
            .Fixed(t.scan_rate_hz, 3)
            .Fixed(RadToDeg(t.azimuth_bias_rad), 6)
            .Fixed(RadToDeg(CorrectionFromBias(t.azimuth_bias_rad)), 6)
            .Cell(o.converged ? o.azimuth_correction_deg[r] : kNaN, 6)
            .Cell(o.converged ? o.azimuth_correction_sigma_deg[r] : kNaN, 6)
            .Cell(error, 6)
            .Cell(ImprovementPercent(RadToDeg(t.azimuth_bias_rad), error), 3)
            .Cell(record.crlb_deg[r], 6)
            .Text(o.converged ? "converged" : "failed")
            .Integer(o.detections[r])
            .Integer(o.detections_used[r])
            .Integer(o.outliers[r]);
        IterationCells(o, &line);
        line.Quoted(o.azimuth_models.empty() ? "" : o.azimuth_models[r])
            .Quoted(o.height_model)
            .Quoted(o.nuisance_models.empty() ? "" : o.nuisance_models[r])
            .AppendTo(&csv);
      }
    }
  }
  return csv;
}

std::string TimingsCsv(const std::vector<RunRecord>& records) {
  std::string csv = CsvHeader({"run", "estimator", "solve_ms", "lm_iterations",
                               "gauss_newton_iterations", "status"});
  CsvLine line;
  for (const RunRecord& record : records) {
    for (const EstimatorOutcome& o : record.outcomes) {
      line.Integer(record.run).Text(o.estimator).Fixed(o.solve_ms, 3);
      IterationCells(o, &line);
      line.Text(o.converged ? "converged" : "failed").AppendTo(&csv);
    }
  }
  return csv;
}

std::string DiagnosticsCsv(const std::vector<RunRecord>& records) {
  std::string csv =
      CsvHeader({"run", "seed", "radar_id", "estimator", "test", "p_value",
                 "conditional_p_value", "failed", "effect", "effect_sigma"});
  CsvLine line;
  for (const RunRecord& record : records) {
    for (const EstimatorOutcome& o : record.outcomes) {
      for (size_t r = 0; r < o.diagnostics.size(); ++r) {
        for (const DiagnosticOutcome& d : o.diagnostics[r]) {
          line.Integer(record.run)
              .Text(std::to_string(record.seed))
              .Text(record.truth[r].id)
              .Text(o.estimator)
              .Text(d.test)
              .Text(Significant(d.p_value))
              .Text(Significant(d.conditional_p_value))
              .Flag(d.failed)
              .Text(Significant(d.effect))
              .Text(Significant(d.effect_sigma))
              .AppendTo(&csv);
        }
      }
    }
  }
  return csv;
}

}  // namespace radarcal
