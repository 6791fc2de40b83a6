#pragma once
// A random tool trajectory for the constraint's property tests (test_dfc.cpp, test_coupled.cpp).
#include "steadyhand/constraints/so3.hpp"
#include "steadyhand/constraints/types.hpp"

#include "support/random.hpp"

#include <cstdint>

namespace sh::test {

// A random tool trajectory around a target that itself drifts: pushes in, slides, retracts.
struct RandomMotion {
  test::Random r;
  Pose tool, target;
  Vec3 v = Vec3::Zero(), w = Vec3::Zero();
  explicit RandomMotion(std::uint64_t seed) : r(seed) {
    target.q = r.quat();
    tool.q = target.q;
  }
  void advance() {
    // Velocities (mm/tick, rad/tick) as smoothed noise with occasional jumps.
    v = 0.98 * v + r.normal3(0.01);
    w = 0.98 * w + r.normal3(0.0004);
    if (r.chance(0.002)) v = r.normal3(0.3);
    tool.p += v;
    tool.q = (exp_map(w) * tool.q).normalized();
    target.p += r.normal3(0.005);
    target.q = (exp_map(r.normal3(0.0002)) * target.q).normalized();
    // Keep the tool within a few mm of the target so that the cone is exercised, not saturated forever.
    if ((tool.p - target.p).norm() > 8.0) v = -0.05 * (tool.p - target.p);
  }
};

}  // namespace sh::test
