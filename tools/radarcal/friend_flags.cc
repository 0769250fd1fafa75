// Flags of calibrate --friend=auto and the association step.
#include "friend_flags.h"

#include <cstdio>
#include <sstream>

#include "cli.h"
#include "common_flags.h"
#include "radarcal/core/geodesy.h"
#include "radarcal/io/association_io.h"
#include "radarcal/io/csv.h"

DEFINE_string(friend, "",
              "calibrate: auto = select the friend drone's tracks of every "
              "radar (needs track_id) and write association.json; "
              "\"\": use every row");
DEFINE_string(friend_window, "",
              "calibrate --friend=auto hint: t0,t1 (s), keep detections in "
              "this time window");
DEFINE_string(friend_area, "",
              "calibrate --friend=auto hint: lat_deg,lon_deg,radius_m, the "
              "friend stays within radius_m of this point (needs the "
              "network's origin)");
DEFINE_int32(friend_min_detections, 1,
             "calibrate --friend=auto: tracks with fewer detections are "
             "rejected");
DEFINE_string(friend_speed, "",
              "calibrate --friend=auto hint: min,max (m/s), a track's median "
              "speed must lie in it");

namespace radarcal::cli {

const std::vector<std::string> kFriendFlags = {
    "friend", "friend_window", "friend_area", "friend_min_detections",
    "friend_speed"};

namespace {

// "a,b[,c]" into exactly `count` finite numbers.
bool ParseNumbers(const std::string& text, size_t count,
                  std::vector<double>* values) {
  values->clear();
  std::stringstream in(text);
  std::string field;
  while (std::getline(in, field, ',')) {
    double v = 0.0;
    if (!ParseFiniteDouble(field, &v)) return false;
    values->push_back(v);
  }
  return values->size() == count;
}

}  // namespace

bool AssociationOptionsFromFlags(const Network& network,
                                 const BatchOptions& batch,
                                 AssociationOptions* options,
                                 std::string* why) {
  *options = AssociationOptions();
  options->batch = batch;
  std::vector<double> v;
  if (!FLAGS_friend_window.empty()) {
    if (!ParseNumbers(FLAGS_friend_window, 2, &v)) {
      *why = "--friend_window must be t0,t1 (s)";
      return false;
    }
    options->window_start_s = v[0];
    options->window_end_s = v[1];
  }
  if (!FLAGS_friend_area.empty()) {
    if (!ParseNumbers(FLAGS_friend_area, 3, &v) || std::abs(v[0]) > 90.0 ||
        std::abs(v[1]) > 180.0) {
      *why = "--friend_area must be lat_deg,lon_deg,radius_m";
      return false;
    }
    if (!network.origin) {
      *why = "--friend_area needs the network's origin (network.json)";
      return false;
    }
    const LocalFrame frame(*network.origin);
    options->use_area = true;
    options->area_centre_enu_m =
        frame.ToEnu({v[0], v[1], network.origin->height_m}).head<2>();
    options->area_radius_m = v[2];
  }
  if (!FLAGS_friend_speed.empty()) {
    if (!ParseNumbers(FLAGS_friend_speed, 2, &v)) {
      *why = "--friend_speed must be min,max (m/s)";
      return false;
    }
    options->min_speed_mps = v[0];
    options->max_speed_mps = v[1];
  }
  options->min_track_detections = FLAGS_friend_min_detections;
  if (!options->Check(why)) {
    *why = "--friend: " + *why;
    return false;
  }
  return true;
}

int SelectFriend(const BatchOptions& batch, FlightLog* log, OutputFolder* out,
                 std::vector<std::string>* warnings) {
  if (FLAGS_friend.empty()) return kExitOk;
  if (FLAGS_friend != "auto")
    return BadInput("calibrate: --friend must be auto or empty, got '" +
                    FLAGS_friend + "'");
  AssociationOptions options;
  std::string error;
  if (!AssociationOptionsFromFlags(log->network, batch, &options, &error))
    return BadInput("calibrate: " + error);
  for (const Measurement& m : log->measurements) {
    if (m.track_id.empty()) {
      return BadInput(FLAGS_measurements + ":" + std::to_string(m.line) +
                      ": no track_id (--friend=auto needs every row's track)");
    }
  }
  const Association association = AssociateFriend(*log, options);
  if (!out->Write("association.json",
                  AssociationToJson(log->network, association), &error)) {
    return BadInput(error);
  }
  std::printf("%s", AssociationSummary(log->network, association).c_str());
  if (!association.ok()) {
    // A failed association's warnings, since no calibration will carry them.
    std::fflush(stdout);
    for (const std::string& w : association.warnings)
      std::fprintf(stderr, "radarcal: warning: friend association: %s\n",
                   w.c_str());
    out->Commit();
    std::fprintf(stderr, "radarcal: friend association %s: %s\n",
                 AssociationStatusName(association.status),
                 association.message.c_str());
    return kExitEstimationFailed;
  }
  for (const std::string& w : association.warnings)
    warnings->push_back("friend association: " + w);
  *log = FriendRows(*log, association);
  return kExitOk;
}

}  // namespace radarcal::cli
