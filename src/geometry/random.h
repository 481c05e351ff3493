// Seeded random numbers for the samplers. Distributions are written out here instead of
// using std::uniform_real_distribution, whose output is implementation-defined: the same seed
// must give the same samples with any standard library.
#pragma once

#include <cstdint>
#include <random>

namespace pba {

// SplitMix64 finaliser: a bijective 64-bit mixer, used as a counter-based hash.
inline std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform double in [0, 1) from the top 53 bits of a 64-bit word.
inline double to_unit_double(std::uint64_t x) {
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

// A sequential stream: std::mt19937_64 (fully specified by the standard) with helpers.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return to_unit_double(engine_()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace pba
