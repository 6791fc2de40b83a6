#include "steadyhand/engine/target_pose.hpp"

#include "steadyhand/constraints/so3.hpp"
#include "steadyhand/engine/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sh {
namespace {

Vec3 random_unit(Rng& r) { return Vec3(r.normal(), r.normal(), r.normal()).normalized(); }

Quat random_quat(Rng& r) { return Quat(r.normal(), r.normal(), r.normal(), r.normal()).normalized(); }

ClosestPoint cp_with_tangent(const Vec3& t) {
  ClosestPoint cp;
  cp.segment = 3;
  cp.point = Vec3(1, 2, 3);
  cp.tangent = t;
  return cp;
}

TEST(TargetPose, AxisAlongNearerTangentAndNoTwist) {
  Rng r(31);
  for (int i = 0; i < 2000; ++i) {
    const Quat q = random_quat(r);
    const ClosestPoint cp = cp_with_tangent(random_unit(r));
    const Pose t = target_pose(cp, q);
    EXPECT_EQ(t.p, cp.point);
    EXPECT_NEAR(t.q.norm(), 1.0, 1e-14);
    const Vec3 ring = q * Vec3::UnitZ();
    const Vec3 tz = t.q * Vec3::UnitZ();
    // +z of the target is ±tangent, the sign nearer the tool's axis.
    const Vec3 expected = ring.dot(cp.tangent) >= 0 ? cp.tangent : Vec3(-cp.tangent);
    EXPECT_LT((tz - expected).norm(), 1e-12);
    // The rotational penetration has no component about the ring axis (no twist), nor about the
    // target's axis; its angle is the angle between the axes, ≤ π/2.
    const Vec3 pr = rotation_penetration(q, t.q);
    EXPECT_NEAR(pr.dot(ring), 0.0, 1e-12);
    EXPECT_NEAR(pr.dot(tz), 0.0, 1e-12);
    EXPECT_NEAR(pr.norm(), std::acos(std::min(1.0, std::abs(ring.dot(cp.tangent)))), 1e-7);
    EXPECT_LE(pr.norm(), M_PI / 2 + 1e-12);
  }
}

TEST(TargetPose, AlignedToolKeepsItsOrientation) {
  Rng r(5);
  for (int i = 0; i < 100; ++i) {
    const Quat q = random_quat(r);
    const Vec3 ring = q * Vec3::UnitZ();
    for (const Vec3& tangent : {ring, Vec3(-ring)}) {
      const Pose t = target_pose(cp_with_tangent(tangent), q);
      EXPECT_EQ(t.q.coeffs(), q.coeffs());
    }
  }
}

TEST(TargetPose, AntiParallelChoice) {
  // Ring axis +z, tangent pointing mostly along −z: the target keeps +z along −tangent, i.e. a
  // small turn rather than a near half turn.
  const Vec3 tangent = Vec3(0.1, 0.0, -1.0).normalized();
  const Pose t = target_pose(cp_with_tangent(tangent), Quat::Identity());
  EXPECT_LT((t.q * Vec3::UnitZ() + tangent).norm(), 1e-12);
  EXPECT_NEAR(rotation_penetration(Quat::Identity(), t.q).norm(), std::atan(0.1), 1e-12);
  // Exactly perpendicular: +tangent by convention.
  const Pose p = target_pose(cp_with_tangent(Vec3::UnitX()), Quat::Identity());
  EXPECT_LT((p.q * Vec3::UnitZ() - Vec3::UnitX()).norm(), 1e-12);
}

TEST(TargetPose, ShortestArc) {
  const Quat q = shortest_arc(Vec3::UnitX(), Vec3::UnitY());
  EXPECT_LT((q * Vec3::UnitX() - Vec3::UnitY()).norm(), 1e-15);
  EXPECT_NEAR(q.w(), std::sqrt(0.5), 1e-15);
  EXPECT_EQ(shortest_arc(Vec3::UnitZ(), Vec3::UnitZ()).coeffs(), Quat::Identity().coeffs());
  EXPECT_EQ(shortest_arc(Vec3::UnitZ(), -Vec3::UnitZ()).coeffs(), Quat::Identity().coeffs());
}

}  // namespace
}  // namespace sh
