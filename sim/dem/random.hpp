#pragma once
// [SECTION] Portable uniform random numbers: std::mt19937_64 (bit-exact by the standard) with
// our own mapping to [0, 1), because std::uniform_real_distribution is implementation-defined.
#include <cstdint>
#include <random>

namespace je::dem {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : g_(seed) {}
  double operator()() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }  // 53 bits
  double operator()(double lo, double hi) { return lo + (hi - lo) * (*this)(); }

 private:
  std::mt19937_64 g_;
};

}  // namespace je::dem
