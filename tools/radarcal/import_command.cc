// radarcal import: a field log (SAPIENT BSI Flex 335 v2.0, or ASTERIX CAT048
// raw or in pcap) -> network.json, measurements.csv and import_report.json in
// --output_dir, which calibrate reads unchanged. Every input is read and
// validated before anything is written: bad input leaves nothing behind.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli.h"
#include "commands.h"
#include "common_flags.h"
#include "output_folder.h"
#include "radarcal/io/asterix048.h"
#include "radarcal/io/csv.h"
#include "radarcal/io/import_log.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/sapient.h"

DECLARE_string(format);
DEFINE_string(input, "",
              "import: the log file(s), comma-separated, read in order as one "
              "stream (SAPIENT: .sapient recordings; ASTERIX: raw data "
              "blocks or pcap)");
DEFINE_string(time_window, "",
              "import: keep detections with t0 <= time_s <= t1, 't0,t1' in "
              "seconds after the log's time origin (default: all)");
DEFINE_string(sapient_framing, "auto",
              "import: auto | prefix32le (4-byte little-endian length, the "
              "standard's TCP framing) | varint (protobuf delimited)");
DEFINE_double(max_node_motion_m, 5.0,
              "import: warn when a SAPIENT node's reported position moves "
              "more than this during the flight, metres");
DEFINE_int32(udp_port, 0,
             "import: pcap captures: read only UDP datagrams to this port "
             "(0: all)");

namespace radarcal::cli {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

bool ParseWindow(const std::string& text, ImportOptions* options,
                 std::string* why) {
  if (text.empty()) return true;
  const std::vector<std::string> parts = SplitList(text);
  double t0 = 0.0, t1 = 0.0;
  if (parts.size() != 2 || !ParseFiniteDouble(parts[0], &t0) ||
      !ParseFiniteDouble(parts[1], &t1) || t0 > t1) {
    *why =
        "import: --time_window must be 't0,t1' with t0 <= t1 (seconds), "
        "got '" +
        text + "'";
    return false;
  }
  options->time_window_start_s = t0;
  options->time_window_end_s = t1;
  return true;
}

}  // namespace

int RunImport() {
  if (const int code =
          RequireFlags("import", {"format", "input", "output_dir"});
      code != kExitOk) {
    return code;
  }
  if (FLAGS_format != "sapient" && FLAGS_format != "asterix048") {
    return BadInput("import: --format must be sapient or asterix048, got '" +
                    FLAGS_format + "'");
  }
  const std::vector<std::string> inputs = SplitList(FLAGS_input);
  if (inputs.empty()) return BadInput("import: --input lists no file");
  SapientFraming framing;
  if (!ParseSapientFraming(FLAGS_sapient_framing, &framing)) {
    return BadInput(
        "import: --sapient_framing must be auto, prefix32le or "
        "varint, got '" +
        FLAGS_sapient_framing + "'");
  }
  if (!(FLAGS_max_node_motion_m > 0.0))
    return BadInput("import: --max_node_motion_m must be > 0");
  if (FLAGS_udp_port < 0 || FLAGS_udp_port > 65535)
    return BadInput("import: --udp_port must lie in 0..65535");
  ImportOptions options;
  options.max_node_motion_m = FLAGS_max_node_motion_m;
  options.udp_port = FLAGS_udp_port;
  std::string error;
  if (!ParseWindow(FLAGS_time_window, &options, &error)) return BadInput(error);
  if (FLAGS_format == "asterix048" && FLAGS_network.empty()) {
    return BadInput(
        "import: --format=asterix048 needs --network (CAT048 "
        "carries no radar positions; map SAC/SIC with "
        "asterix_sac_sic)");
  }
  if (!FLAGS_network.empty()) {
    Network network;
    if (!ReadNetwork(FLAGS_network, &network, &error)) return BadInput(error);
    options.network = std::move(network);
  }
  ImportedLog log;
  const bool ok = FLAGS_format == "sapient"
                      ? ImportSapient(inputs, framing, options, &log, &error)
                      : ImportAsterix048(inputs, options, &log, &error);
  if (!ok) {
    // A failure of the whole import (nothing kept) names the first input.
    if (error.find(':') == std::string::npos ||
        error.rfind("no detections", 0) == 0)
      error = inputs.front() + ":0: " + error;
    return BadInput(error);
  }
  OutputFolder out(FLAGS_output_dir);
  if (!out.Write("network.json", NetworkToJson(log.network), &error) ||
      !out.Write("measurements.csv", ImportedMeasurementsToCsv(log), &error) ||
      !out.Write("import_report.json", ImportReportToJson(log), &error)) {
    return BadInput(error);
  }
  out.Commit();
  std::printf(
      "imported %zu detections of %zu radars from %lld %s (%lld "
      "detections skipped) -> %s\n",
      log.detections.size(), log.network.radars.size(),
      static_cast<long long>(log.messages),
      FLAGS_format == "sapient" ? "messages" : "records",
      static_cast<long long>(log.skipped()), FLAGS_output_dir.c_str());
  for (const std::string& warning : log.warnings)
    std::fprintf(stderr, "radarcal: warning: %s\n", warning.c_str());
  return kExitOk;
}

}  // namespace radarcal::cli
