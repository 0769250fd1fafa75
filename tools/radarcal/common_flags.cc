// Shared flags (gflags) and their translation into estimator options.
#include "common_flags.h"

#include <glog/logging.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>

#include "radarcal/estimators/option_table.h"
#include "radarcal/io/calibration_io.h"
#include "radarcal/io/data_dir.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/format.h"
#include "radarcal/io/measurements_io.h"
#include "radarcal/io/network_io.h"
#include "radarcal/io/tables_io.h"

DEFINE_string(problem, "",
              "problem file (problems/*.json); default: the bundled "
              "problems/paper_4radar.json");
DEFINE_string(data_dir, "",
              "folder of the bundled problems/ and data/; default: "
              "$RADARCAL_DATA_DIR, else share/radarcal of the binary's "
              "install prefix");
DEFINE_uint64(seed, 1,
              "random seed of the simulated flight (same seed, same bytes)");
DEFINE_string(output_dir, "", "folder for the outputs (created if missing)");
DEFINE_string(network, "",
              "network.json: radar ids, positions (ENU m or WGS-84), "
              "optional sigmas; for import also each radar's sapient_node_id "
              "or asterix_sac_sic and the ENU origin");
DEFINE_string(measurements, "",
              "measurements.csv: time_s,radar_id,range_m,azimuth_deg"
              "[,elevation_deg][,track_id]");
DEFINE_string(estimator, "batch", "batch | epoch_average | both");
DEFINE_string(track_id, "",
              "keep only the rows of this track_id (default: all rows)");
DEFINE_string(approximation_radar, "",
              "epoch_average: id of the radar whose reading "
              "starts Gauss-Newton (Eq. 14); default: the first radar");

