// The Cramer-Rao bound of a simulated flight, at its truth: the true knot
// positions, biases, range biases and clock offsets, the drawn noise sigmas,
// and only the detections the model describes (clutter rows removed). Under
// Student-t noise it is the bound for that noise law (sigmas scaled up).
#ifndef RADARCAL_STUDY_SIMULATED_CRLB_H_
#define RADARCAL_STUDY_SIMULATED_CRLB_H_

#include "radarcal/estimators/crlb.h"
#include "radarcal/sim/simulator.h"

namespace radarcal {

CrlbResult CrlbAtTruth(const SimulatedFlight& flight, const BatchModel& model);

}  // namespace radarcal

#endif  // RADARCAL_STUDY_SIMULATED_CRLB_H_
