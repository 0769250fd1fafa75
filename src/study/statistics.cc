// Study statistics and their JSON, Markdown and histogram renderings.
#include "radarcal/study/statistics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/format.h"
#include "radarcal/io/json.h"
#include "radarcal/io/schema.h"

namespace radarcal {
namespace {

constexpr double kPaperThresholdDeg = 6.0;

// Accumulates one radar's (or the pool's) statistics.
struct Accumulator {
  std::vector<double> errors_deg;  // after calibration, one per converged run
  int failed = 0, above_before = 0, above_after = 0, worse = 0, crlb_count = 0,
      nees_count = 0;
  double crlb2 = 0.0, nees = 0.0;
  // Sums over the converged runs: correction, detections, used, outliers.
  double correction_sum = 0.0;
  long long detections = 0, used = 0, outliers = 0;

  void AddCounts(double correction_deg, int detections_, int used_,
                 int outliers_) {
    correction_sum += correction_deg;
    detections += detections_;
    used += used_;
    outliers += outliers_;
  }

  void Add(double before_deg, double after_deg, double sigma_deg,
           double crlb_deg) {
    errors_deg.push_back(after_deg);
    above_before += std::abs(before_deg) > kPaperThresholdDeg;
    above_after += std::abs(after_deg) > kPaperThresholdDeg;
    worse += std::abs(after_deg) > std::abs(before_deg);
    if (std::isfinite(crlb_deg)) {
      crlb2 += crlb_deg * crlb_deg;
      ++crlb_count;
    }
    if (sigma_deg > 0.0) {
      nees += (after_deg / sigma_deg) * (after_deg / sigma_deg);
      ++nees_count;
    }
  }

