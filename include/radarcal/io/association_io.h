// association.json (written by calibrate --friend=auto): per radar the chosen
// tracks with their time spans, detection counts and test statistics, and the
// rejected tracks with the reason.
#ifndef RADARCAL_IO_ASSOCIATION_IO_H_
#define RADARCAL_IO_ASSOCIATION_IO_H_

#include <string>

#include "radarcal/core/association.h"
#include "radarcal/core/types.h"

namespace radarcal {

// "ok", "ambiguous", "failed".
const char* AssociationStatusName(AssociationStatus status);

std::string AssociationToJson(const Network& network,
                              const Association& association);

// One line per radar: kept detections of all, the chosen tracks, and the
// rejected ones by reason (the warnings are not in it: the command line prints
// them on stderr).
std::string AssociationSummary(const Network& network,
                               const Association& association);

}  // namespace radarcal

#endif  // RADARCAL_IO_ASSOCIATION_IO_H_
