#pragma once
// Seeded random inputs for property tests: std::mt19937_64 is fully specified by the standard, and
// the transforms below are our own, so test cases are the same on every implementation.
#include "steadyhand/constraints/types.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>

namespace sh::test {

class Random {
 public:
  explicit Random(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal() {
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  Vec3 normal3(double s = 1.0) { return Vec3(normal(), normal(), normal()) * s; }
  Vec3 unit3() {
    Vec3 v;
    do v = normal3();
    while (v.norm() < 1e-6);
    return v.normalized();
  }
  Quat quat() {
    Quat q(normal(), normal(), normal(), normal());
    q.normalize();
    return q;
  }
  bool chance(double p) { return uniform() < p; }

 private:
  std::mt19937_64 g_;
};

}  // namespace sh::test