  RadarSummary Finish(const std::string& id) const {
    RadarSummary s;
    s.id = id;
    s.failed = failed;
    s.runs = static_cast<int>(errors_deg.size());
    s.outliers_total = outliers;
    if (s.runs == 0) return s;
    s.azimuth_correction_mean_deg = correction_sum / s.runs;
    s.detections_mean = static_cast<double>(detections) / s.runs;
    s.detections_used_mean = static_cast<double>(used) / s.runs;
    s.outliers_mean = static_cast<double>(outliers) / s.runs;
    double sum = 0.0, sum2 = 0.0;
    s.min_abs_deg = std::abs(errors_deg[0]);
    for (double v : errors_deg) {
      sum += v;
      sum2 += v * v;
      s.min_abs_deg = std::min(s.min_abs_deg, std::abs(v));
      s.max_abs_deg = std::max(s.max_abs_deg, std::abs(v));
    }
    const double n = s.runs;
    s.mean_deg = sum / n;
    s.rms_deg = std::sqrt(sum2 / n);
    s.std_deg = n > 1
                    ? std::sqrt(std::max(
                          0.0, (sum2 - n * s.mean_deg * s.mean_deg) / (n - 1)))
                    : 0.0;
    s.share_above_6_before = above_before / n;
    s.share_above_6_after = above_after / n;
    s.share_worse = worse / n;
    if (crlb_count == s.runs) {
      s.rms_crlb_deg = std::sqrt(crlb2 / crlb_count);
      s.efficiency = s.rms_deg / s.rms_crlb_deg;
    }
    if (nees_count > 0) s.nees = nees / nees_count;
    return s;
  }
};

nlohmann::ordered_json RadarToJson(const RadarSummary& s) {
  return {{"radar_id", s.id},
          {"runs", s.runs},
          {"failed", s.failed},
          {"azimuth_correction_mean_deg",
           JsonNumberOrNull(s.azimuth_correction_mean_deg)},
          {"detections_mean", JsonNumberOrNull(s.detections_mean)},
          {"detections_used_mean", JsonNumberOrNull(s.detections_used_mean)},
          {"outliers_mean", JsonNumberOrNull(s.outliers_mean)},
          {"outliers_total", s.outliers_total},
          {"mean_deg", JsonNumberOrNull(s.mean_deg)},
          {"std_deg", JsonNumberOrNull(s.std_deg)},
          {"rms_deg", JsonNumberOrNull(s.rms_deg)},
          {"best_abs_deg", JsonNumberOrNull(s.min_abs_deg)},
          {"worst_abs_deg", JsonNumberOrNull(s.max_abs_deg)},
          {"share_above_6deg_before", JsonNumberOrNull(s.share_above_6_before)},
          {"share_above_6deg_after", JsonNumberOrNull(s.share_above_6_after)},
          {"share_worse", JsonNumberOrNull(s.share_worse)},
          {"rms_crlb_deg", JsonNumberOrNull(s.rms_crlb_deg)},
          {"efficiency", JsonNumberOrNull(s.efficiency)},
          {"nees", JsonNumberOrNull(s.nees)}};
}

// `format` is "%.Nf": N decimals, whatever the process locale.
std::string Format(const char* format, double v) {
  if (!std::isfinite(v)) return "–";
  return FixedText(v, std::atoi(format + 2));
}

// A row of the markdown table: label, then one cell per radar and the pool.
std::string Row(const std::string& label, const EstimatorSummary& e,
                const char* format, double RadarSummary::*field,
                double scale = 1.0) {
  std::string row = "| " + label + " |";
  for (const RadarSummary& r : e.radars)
    row += " " + Format(format, r.*field * scale) + " |";
  row += " " + Format(format, e.all.*field * scale) + " |\n";
  return row;
}

// Paper values for a field, one per radar, as a row; empty when absent.
std::string PaperRow(const std::string& label, const nlohmann::json& paper,
                     const char* key, size_t radars) {
  if (!paper.is_object() || !paper.contains(key)) return "";
  const nlohmann::json& values = paper.at(key);
  std::string row = "| " + label + " |";
  for (size_t r = 0; r < radars; ++r) {
    row += " " +
           (r < values.size() && values[r].is_number()
                ? Format("%.2f", values[r].get<double>())
                : std::string("–")) +
           " |";
  }
  return row + " |\n";
}

// Equal bins over [low, low + bins * width) and the two outside: values below
// low (underflow) and at or above the top (overflow); NaN is not counted.
struct Histogram {
  double low, width;
  int bins;
  std::vector<int> counts;
  int underflow = 0, overflow = 0;
  Histogram(double low_, double width_, int bins_)
      : low(low_), width(width_), bins(bins_), counts(bins_, 0) {}
  void Add(double v) {
    if (std::isnan(v)) return;
    const double k = std::floor((v - low) / width);
    if (k < 0.0) {
      ++underflow;
    } else if (k >= bins) {
      ++overflow;
    } else {
      ++counts[static_cast<int>(k)];
    }
  }
  // Every bin, empty ones included, between the underflow and overflow rows
  // (bin_low -inf and bin_high inf).
  void AppendRows(const std::string& estimator, const std::string& radar_id,
                  const std::string& quantity, std::string* csv) const {
    CsvLine line;
    const auto row = [&](const std::string& from, const std::string& to,
                         int count) {
      line.Text(estimator)
          .Text(radar_id)
          .Text(quantity)
          .Text(from)
          .Text(to)
          .Integer(count)
          .AppendTo(csv);
    };
    row("-inf", FormatFixed(low, 2), underflow);
    for (int k = 0; k < bins; ++k) {
      row(FormatFixed(low + k * width, 2),
          FormatFixed(low + (k + 1) * width, 2), counts[k]);
    }
    row(FormatFixed(low + bins * width, 2), "inf", overflow);
  }
};

}  // namespace

StudySummary Summarize(const std::string& problem,
                       const std::vector<RunRecord>& records) {
  StudySummary summary;
  summary.problem = problem;
  summary.runs = static_cast<long>(records.size());
  if (records.empty()) return summary;
  const size_t num_radars = records.front().truth.size();
  for (size_t e = 0; e < records.front().outcomes.size(); ++e) {
    EstimatorSummary es;
    es.estimator = records.front().outcomes[e].estimator;
    std::vector<Accumulator> per_radar(num_radars);
    Accumulator pooled;
    for (const RunRecord& record : records) {
      const EstimatorOutcome& o = record.outcomes[e];
      ++es.runs;
      if (!o.converged) {
        ++es.failed_runs;
        for (Accumulator& a : per_radar) ++a.failed;
        ++pooled.failed;
        continue;
      }
      for (size_t r = 0; r < num_radars; ++r) {
        const double before = RadToDeg(record.truth[r].azimuth_bias_rad);
        const double after = o.error_deg[r];
        const double sigma = o.azimuth_correction_sigma_deg[r];
        const double crlb = record.crlb_deg[r];
        per_radar[r].Add(before, after, sigma, crlb);
        pooled.Add(before, after, sigma, crlb);
        for (Accumulator* a : {&per_radar[r], &pooled}) {
          a->AddCounts(o.azimuth_correction_deg[r], o.detections[r],
                       o.detections_used[r], o.outliers[r]);
        }
      }
    }
    for (size_t r = 0; r < num_radars; ++r) {
      es.radars.push_back(per_radar[r].Finish(records.front().truth[r].id));
    }
    es.all = pooled.Finish("all");
    summary.estimators.push_back(es);
  }
  return summary;
}

std::string SummaryToJson(const StudySummary& summary,
                          const nlohmann::json& paper) {
  nlohmann::ordered_json j;
  j["schema_version"] = kSchemaVersion;
  j["problem"] = summary.problem;
  j["runs"] = summary.runs;
  j["error_deg"] =
      "estimated - true correction (wrapped): the constant azimuth error left "
      "once the correction is applied; mean_deg .. worst_abs_deg, rms_deg, "
      "efficiency and nees are its statistics over the converged runs";
  j["estimators"] = nlohmann::ordered_json::array();
  for (const EstimatorSummary& e : summary.estimators) {
    nlohmann::ordered_json ej;
    ej["estimator"] = e.estimator;
    ej["runs"] = e.runs;
    ej["failed_runs"] = e.failed_runs;
    ej["radars"] = nlohmann::ordered_json::array();
    for (const RadarSummary& r : e.radars)
      ej["radars"].push_back(RadarToJson(r));
    ej["all_radars"] = RadarToJson(e.all);
    j["estimators"].push_back(ej);
  }
  j["paper"] = paper.is_null() ? nlohmann::ordered_json(nullptr)
                               : nlohmann::ordered_json::parse(paper.dump());
  return j.dump(2) + "\n";
}

std::string SummaryToMarkdown(const StudySummary& summary,
                              const nlohmann::json& paper) {
  std::string md =
      "# Study summary: " + summary.problem + ", " +
      std::to_string(summary.runs) + " runs\n\n" +
      "Constant azimuth error after calibration (error_deg: estimated − true "
      "correction), "
      "degrees, in the layout of the paper's Tables 1–2. *best*/*worst*: "
      "smallest/largest |error|. Efficiency: RMS error / RMS Cramér–Rao "
      "bound; NEES: mean (error / reported sigma)².\n";
  for (const EstimatorSummary& e : summary.estimators) {
    md += "\n## " + e.estimator + " (" +
          std::to_string(e.runs - e.failed_runs) + " converged, " +
          std::to_string(e.failed_runs) + " failed)\n\n| measure |";
    for (const RadarSummary& r : e.radars) md += " " + r.id + " |";
    md += " all |\n|---|";
    for (size_t i = 0; i <= e.radars.size(); ++i) md += "---|";
    md += "\n";
    md += Row("mean", e, "%.4f", &RadarSummary::mean_deg);
    md += Row("standard deviation", e, "%.4f", &RadarSummary::std_deg);
    md += Row("best", e, "%.4f", &RadarSummary::min_abs_deg);
    md += Row("worst", e, "%.4f", &RadarSummary::max_abs_deg);
    md += Row("RMS", e, "%.4f", &RadarSummary::rms_deg);
    md += Row("RMS CRLB", e, "%.4f", &RadarSummary::rms_crlb_deg);
    md += Row("efficiency", e, "%.3f", &RadarSummary::efficiency);
    md += Row("NEES", e, "%.3f", &RadarSummary::nees);
    md += Row("above 6° before (%)", e, "%.1f",
              &RadarSummary::share_above_6_before, 100.0);
    md += Row("above 6° after (%)", e, "%.1f",
              &RadarSummary::share_above_6_after, 100.0);
    md += Row("got worse (%)", e, "%.2f", &RadarSummary::share_worse, 100.0);
  }
  if (paper.is_object()) {
    const size_t n =
        summary.estimators.empty() ? 0 : summary.estimators[0].radars.size();
    md += "\n## The paper (" + paper.value("source", std::string()) +
          ")\n\n| measure |";
    for (size_t r = 0; r < n; ++r) md += " R" + std::to_string(r + 1) + " |";
    md += " |\n|---|";
    for (size_t i = 0; i <= n; ++i) md += "---|";
    md += "\n";
    md += PaperRow("mean", paper, "mean_deg", n);
    md += PaperRow("standard deviation", paper, "std_deg", n);
    md += PaperRow("best", paper, "best_deg", n);
    md += PaperRow("worst", paper, "worst_deg", n);
    if (paper.contains("quoted")) {
      md += "\nQuoted in the text:\n\n";
      for (const nlohmann::json& q : paper.at("quoted")) {
        md += "- " + q.value("what", std::string()) + ": " +
              Format("%.1f", 100.0 * q.value("share", 0.0)) + "% (p. " +
              std::to_string(q.value("page", 0)) + ")\n";
      }
    }
    if (paper.contains("note"))
      md += "\n" + paper.at("note").get<std::string>() + "\n";
  }
  return md;
}

std::string HistogramsCsv(const std::vector<RunRecord>& records) {
  std::string csv = CsvHeader(
      {"estimator", "radar_id", "quantity", "bin_low", "bin_high", "count"});
  if (records.empty()) return csv;
  const size_t num_radars = records.front().truth.size();
  for (size_t e = 0; e < records.front().outcomes.size(); ++e) {
    const std::string& estimator = records.front().outcomes[e].estimator;
    for (size_t r = 0; r < num_radars; ++r) {
      // quantity -> histogram, in a fixed order
      std::vector<std::pair<std::string, Histogram>> h = {
          {"true_bias_deg", Histogram(-180.0, 1.0, 360)},
          {"error_deg", Histogram(-180.0, 1.0, 360)},
          {"error_fine_deg", Histogram(-1.0, 0.01, 200)},
          {"improvement_pct", Histogram(-210.0, 10.0, 32)},
          {"before_abs_deg_worse_gt0", Histogram(0.0, 0.5, 360)},
          {"before_abs_deg_worse_gt50", Histogram(0.0, 0.5, 360)},
          {"before_abs_deg_worse_gt100", Histogram(0.0, 0.5, 360)},
          {"before_abs_deg_better_gt0", Histogram(0.0, 0.5, 360)},
          {"before_abs_deg_better_gt50", Histogram(0.0, 0.5, 360)},
          {"before_abs_deg_better_gt80", Histogram(0.0, 0.5, 360)}};
      for (const RunRecord& record : records) {
        const EstimatorOutcome& o = record.outcomes[e];
        if (!o.converged) continue;
        const double before = RadToDeg(record.truth[r].azimuth_bias_rad);
        const double after = o.error_deg[r];
        const double improvement = ImprovementPercent(before, after);
        h[0].second.Add(before);
        h[1].second.Add(after);
        h[2].second.Add(after);
        h[3].second.Add(improvement);
        const double thresholds[6] = {0.0, -50.0, -100.0, 0.0, 50.0, 80.0};
        for (int k = 0; k < 6; ++k) {
          const bool in =
              k < 3 ? improvement < thresholds[k] : improvement > thresholds[k];
          if (in) h[4 + k].second.Add(std::abs(before));
        }
      }
      for (const auto& [quantity, histogram] : h) {
        histogram.AppendRows(estimator, records.front().truth[r].id, quantity,
                             &csv);
      }
    }
  }
  return csv;
}

}  // namespace radarcal
