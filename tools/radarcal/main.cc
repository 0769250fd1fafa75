// radarcal: calibrates the north (azimuth) error of every radar in a network
// from one flight of a friend drone. See `radarcal --help`.
#include <malloc.h>
#include <sys/mman.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "cli.h"

namespace {

constexpr size_t kHeapReserve = size_t{1} << 30;  // bytes
constexpr size_t kHugePage = size_t{2} << 20;

// Makes the first kHeapReserve bytes of the heap eligible for transparent huge
// pages and keeps them in the heap once freed. Nothing is touched here, so
// nothing becomes resident; a page is faulted in (2 MB at a time) when first
// used. Best effort: without the address space or THP, the heap is as before.
void ReserveHugePageHeap() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return;  // a sanitizer's allocator replaces glibc's, and would poison 1 GB
#endif
  // glibc hands a freed block above a moving threshold (128 KB at first) back
  // to the system: blocks of up to kHeapReserve come from the heap (not mmap)
  // and stay in it.
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kHeapReserve));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(kHeapReserve));
  char* block = static_cast<char*>(std::malloc(kHeapReserve - kHugePage));
  if (block == nullptr) return;
  const uintptr_t start = reinterpret_cast<uintptr_t>(block);
  const uintptr_t first = (start + kHugePage - 1) & ~(kHugePage - 1);
  const uintptr_t last = (start + kHeapReserve - kHugePage) & ~(kHugePage - 1);
  if (last > first)
    madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
  std::free(block);  // back to the top of the heap, which keeps the advice
}

}  // namespace

int main(int argc, char** argv) {
  // A calibration allocates and frees blocks of 0.1 to 6 MB in every solve,
  // Schur complement and diagnostic pass (30-60 MB in the diagnostics of a
  // 32-radar hour), and its peak heap grows with the flight (270 MB for the
  // 32-radar hour). Each fresh 4 KB page costs a fault, and faults are dear on
  // this machine (a virtual one): the 32-radar hour took 64,000 of them, about
  // 0.45 s of its 1.21-1.24 s. On huge pages it takes ~1,000 and 0.74-0.80 s
  // (--solver=banded; ceres 1.56-1.65 -> 1.11-1.20 s), at a peak RSS 3-7 MB
  // higher (README, "Speed"). Freed blocks stay in the heap, so that a
  // process's later calibrations (bench) reuse its pages.
  ReserveHugePageHeap();
  return radarcal::cli::Main(argc, argv);
}
