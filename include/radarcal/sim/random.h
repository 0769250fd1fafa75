// A reproducible random stream. Each stream is seeded from (seed, stream index)
// alone through SplitMix64, so every radar of every run draws the same numbers
// whatever the thread, shard or resume order (STYLE.md 12). Uniform and normal
// draws are computed here, not by <random>'s distributions, whose output
// differs between libraries.
#ifndef RADARCAL_SIM_RANDOM_H_
#define RADARCAL_SIM_RANDOM_H_

#include <cstdint>

namespace radarcal {

// SplitMix64 finaliser: a bijective 64-bit mix.
std::uint64_t MixBits(std::uint64_t x);

// The seed of stream `index` derived from `seed`.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t NextBits();  // xoshiro256**
  double Uniform();          // [0, 1), 53 random bits
  double Uniform(double low, double high);
  double Normal();  // standard normal (polar Box-Muller)
  // Chi-square with `dof` > 0 degrees of freedom: 2 Gamma(dof / 2) by
  // Marsaglia & Tsang's rejection method, so it consumes a variable number of
  // draws (give it a stream of its own).
  double ChiSquare(double dof);
  int Index(int size);  // uniform in [0, size)

 private:
  std::uint64_t state_[4];
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace radarcal

#endif  // RADARCAL_SIM_RANDOM_H_
