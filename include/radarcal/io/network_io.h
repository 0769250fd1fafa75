// network.json (README, "File formats"): the radars of one deployment, each
// either in ENU (east_m, north_m, up_m) or geodetic (lat_deg, lon_deg,
// height_m, needing "origin"), with optional noise sigmas.
#ifndef RADARCAL_IO_NETWORK_IO_H_
#define RADARCAL_IO_NETWORK_IO_H_

#include <string>

#include "radarcal/core/types.h"
#include "radarcal/io/json.h"

namespace radarcal {

// Reads and validates network.json; geodetic radars are converted to ENU about
// the origin. Errors name the file and the JSON pointer of the offending value.
bool ReadNetwork(const std::string& path, Network* network, std::string* error);
// ReadNetwork on the text of a network.json; `name` stands for the path in
// messages.
bool ParseNetwork(std::string text, const std::string& name, Network* network,
                  std::string* error);

// Reads lat_deg, lon_deg and height_m (all required, in [-90, 90],
// [-180, 180] and +-limits::kMaxAbsHeightM) from the object of `f`.
void ReadGeodeticFields(JsonFields* f, GeodeticPoint* point);

// The JSON text of a network, radars in ENU, sigmas where known.
std::string NetworkToJson(const Network& network);

// Writes network.json atomically.
bool WriteNetwork(const std::string& path, const Network& network,
                  std::string* error);

}  // namespace radarcal

#endif  // RADARCAL_IO_NETWORK_IO_H_
