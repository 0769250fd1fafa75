// network.json reading (strict: unknown keys, mixed or partial coordinates,
// duplicate ids and out-of-range values are errors) and writing.
#include "radarcal/io/network_io.h"

#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "radarcal/core/angles.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/core/limits.h"
#include "radarcal/core/number_text.h"
#include "radarcal/io/file_util.h"
#include "radarcal/io/json.h"

namespace radarcal {
namespace {

// "SAC/SIC", two decimal codes 0..255.
bool ParseSacSic(const std::string& text, int* sac, int* sic) {
  const size_t slash = text.find('/');
  if (slash == std::string::npos) return false;
  auto code = [](const std::string& part, int* value) {
    if (part.empty() || part.size() > 3 ||
        part.find_first_not_of("0123456789") != std::string::npos)
      return false;
    *value = std::stoi(part);
    return *value <= 255;
  };
  return code(text.substr(0, slash), sac) && code(text.substr(slash + 1), sic);
}

// Fails unless the sigma is absent or in (0, max].
void SigmaIfPresent(JsonFields* f, const char* key, double max, double* value) {
  f->OptionalNumber(key, value);
  if (!f->ok() || std::isnan(*value)) return;
  if (*value <= 0.0) return f->Fail(key, "must be > 0");
  f->OptionalNumberIn(key, 0.0, max, value);
}

bool ReadOrigin(const std::string& path, const nlohmann::json& json,
                GeodeticPoint* origin, std::string* error) {
  JsonFields f(path, "/origin", json);
  f.OnlyKeys({"lat_deg", "lon_deg", "height_m"});
  ReadGeodeticFields(&f, origin);
  if (!f.ok()) *error = f.error();
  return f.ok();
}

// ENU or geodetic (converted with the network's origin), never both.
void ReadRadarPosition(JsonFields* f, const std::optional<LocalFrame>& frame,
                       RadarSite* radar, GeodeticPoint* point) {
  const int enu_keys = f->Has("east_m") + f->Has("north_m") + f->Has("up_m");
  const int geo_keys =
      f->Has("lat_deg") + f->Has("lon_deg") + f->Has("height_m");
  if (f->ok()) {
    if (enu_keys > 0 && geo_keys > 0) {
      f->Fail(nullptr, "radar '" + radar->id +
                           "' has both ENU (east_m/north_m/up_m) and geodetic "
                           "(lat_deg/lon_deg/height_m) fields; give one");
    } else if (enu_keys == 0 && geo_keys == 0) {
      f->Fail(nullptr,
              "radar '" + radar->id +
                  "' has no position: give east_m, north_m, up_m or lat_deg, "
                  "lon_deg, height_m");
    }
  }
  if (enu_keys > 0) {
    f->NumberIn("east_m", -limits::kMaxHorizontalM, limits::kMaxHorizontalM,
                &radar->position_enu_m.x());
    f->NumberIn("north_m", -limits::kMaxHorizontalM, limits::kMaxHorizontalM,
                &radar->position_enu_m.y());
    f->NumberIn("up_m", -limits::kMaxAbsHeightM, limits::kMaxAbsHeightM,
                &radar->position_enu_m.z());
    return;
  }
  ReadGeodeticFields(f, point);
  if (f->ok() && !frame) {
    f->Fail(nullptr,
            "radar '" + radar->id +
                "' is geodetic but the network has no \"origin\" to convert "
                "it to ENU");
  }
  if (f->ok()) radar->position_enu_m = frame->ToEnu(*point);
  if (f->ok() && radar->position_enu_m.head<2>().lpNorm<Eigen::Infinity>() >
                     limits::kMaxHorizontalM) {
    f->Fail(nullptr, "radar '" + radar->id + "' is more than " +
                         std::to_string(
                             static_cast<int>(limits::kMaxHorizontalM / 1000)) +
                         " km from the network origin");
  }
}

// The optional ground height: ground_up_m (ENU up) for a radar given in ENU,
// ground_height_m (ellipsoidal, like height_m) for a geodetic one; at or below
// the antenna.
void ReadRadarGround(JsonFields* f, const std::optional<LocalFrame>& frame,
                     const GeodeticPoint& point, RadarSite* radar) {
  const bool geodetic = f->Has("lat_deg");
  const char* key = geodetic ? "ground_height_m" : "ground_up_m";
  const char* other = geodetic ? "ground_up_m" : "ground_height_m";
  if (f->ok() && f->Has(other)) {
    return f->Fail(other, std::string("goes with a radar given in ") +
                              (geodetic ? "ENU (up_m); this one is geodetic, "
                                          "give ground_height_m"
                                        : "geodetic coordinates (height_m); "
                                          "this one is in ENU, give "
                                          "ground_up_m"));
  }
  double ground = kNaN;
  f->OptionalNumberIn(key, -limits::kMaxAbsHeightM, limits::kMaxAbsHeightM,
                      &ground);
  if (!f->ok() || std::isnan(ground)) return;
  const double antenna = geodetic ? point.height_m : radar->position_enu_m.z();
  if (ground > antenna) {
    ClassicOStringStream why;
    why << "the ground (" << ground << " m) must not be above the antenna ("
        << (geodetic ? "height_m " : "up_m ") << antenna << " m)";
    return f->Fail(key, why.str());
  }
  radar->ground_up_m =
      geodetic ? frame->ToEnu({point.lat_deg, point.lon_deg, ground}).z()
               : ground;
}

// north_datum, sapient_node_id and asterix_sac_sic, each optional.
void ReadRadarDatumAndCodes(JsonFields* f, RadarSite* radar) {
  f->OptionalString("north_datum", &radar->north_datum);
  if (f->ok() && f->Has("north_datum") &&
      !IsKnownNorthDatum(radar->north_datum)) {
    f->Fail("north_datum",
            "must be \"true\", \"magnetic\", \"grid\" or \"platform\", got \"" +
                radar->north_datum + "\"");
  }
  f->OptionalString("sapient_node_id", &radar->sapient_node_id);
  if (f->ok() && f->Has("sapient_node_id") && radar->sapient_node_id.empty())
    f->Fail("sapient_node_id", "must not be empty");
  std::string sac_sic;
  f->OptionalString("asterix_sac_sic", &sac_sic);
  if (f->ok() && f->Has("asterix_sac_sic") &&
      !ParseSacSic(sac_sic, &radar->asterix_sac, &radar->asterix_sic)) {
    f->Fail("asterix_sac_sic",
            "must be \"SAC/SIC\" with each code in 0..255 (e.g. \"25/10\"), "
            "got \"" +
                Printable(sac_sic) + "\"");
  }
}

bool ReadRadar(const std::string& path, const std::string& pointer,
               const nlohmann::json& json,
               const std::optional<LocalFrame>& frame, RadarSite* radar,
               std::string* error) {
  JsonFields f(path, pointer, json);
  f.OnlyKeys({"id", "radar_id", "east_m", "north_m", "up_m", "lat_deg",
              "lon_deg", "height_m", "range_sigma_m", "azimuth_sigma_deg",
              "elevation_sigma_deg", "north_datum", "sapient_node_id",
              "asterix_sac_sic", "ground_up_m", "ground_height_m", "comment"});
  // "id", or "radar_id" as every output file names it; not both.
  if (f.ok() && f.Has("id") && f.Has("radar_id"))
    f.Fail("radar_id",
           "give the radar's id as \"id\" or \"radar_id\", not both");
  f.Id(f.Has("radar_id") ? "radar_id" : "id", &radar->id);
  GeodeticPoint point;
  ReadRadarPosition(&f, frame, radar, &point);
  ReadRadarGround(&f, frame, point, radar);
  SigmaIfPresent(&f, "range_sigma_m", limits::kMaxRangeSigmaM,
                 &radar->range_sigma_m);
  double azimuth_sigma_deg = kNaN, elevation_sigma_deg = kNaN;
  SigmaIfPresent(&f, "azimuth_sigma_deg", limits::kMaxAngleSigmaDeg,
                 &azimuth_sigma_deg);
  SigmaIfPresent(&f, "elevation_sigma_deg", limits::kMaxAngleSigmaDeg,
                 &elevation_sigma_deg);
  radar->azimuth_sigma_rad = DegToRad(azimuth_sigma_deg);
  radar->elevation_sigma_rad = DegToRad(elevation_sigma_deg);
  ReadRadarDatumAndCodes(&f, radar);
  if (!f.ok()) *error = f.error();
  return f.ok();
}

}  // namespace

void ReadGeodeticFields(JsonFields* f, GeodeticPoint* point) {
  f->NumberIn("lat_deg", -90.0, 90.0, &point->lat_deg);
  f->NumberIn("lon_deg", -180.0, 180.0, &point->lon_deg);
  f->NumberIn("height_m", -limits::kMaxAbsHeightM, limits::kMaxAbsHeightM,
              &point->height_m);
}

namespace {

bool NetworkFromJson(const std::string& path, const nlohmann::json& json,
                     Network* network, std::string* error) {
  *network = Network();
  JsonFields f(path, "", json);
  f.OnlyKeys({"origin", "radars", "comment"});
  const nlohmann::json* origin = f.Object("origin", false);
  const nlohmann::json* radars = f.Array("radars", true);
  if (!f.ok()) {
    *error = f.error();
    return false;
  }
  std::optional<LocalFrame> frame;
  if (origin != nullptr) {
    GeodeticPoint point;
    if (!ReadOrigin(path, *origin, &point, error)) return false;
    network->origin = point;
    frame.emplace(point);
  }
  if (radars->empty()) {
    *error = JsonError(path, "/radars", "the network has no radars");
    return false;
  }
  std::set<std::string> ids, node_ids;
  std::set<int> sac_sics;
  for (size_t i = 0; i < radars->size(); ++i) {
    const std::string pointer = "/radars/" + std::to_string(i);
    RadarSite radar;
    if (!ReadRadar(path, pointer, (*radars)[i], frame, &radar, error))
      return false;
    if (!ids.insert(radar.id).second) {
      *error = JsonError(path, pointer + "/id",
                         "duplicate radar id '" + radar.id + "'");
      return false;
    }
    if (!radar.sapient_node_id.empty() &&
        !node_ids.insert(radar.sapient_node_id).second) {
      *error = JsonError(
          path, pointer + "/sapient_node_id",
          "duplicate sapient_node_id '" + radar.sapient_node_id + "'");
      return false;
    }
    if (radar.asterix_sac >= 0 &&
        !sac_sics.insert(radar.asterix_sac * 256 + radar.asterix_sic).second) {
      *error = JsonError(path, pointer + "/asterix_sac_sic",
                         "duplicate asterix_sac_sic '" +
                             std::to_string(radar.asterix_sac) + "/" +
                             std::to_string(radar.asterix_sic) + "'");
      return false;
    }
    network->radars.push_back(std::move(radar));
  }
  return true;
}

}  // namespace

bool ReadNetwork(const std::string& path, Network* network,
                 std::string* error) {
  nlohmann::json json;
  return ReadJsonFile(path, &json, error) &&
         NetworkFromJson(path, json, network, error);
}

bool ParseNetwork(std::string text, const std::string& name, Network* network,
                  std::string* error) {
  nlohmann::json json;
  return ParseJsonText(std::move(text), name, &json, error) &&
         NetworkFromJson(name, json, network, error);
}

std::string NetworkToJson(const Network& network) {
  nlohmann::ordered_json json;
  if (network.origin) {
    json["origin"] = {{"lat_deg", network.origin->lat_deg},
                      {"lon_deg", network.origin->lon_deg},
                      {"height_m", network.origin->height_m}};
  }
  json["radars"] = nlohmann::ordered_json::array();
  for (const RadarSite& radar : network.radars) {
    nlohmann::ordered_json r;
    r["id"] = radar.id;
    r["east_m"] = radar.position_enu_m.x();
    r["north_m"] = radar.position_enu_m.y();
    r["up_m"] = radar.position_enu_m.z();
    if (!std::isnan(radar.ground_up_m)) r["ground_up_m"] = radar.ground_up_m;
    if (!std::isnan(radar.range_sigma_m))
      r["range_sigma_m"] = radar.range_sigma_m;
    if (!std::isnan(radar.azimuth_sigma_rad)) {
      r["azimuth_sigma_deg"] = RadToDeg(radar.azimuth_sigma_rad);
    }
    if (!std::isnan(radar.elevation_sigma_rad)) {
      r["elevation_sigma_deg"] = RadToDeg(radar.elevation_sigma_rad);
    }
    if (!radar.north_datum.empty()) r["north_datum"] = radar.north_datum;
    if (!radar.sapient_node_id.empty())
      r["sapient_node_id"] = radar.sapient_node_id;
    if (radar.asterix_sac >= 0) {
      r["asterix_sac_sic"] = std::to_string(radar.asterix_sac) + "/" +
                             std::to_string(radar.asterix_sic);
    }
    json["radars"].push_back(r);
  }
  return json.dump(2) + "\n";
}

bool WriteNetwork(const std::string& path, const Network& network,
                  std::string* error) {
  return WriteFileAtomically(path, NetworkToJson(network), error);
}

}  // namespace radarcal
