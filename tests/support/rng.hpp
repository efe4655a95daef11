// A seeded random generator for property tests: splitmix64, which gives the
// same sequence with every standard library (std's distributions do not
// promise that), so a printed seed reproduces a failure anywhere.
#pragma once

#include <cstdint>

namespace tessera::test {

class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * double(next() >> 11) * 0x1p-53; }
  int range(int lo, int hi) { return lo + int(next() % uint64_t(hi - lo + 1)); }  // inclusive
  bool coin() { return (next() >> 63) != 0; }

 private:
  uint64_t s_;
};

}  // namespace tessera::test
