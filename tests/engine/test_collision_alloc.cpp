// The per-tick collision calls allocate nothing once constructed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <LinearMath/btAlignedAllocator.h>

#include <steadyhand/engine/collision.hpp>

#include "support/alloc_counter.hpp"

namespace {

using sh::Vec3;

TEST(RingWireColliderAlloc, TicksDoNotAllocate) {
  constexpr int kSegments = 1000;
  constexpr int kTicks = 500;
  std::vector<std::vector<Vec3>> frames(kTicks);
  std::vector<sh::Pose> poses(kTicks);
  for (int f = 0; f < kTicks; ++f) {
    for (int i = 0; i <= kSegments; ++i) {
      const double x = -150.0 + 300.0 * i / kSegments;
      frames[f].emplace_back(x, 30.0 * std::sin(x / 25.0 + 0.01 * f), 10.0 * std::sin(x / 40.0));
    }
    // Sweep the ring across the wire: beyond range, near, threaded, deep, and through its tube.
    sh::Pose& p = poses[f];
    p.q = sh::Quat(Eigen::AngleAxisd(0.013 * f, Vec3(1.0, 0.3, 0.2).normalized()) *
                   Eigen::AngleAxisd(1.5707963267948966, Vec3::UnitY()));
    p.p = frames[f][500] + Vec3(0.0, -30.0 + 60.0 * f / kTicks, 0.0);
  }
  sh::RingWireCollider col(sh::CollisionSettings{}, frames[0]);
  int contacts = 0;
  int in_range = 0;
  std::vector<sh::ContactResult> results(kTicks);

  sh::test::start_counting_allocations();
  for (int f = 0; f < kTicks; ++f) results[f] = col.step(frames[f], poses[f]);
  const sh::test::AllocationCount n = sh::test::stop_counting_allocations();

  for (const auto& r : results) {
    contacts += r.contact ? 1 : 0;
    in_range += r.beyond_range ? 0 : 1;
  }
  EXPECT_EQ(n.operator_new, 0);
  EXPECT_EQ(n.bullet, 0);
  EXPECT_GT(contacts, 20);
  EXPECT_GT(in_range, 100);
  EXPECT_LT(in_range, kTicks);
}

TEST(RingWireColliderAlloc, CounterSeesAllocations) {
  sh::test::start_counting_allocations();
  std::vector<int> v(10);
  void* b = btAlignedAlloc(64, 16);
  const sh::test::AllocationCount n = sh::test::stop_counting_allocations();
  btAlignedFree(b);
  EXPECT_EQ(v.size(), 10u);
  EXPECT_GE(n.operator_new, 1);
  EXPECT_GE(n.bullet, 1);
}

}  // namespace
