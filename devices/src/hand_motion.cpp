#include "steadyhand/devices/hand_motion.hpp"

#include "steadyhand/constraints/so3.hpp"

#include <cmath>

namespace sh {

void tilt_axes(const Quat& q, const ViewFrame& view, Vec3* t1, Vec3* t2) noexcept {
  const Vec3 axis = q.normalized() * Vec3::UnitZ();
  Vec3 a = view.up - view.up.dot(axis) * axis;
  if (a.norm() < 1e-6) a = view.right - view.right.dot(axis) * axis;
  *t1 = a.normalized();
  *t2 = axis.cross(*t1);
}

Pose integrate_hand(const Pose& hand, const HandTwist& t, double dt) noexcept {
  Pose out;
  out.p = hand.p + dt * t.v;
  out.q = (exp_map(dt * t.w) * hand.q).normalized();
  return out;
}

}  // namespace sh