namespace radarcal::cli {
namespace {

// Storage of the flags made from the option tables: gflags keeps pointers into
// it for the life of the process, so it is never freed, and it stays reachable
// from this static deque (LeakSanitizer sees no leak; a deque never moves its
// elements).
template <typename T>
T* Storage(const T& value) {
  static std::deque<T>& kept = *new std::deque<T>();
  kept.push_back(value);
  return &kept.back();
}

// Registers one gflags flag per field of `table`, its default the struct's
// default. A name two tables share (none today) is registered once.
template <typename Options>
std::vector<std::string> RegisterTable(const OptionTable<Options>& table) {
  const Options defaults;
  std::vector<std::string> names;
  for (const OptionField<Options>& field : table) {
    names.push_back(field.name);
    gflags::CommandLineFlagInfo info;
    if (gflags::GetCommandLineFlagInfo(field.name.c_str(), &info)) continue;
    const std::string text = field.get(defaults);
    const char* name = Storage(field.name)->c_str();
    const char* help = Storage(field.help)->c_str();
    switch (field.type) {
      case OptionType::kDouble:
        gflags::FlagRegisterer(name, help, __FILE__, Storage(std::stod(text)),
                               Storage(std::stod(text)));
        break;
      case OptionType::kInt:
        gflags::FlagRegisterer(name, help, __FILE__, Storage(std::stoi(text)),
                               Storage(std::stoi(text)));
        break;
      case OptionType::kBool:
        gflags::FlagRegisterer(name, help, __FILE__, Storage(text == "true"),
                               Storage(text == "true"));
        break;
      case OptionType::kString:
      case OptionType::kOptionalDouble:
        gflags::FlagRegisterer(name, help, __FILE__, Storage(text),
                               Storage(text));
        break;
    }
  }
  return names;
}

// Sets the fields of `table` whose flag was given, in table order (a flag
// left at its default leaves the struct's default, which is the same value):
// --model comes first, so a per-component flag given with it overrides it.
template <typename Options>
bool FromFlags(const OptionTable<Options>& table, Options* options,
               std::string* why) {
  for (const OptionField<Options>& field : table) {
    gflags::CommandLineFlagInfo info;
    CHECK(gflags::GetCommandLineFlagInfo(field.name.c_str(), &info));
    if (info.is_default) continue;
    const std::string& text = info.current_value;
    if (!field.set(text, options, why)) {
      *why = "--" + field.name + ": " + *why;
      return false;
    }
  }
  return true;
}

}  // namespace

const std::vector<std::string> kBatchFlags = RegisterTable(BatchOptionTable());
const std::vector<std::string> kBaselineFlags = [] {
  std::vector<std::string> names = RegisterTable(EpochAverageOptionTable());
  names.push_back("approximation_radar");
  return names;
}();

bool BatchOptionsFromFlags(BatchOptions* options, std::string* why) {
  *options = BatchOptions();
  if (!FromFlags(BatchOptionTable(), options, why)) return false;
  if (!options->Check(why)) {
    *why = "batch options: " + *why;
    return false;
  }
  return true;
}

bool EpochAverageOptionsFromFlags(const Network& network, double known_height_m,
                                  EpochAverageOptions* options,
                                  std::string* why) {
  *options = EpochAverageOptions();
  if (!FromFlags(EpochAverageOptionTable(), options, why)) return false;
  // The baseline's known height: --target_height_m (a batch setting) if
  // given, else the height a simulated problem knows.
  BatchOptions batch;
  if (!FromFlags(BatchOptionTable(), &batch, why)) return false;
  options->target_height_m =
      batch.model.target_height_m.value_or(known_height_m);
  options->approximation_radar = 0;
  if (!FLAGS_approximation_radar.empty()) {
    options->approximation_radar = network.FindRadar(FLAGS_approximation_radar);
    if (options->approximation_radar < 0) {
      *why = "--approximation_radar: no radar '" +
             Printable(FLAGS_approximation_radar) + "' in the network";
      return false;
    }
  }
  if (!options->Check(why)) {
    *why = "epoch_average options: " + *why;
    return false;
  }
  return true;
}

bool BundledDataPath(const std::string& relative, std::string* path,
                     std::string* why) {
  std::string dir;
  if (!FindDataDir(FLAGS_data_dir, RunningExecutablePath(), kDataBesideCli,
                   &dir, why)) {
    return false;
  }
  *path = dir + "/" + relative;
  return true;
}

bool ProblemPathFromFlags(std::string* path, std::string* why) {
  if (!FLAGS_problem.empty()) {
    *path = FLAGS_problem;
    return true;
  }
  return BundledDataPath("problems/paper_4radar.json", path, why);
}

namespace {

// tracks_truth.csv of a scene: per (radar, track id) the object it follows.
std::string TracksTruthCsv(const SimulatedFlight& flight) {
  struct Track {
    int object = 0;
    double first_s = 0.0, last_s = 0.0;
    int detections = 0;
  };
  std::map<std::pair<int, std::string>, Track> tracks;
  const std::vector<Measurement>& rows = flight.log.measurements;
  for (size_t i = 0; i < rows.size(); ++i) {
    auto [it, added] =
        tracks.try_emplace({rows[i].radar, rows[i].track_id}, Track());
    Track& t = it->second;
    if (added) t.first_s = rows[i].time_s;
    t.object = flight.object[i];
    t.last_s = rows[i].time_s;
    ++t.detections;
  }
  std::string csv = CsvHeader({"radar_id", "track_id", "object", "label",
                               "first_time_s", "last_time_s", "detections"});
  CsvLine line;
  for (const auto& [key, t] : tracks) {
    line.Text(flight.log.network.radars[key.first].id)
        .Text(key.second)
        .Text(std::to_string(t.object))
        .Text(flight.object_labels[t.object])
        .Fixed(t.first_s, 6)
        .Fixed(t.last_s, 6)
        .Text(std::to_string(t.detections));
    line.AppendTo(&csv);
  }
  return csv;
}

}  // namespace

bool WriteTruthFiles(const SimulatedFlight& flight, double trajectory_step_s,
                     OutputFolder* out, std::string* error) {
  if (!flight.object.empty() &&
      !out->Write("tracks_truth.csv", TracksTruthCsv(flight), error)) {
    return false;
  }
  return out->Write("truth.json", TruthToJson(flight.truth), error) &&
         out->Write(
             "trajectory_truth.csv",
             TrajectoryToCsv(SampleTruePath(flight.path, trajectory_step_s)),
             error);
}

bool WriteSimulatedFlight(const SimulatedFlight& flight,
                          double trajectory_step_s, OutputFolder* out,
                          std::string* error) {
  return out->Write("network.json", NetworkToJson(flight.log.network), error) &&
         out->Write("measurements.csv", MeasurementsToCsv(flight.log), error) &&
         WriteTruthFiles(flight, trajectory_step_s, out, error);
}

bool FilterTrack(const std::string& track_id, FlightLog* log,
                 std::string* why) {
  if (track_id.empty()) return true;
  std::vector<Measurement>& rows = log->measurements;
  rows.erase(std::remove_if(
                 rows.begin(), rows.end(),
                 [&](const Measurement& m) { return m.track_id != track_id; }),
             rows.end());
  if (rows.empty()) {
    *why =
        "--track_id=" + track_id + ": no measurement rows carry this track_id";
    return false;
  }
  if (log->RadarsSeen() < 2) {
    *why = "--track_id=" + track_id +
           ": only one radar reports this track; "
           "calibration needs at least 2";
    return false;
  }
  return true;
}

}  // namespace radarcal::cli
