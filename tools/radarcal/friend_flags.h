// calibrate --friend=auto: the association flags, their options, and the step
// that selects the friend drone's rows before the calibration.
#ifndef RADARCAL_TOOLS_FRIEND_FLAGS_H_
#define RADARCAL_TOOLS_FRIEND_FLAGS_H_

#include <gflags/gflags.h>

#include <string>
#include <vector>

#include "output_folder.h"
#include "radarcal/core/types.h"
#include "radarcal/estimators/association.h"

DECLARE_string(friend);

namespace radarcal::cli {

// The association flags (for the command table).
extern const std::vector<std::string> kFriendFlags;

// Options from the flags and the network (an area needs its origin); false
// with a reason on a bad value.
bool AssociationOptionsFromFlags(const Network& network,
                                 const BatchOptions& batch,
                                 AssociationOptions* options, std::string* why);

// With --friend=auto: associates, writes association.json into `out`, prints
// the summary and replaces `log` by the friend's rows. Returns kExitOk to go
// on, else the exit code (2: bad input, 3: ambiguous or failed; the folder is
// then committed with association.json alone, for the reasons).
// The association's warnings go to *warnings (for calibration.json).
int SelectFriend(const BatchOptions& batch, FlightLog* log, OutputFolder* out,
                 std::vector<std::string>* warnings);

}  // namespace radarcal::cli

#endif  // RADARCAL_TOOLS_FRIEND_FLAGS_H_
