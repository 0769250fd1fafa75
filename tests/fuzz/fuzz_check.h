// What every libFuzzer harness (tests/fuzz/) asserts of a reader besides
// "no crash, no sanitizer report, no exception": a refusal is one line that
// names the input, "name:line|offset|/pointer: reason" (README,
// "Reliability"). A violation aborts, which libFuzzer reports as a finding.
#ifndef RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_
#define RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "radarcal/core/limits.h"
#include "radarcal/io/import_log.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"

namespace radarcal {

// The fixed network the harnesses read against: R1..R4 on the corners of the
// paper's 2 km square, antennas 2 m up, ASTERIX SAC/SIC 25/1..25/4.
inline Network FuzzSquareNetwork() {
  Network network;
  const double corners[4][2] = {{-1000.0, -1000.0},
                                {1000.0, -1000.0},
                                {1000.0, 1000.0},
                                {-1000.0, 1000.0}};
  for (int i = 0; i < 4; ++i) {
    RadarSite radar;
    radar.id = "R" + std::to_string(i + 1);
    radar.position_enu_m = Eigen::Vector3d(corners[i][0], corners[i][1], 2.0);
    radar.asterix_sac = 25;
    radar.asterix_sic = i + 1;
    network.radars.push_back(radar);
  }
  return network;
}

// Aborts with `what` when `condition` is false.
inline void FuzzAssert(bool condition, const char* what,
                       const std::string& detail = "") {
  if (condition) return;
  std::fprintf(stderr, "fuzz check failed: %s: %s\n", what, detail.c_str());
  std::abort();
}

// A refused input leaves one non-empty message line starting "name:"; with
// `named` false (a step after the read, such as an import's Finish) the
// message need not start with the name.
inline void CheckOutcome(bool ok, const std::string& error,
                         const std::string& name, bool named = true) {
  if (ok) return;
  FuzzAssert(!error.empty(), "refused without a message");
  FuzzAssert(error.find('\n') == std::string::npos,
             "message of more than one line", error);
  if (named)
    FuzzAssert(error.rfind(name + ":", 0) == 0,
               "message does not start with the input's name", error);
}

// An import's detections are what measurements.csv accepts (core/limits.h),
// and the network.json and measurements.csv it would write read back, so that
// calibrate reads every log import writes.
inline void CheckImportedLog(const ImportedLog& log) {
  const int radars = static_cast<int>(log.network.radars.size());
  for (const ImportedDetection& d : log.detections) {
    FuzzAssert(std::abs(d.time_s) <= limits::kMaxAbsTimeS, "time out of range");
    FuzzAssert(d.range_m > 0.0 && d.range_m <= limits::kMaxRangeM,
               "range out of (0, 1,000 km]");
    FuzzAssert(std::abs(d.azimuth_rad) <= 2.0 * M_PI + 1e-12,
               "azimuth beyond +-360 degrees");
    FuzzAssert(std::isnan(d.elevation_rad) ||
                   std::abs(d.elevation_rad) <= 0.5 * M_PI + 1e-12,
               "elevation beyond +-90 degrees");
    FuzzAssert(d.radar >= 0 && d.radar < radars, "radar index out of range");
  }
  if (!log.detections.empty())
    FuzzAssert(log.detections.back().time_s - log.detections.front().time_s <=
                   limits::kMaxLogSpanS,
               "log spans more than 366 days");
  // What import would write reads back: network.json, measurements.csv.
  Network network;
  std::string error;
  FuzzAssert(ParseNetwork(NetworkToJson(log.network), "network.json", &network,
                          &error),
             "the written network.json does not read back", error);
  if (log.detections.empty()) return;
  std::vector<Measurement> rows;
  FuzzAssert(ParseMeasurements(ImportedMeasurementsToCsv(log),
                               "measurements.csv", network, &rows, &error,
                               /*min_radars=*/1),
             "the written measurements.csv does not read back", error);
  FuzzAssert(rows.size() == log.detections.size(), "rows lost on the way");
  for (const RadarSite& radar : log.network.radars)
    FuzzAssert(radar.position_enu_m.allFinite(), "non-finite radar position",
               radar.id);
}

}  // namespace radarcal

#endif  // RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_
