// The hand-motion building blocks: tilt axes and integration against closed forms.
#include "steadyhand/devices/hand_motion.hpp"

#include "steadyhand/constraints/so3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sh {
namespace {

Quat axis_to(const Vec3& a) { return Quat::FromTwoVectors(Vec3::UnitZ(), a.normalized()); }

TEST(TiltAxes, RingAxisIntoTheScreenGivesScreenUpAndScreenRight) {
  const ViewFrame v;
  Vec3 t1, t2;
  tilt_axes(axis_to(v.forward), v, &t1, &t2);
  EXPECT_LT((t1 - v.up).norm(), 1e-12);
  EXPECT_LT((t2 - v.right).norm(), 1e-12);
}

TEST(TiltAxes, AreUnitOrthogonalAndPerpendicularToTheRingAxisForAnyOrientation) {
  const ViewFrame v;
  for (const Vec3& a : {Vec3(1, 0, 0), Vec3(0.3, -0.5, 0.8), Vec3(-1, 2, 0.1), Vec3(0, 0, 1), Vec3(0, 0, -1)}) {
    const Quat q = axis_to(a);
    const Vec3 axis = q * Vec3::UnitZ();
    Vec3 t1, t2;
    tilt_axes(q, v, &t1, &t2);
    EXPECT_NEAR(t1.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t2.norm(), 1.0, 1e-12);
    EXPECT_NEAR(t1.dot(axis), 0.0, 1e-12);
    EXPECT_NEAR(t2.dot(axis), 0.0, 1e-12);
    EXPECT_NEAR(t1.dot(t2), 0.0, 1e-12);
    EXPECT_LT((t2 - axis.cross(t1)).norm(), 1e-12);
  }
}

TEST(TiltAxes, AxisAlongScreenUpFallsBackToScreenRight) {
  const ViewFrame v;
  Vec3 t1, t2;
  tilt_axes(axis_to(v.up), v, &t1, &t2);
  EXPECT_LT((t1 - v.right).norm(), 1e-12);
}

TEST(TiltAxes, RotatingAboutT2MovesTheAxisTowardT1) {
  const ViewFrame v;
  const Quat q = axis_to(Vec3(0.2, 1.0, -0.3));
  Vec3 t1, t2;
  tilt_axes(q, v, &t1, &t2);
  const double th = 0.3;
  const Vec3 a0 = q * Vec3::UnitZ();
  const Vec3 a1 = (exp_map(th * t2) * q) * Vec3::UnitZ();
  EXPECT_LT((a1 - (std::cos(th) * a0 + std::sin(th) * t1)).norm(), 1e-12);
}

TEST(IntegrateHand, TranslatesByVelocityTimesDt) {
  Pose h;
  h.p = Vec3(1, 2, 3);
  HandTwist t;
  t.v = Vec3(10, -20, 5);
  const Pose o = integrate_hand(h, t, 0.1);
  EXPECT_LT((o.p - Vec3(2, 0, 3.5)).norm(), 1e-12);
  EXPECT_LT(o.q.angularDistance(h.q), 1e-12);
}

TEST(IntegrateHand, RotatesByOmegaDtInTheWorldFrame) {
  Pose h;
  h.q = axis_to(Vec3(1, 0, 0));  // ring axis along world x
  HandTwist t;
  t.w = Vec3(0, 0, std::numbers::pi / 2);  // about world z, 90°/s
  const Pose o = integrate_hand(h, t, 1.0);
  EXPECT_LT(((o.q * Vec3::UnitZ()) - Vec3(0, 1, 0)).norm(), 1e-12);
  EXPECT_NEAR(o.q.norm(), 1.0, 1e-15);
  // Composition: the world-frame rotation is applied on the left.
  const Quat expect = exp_map(t.w) * h.q;
  EXPECT_LT(o.q.angularDistance(expect), 1e-12);
}

TEST(IntegrateHand, ZeroDtIsTheIdentity) {
  Pose h;
  h.p = Vec3(4, 5, 6);
  h.q = axis_to(Vec3(1, 1, 1));
  HandTwist t;
  t.v = Vec3(1, 1, 1);
  t.w = Vec3(3, 2, 1);
  const Pose o = integrate_hand(h, t, 0.0);
  EXPECT_EQ(o.p, h.p);
  EXPECT_LT(o.q.angularDistance(h.q), 1e-15);
}

}  // namespace
}  // namespace sh
