// libFuzzer harness of the problem-file reader (ParseProblem; the simulation
// itself is not run: a valid problem may ask for 5e7 scans). Any bytes give a
// problem of at least two radars, or one error line naming the input.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.h"
#include "radarcal/sim/problem.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data,
                                      std::size_t size) {
  using namespace radarcal;
  const std::string name = "problem.json";
  Problem problem;
  std::string error;
  const bool ok =
      ParseProblem(std::string(reinterpret_cast<const char*>(data), size), name,
                   &problem, &error);
  CheckOutcome(ok, error, name);
  if (ok)
    FuzzAssert(problem.radars.size() >= 2 || problem.drone_log,
               "fewer than 2 radars without a drone log");
  return 0;
}
