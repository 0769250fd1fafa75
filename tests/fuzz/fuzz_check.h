// What every libFuzzer harness (tests/fuzz/) asserts of a reader besides
// "no crash, no sanitizer report, no exception": a refusal is one line that
// names the input, "name:line|offset|/pointer: reason" (README,
// "Reliability"). A violation aborts, which libFuzzer reports as a finding.
#ifndef RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_
#define RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_

#include <cstdio>
#include <cstdlib>
#include <string>

namespace radarcal {

// Aborts with `what` when `condition` is false.
inline void FuzzAssert(bool condition, const char* what,
                       const std::string& detail = "") {
  if (condition) return;
  std::fprintf(stderr, "fuzz check failed: %s: %s\n", what, detail.c_str());
  std::abort();
}

// A refused input leaves one non-empty message line starting "name:"; with
// `named` false (a step after the read, such as an import's Finish) the
// message need not start with the name.
inline void CheckOutcome(bool ok, const std::string& error,
                         const std::string& name, bool named = true) {
  if (ok) return;
  FuzzAssert(!error.empty(), "refused without a message");
  FuzzAssert(error.find('\n') == std::string::npos,
             "message of more than one line", error);
  if (named)
    FuzzAssert(error.rfind(name + ":", 0) == 0,
               "message does not start with the input's name", error);
}

}  // namespace radarcal

#endif  // RADARCAL_TESTS_FUZZ_FUZZ_CHECK_H_
