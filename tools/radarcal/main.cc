// radarcal: calibrates the north (azimuth) error of every radar in a network
// from one flight of a friend drone. See `radarcal --help`.
#include <malloc.h>

#include "cli.h"

int main(int argc, char** argv) {
  // glibc hands a freed block above a moving threshold (128 KB at first)
  // back to the system, and a calibration allocates and frees blocks of 0.1
  // to 6 MB in every solve, Schur complement and diagnostic pass: each page
  // of such a block then faults anew. Kept in the heap up to 32 MB, repeated
  // calibrations (bench, study) ran 1.4x faster here (paper flight with
  // --solver=banded 16.1 -> 11.9 ms, diagnostics 5.8 -> 3.1 ms), and a
  // 32-radar hour's peak RSS stayed at 261 MB (README, "Speed").
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
  return radarcal::cli::Main(argc, argv);
}
