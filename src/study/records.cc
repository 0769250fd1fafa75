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

std::string RecordToJsonLine(const RunRecord& record) {
  nlohmann::ordered_json j;
  j["run"] = record.run;
  j["seed"] = record.seed;
  j["radars"] = nlohmann::ordered_json::array();
  for (size_t r = 0; r < record.truth.size(); ++r) {
    const RadarTruth& t = record.truth[r];
    j["radars"].push_back({{"id", t.id},
                           {"bias_rad", t.azimuth_bias_rad},
                           {"range_sigma_m", t.range_sigma_m},
                           {"azimuth_sigma_rad", t.azimuth_sigma_rad},
                           {"scan_rate_hz", t.scan_rate_hz},
                           {"crlb_rad", JsonNumberOrNull(record.crlb_rad[r])}});
  }
  j["outcomes"] = nlohmann::ordered_json::array();
  for (const EstimatorOutcome& o : record.outcomes) {
    nlohmann::ordered_json e;
    e["estimator"] = o.estimator;
    e["converged"] = o.converged;
    e["iterations"] = o.iterations;
    e["solve_ms"] = o.solve_ms;
    e["error_rad"] = nlohmann::ordered_json::array();
    e["sigma_rad"] = nlohmann::ordered_json::array();
    for (double v : o.error_after_rad)
      e["error_rad"].push_back(JsonNumberOrNull(v));
    for (double v : o.sigma_rad) e["sigma_rad"].push_back(JsonNumberOrNull(v));
    if (!o.azimuth_models.empty()) e["azimuth_models"] = o.azimuth_models;
    if (!o.diagnostics.empty())
      e["diagnostics"] = DiagnosticsToJson(o.diagnostics);
    j["outcomes"].push_back(e);
  }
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
      t.id = radar.at("id").get<std::string>();
      t.azimuth_bias_rad = radar.at("bias_rad").get<double>();
      t.range_sigma_m = radar.at("range_sigma_m").get<double>();
      t.azimuth_sigma_rad = radar.at("azimuth_sigma_rad").get<double>();
      t.scan_rate_hz = radar.at("scan_rate_hz").get<double>();
      r.truth.push_back(t);
      r.crlb_rad.push_back(NumberFrom(radar.at("crlb_rad")));
    }
    for (const nlohmann::json& e : j.at("outcomes")) {
      EstimatorOutcome o;
      o.estimator = e.at("estimator").get<std::string>();
      o.converged = e.at("converged").get<bool>();
      o.iterations = e.at("iterations").get<int>();
      o.solve_ms = e.at("solve_ms").get<double>();
      for (const nlohmann::json& v : e.at("error_rad"))
        o.error_after_rad.push_back(NumberFrom(v));
      for (const nlohmann::json& v : e.at("sigma_rad"))
        o.sigma_rad.push_back(NumberFrom(v));
      if (e.contains("diagnostics"))
        o.diagnostics = DiagnosticsFromJson(e.at("diagnostics"));
      if (e.contains("azimuth_models")) {
        o.azimuth_models =
            e.at("azimuth_models").get<std::vector<std::string>>();
      }
      if (o.error_after_rad.size() != r.truth.size() ||
          o.sigma_rad.size() != r.truth.size() ||
          (!o.diagnostics.empty() && o.diagnostics.size() != r.truth.size()) ||
          (!o.azimuth_models.empty() &&
           o.azimuth_models.size() != r.truth.size())) {
        return false;
      }
      r.outcomes.push_back(std::move(o));
    }
    if (r.truth.empty() || r.outcomes.empty()) return false;
    *record = std::move(r);
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

double ImprovementPercent(double before_rad, double after_rad) {
  const double before = std::abs(before_rad);
  if (!(before > 0.0) || !std::isfinite(after_rad)) return kNaN;
  return (before - std::abs(after_rad)) / before * 100.0;
}

std::string RunsCsv(const std::vector<RunRecord>& records) {
  std::string csv =
      CsvHeader({"run", "seed", "radar_id", "estimator", "range_sigma_m",
                 "azimuth_sigma_deg", "scan_rate_hz", "bias_before_deg",
                 "error_after_deg", "sigma_deg", "improvement_pct", "crlb_deg",
                 "status", "iterations", "azimuth_model"});
  CsvLine line;
  for (const RunRecord& record : records) {
    for (const EstimatorOutcome& o : record.outcomes) {
      for (size_t r = 0; r < record.truth.size(); ++r) {
        const RadarTruth& t = record.truth[r];
        const double after = o.converged ? o.error_after_rad[r] : kNaN;
        line.Integer(record.run)
            .Text(std::to_string(record.seed))
            .Text(t.id)
            .Text(o.estimator)
            .Fixed(t.range_sigma_m, 3)
            .Fixed(RadToDeg(t.azimuth_sigma_rad), 3)
            .Fixed(t.scan_rate_hz, 3)
            .Fixed(RadToDeg(t.azimuth_bias_rad), 6)
            .Cell(RadToDeg(after), 6)
            .Cell(o.converged ? RadToDeg(o.sigma_rad[r]) : kNaN, 6)
            .Cell(ImprovementPercent(t.azimuth_bias_rad, after), 3)
            .Cell(RadToDeg(record.crlb_rad[r]), 6)
            .Text(o.converged ? "converged" : "failed")
            .Integer(o.iterations)
            .Text(o.azimuth_models.empty() ? "" : o.azimuth_models[r])
            .AppendTo(&csv);
      }
    }
  }
  return csv;
}

std::string TimingsCsv(const std::vector<RunRecord>& records) {
  std::string csv =
      CsvHeader({"run", "estimator", "solve_ms", "iterations", "status"});
  CsvLine line;
  for (const RunRecord& record : records) {
    for (const EstimatorOutcome& o : record.outcomes) {
      line.Integer(record.run)
          .Text(o.estimator)
          .Fixed(o.solve_ms, 3)
          .Integer(o.iterations)
          .Text(o.converged ? "converged" : "failed")
          .AppendTo(&csv);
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
