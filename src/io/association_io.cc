// association.json and the printed association summary.
#include "radarcal/io/association_io.h"

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>

#include "radarcal/core/angles.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/json.h"
#include "radarcal/io/schema.h"

namespace radarcal {
namespace {

using OrderedJson = nlohmann::ordered_json;

OrderedJson TrackToJson(const TrackAssessment& t) {
  OrderedJson j;
  j["track_id"] = t.track_id;
  j["first_time_s"] = t.first_s;
  j["last_time_s"] = t.last_s;
  j["detections"] = t.detections;
  if (!t.chosen) j["reason"] = t.reason;
  j["group"] = t.component;
  j["speed_mps"] = JsonNumberOrNull(t.speed_mps);
  j["coverage"] = JsonNumberOrNull(t.coverage);
  j["inlier_share"] = JsonNumberOrNull(t.inlier_share);
  j["median_abs_range_z"] = JsonNumberOrNull(t.median_abs_range_z);
  j["mean_azimuth_residual_deg"] =
      JsonNumberOrNull(RadToDeg(t.mean_azimuth_residual_rad));
  j["azimuth_offset_z"] = JsonNumberOrNull(t.azimuth_offset_z);
  return j;
}

}  // namespace

const char* AssociationStatusName(AssociationStatus status) {
  switch (status) {
    case AssociationStatus::kOk:
      return "ok";
    case AssociationStatus::kAmbiguous:
      return "ambiguous";
    case AssociationStatus::kFailed:
      return "failed";
  }
  return "failed";
}

std::string AssociationToJson(const Network& network,
                              const Association& association) {
  OrderedJson json;
  json["schema_version"] = kSchemaVersion;
  json["status"] = AssociationStatusName(association.status);
  json["message"] = association.message;
  json["groups_detections"] = association.component_detections;
  json["radars"] = OrderedJson::array();
  for (size_t r = 0; r < network.radars.size(); ++r) {
    OrderedJson j;
    j["radar_id"] = network.radars[r].id;
    const double bias = r < association.vote_bias_rad.size()
                            ? association.vote_bias_rad[r]
                            : kNaN;
    j["vote_bias_deg"] = JsonNumberOrNull(RadToDeg(bias));
    j["detections"] = r < association.total.size() ? association.total[r] : 0;
    j["kept"] = r < association.kept.size() ? association.kept[r] : 0;
    j["chosen"] = OrderedJson::array();
    j["rejected"] = OrderedJson::array();
    for (const TrackAssessment& t : association.tracks) {
      if (t.radar != static_cast<int>(r)) continue;
      j[t.chosen ? "chosen" : "rejected"].push_back(TrackToJson(t));
    }
    json["radars"].push_back(j);
  }
  json["warnings"] = association.warnings;
  return json.dump(2) + "\n";
}

std::string AssociationSummary(const Network& network,
                               const Association& association) {
  std::string text = "friend association: " +
                     std::string(AssociationStatusName(association.status)) +
                     "\n";
  for (size_t r = 0; r < network.radars.size(); ++r) {
    int chosen = 0;
    std::map<std::string, int> rejected;
    for (const TrackAssessment& t : association.tracks) {
      if (t.radar != static_cast<int>(r)) continue;
      if (t.chosen) {
        ++chosen;
      } else {
        ++rejected[t.reason];
      }
    }
    const int kept = r < association.kept.size() ? association.kept[r] : 0;
    const int total = r < association.total.size() ? association.total[r] : 0;
    std::string id = network.radars[r].id;
    if (id.size() < 8) id.resize(8, ' ');
    text += "  " + id + " kept " + std::to_string(kept) + " of " +
            std::to_string(total) + " detections (" +
            FixedText(total > 0 ? 100.0 * kept / total : 0.0, 1) + "%), " +
            std::to_string(chosen) + " tracks chosen";
    for (const auto& [reason, count] : rejected)
      text += ", " + std::to_string(count) + " rejected: " + reason;
    text += "\n";
  }
  return text;
}

}  // namespace radarcal
