// xoshiro256** seeded by SplitMix64 (Blackman & Vigna), polar Box-Muller
// normals, Marsaglia-Tsang gamma variates.
#include "radarcal/sim/random.h"

#include <cmath>

namespace radarcal {

std::uint64_t MixBits(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t index) {
  return MixBits(MixBits(seed) ^ MixBits(index + 0x632BE59BD9B4E019ULL));
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t s = seed;
  for (std::uint64_t& word : state_) {
    s = MixBits(s);
    word = s;
  }
}

std::uint64_t Rng::NextBits() {
  auto rotl = [](std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); };
  const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
  const std::uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = rotl(state_[3], 45);
  return result;
}

double Rng::Uniform() {
  return static_cast<double>(NextBits() >> 11) * 0x1.0p-53;
}

double Rng::Uniform(double low, double high) {
  return low + (high - low) * Uniform();
}

double Rng::Normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u, v, s;
  do {
    u = 2.0 * Uniform() - 1.0;
    v = 2.0 * Uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * scale;
  have_spare_ = true;
  return u * scale;
}

double Rng::ChiSquare(double dof) {
  // Marsaglia & Tsang (2000), "A simple method for generating gamma
  // variables"; a shape below 1 is boosted: Gamma(a) = Gamma(a + 1) U^(1/a).
  double shape = dof / 2.0, boost = 1.0;
  if (shape < 1.0) {
    boost = std::pow(1.0 - Uniform(), 1.0 / shape);  // 1 - U lies in (0, 1]
    shape += 1.0;
  }
  const double d = shape - 1.0 / 3.0, c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    const double x = Normal();
    double v = 1.0 + c * x;
    if (v <= 0.0) continue;
    v = v * v * v;
    const double u = 1.0 - Uniform();
    if (u < 1.0 - 0.0331 * x * x * x * x ||
        std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) {
      return 2.0 * d * v * boost;
    }
  }
}

int Rng::Index(int size) { return static_cast<int>(Uniform() * size) % size; }

}  // namespace radarcal
