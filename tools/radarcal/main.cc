// radarcal: calibrates the north (azimuth) error of every radar in a network
// from one flight of a friend drone. See `radarcal --help`.
#include <malloc.h>

#include "cli.h"

int main(int argc, char** argv) {
  // glibc hands a freed block above a moving threshold (128 KB at first)
  // back to the system, and a calibration allocates and frees blocks of 0.1
  // to 6 MB in every solve, Schur complement and diagnostic pass (and of
  // 30-60 MB in the diagnostics of a 32-radar hour): each page of such a
  // block then faults anew. Kept in the heap up to 256 MB, repeated
  // calibrations (bench, study) ran 1.4x faster here (paper flight with
  // --solver=banded 16.1 -> 11.9 ms), the 32-radar hour 1.46 -> 1.22 s
  // (diagnostics 0.54 -> 0.33 s; 32 MB kept the blocks above it out), at a
  // peak RSS of 265 MB instead of 261 (README, "Speed").
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return radarcal::cli::Main(argc, argv);
}
