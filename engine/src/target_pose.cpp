#include "steadyhand/engine/target_pose.hpp"

#include <cmath>

namespace sh {

Quat shortest_arc(const Vec3& a, const Vec3& b) noexcept {
  const double w = 1.0 + (a.x() * b.x() + a.y() * b.y() + a.z() * b.z());
  const double x = a.y() * b.z() - a.z() * b.y();
  const double y = a.z() * b.x() - a.x() * b.z();
  const double z = a.x() * b.y() - a.y() * b.x();
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(n > 1e-15)) return Quat::Identity();
  return Quat(w / n, x / n, y / n, z / n);
}

Pose target_pose(const ClosestPoint& cp, const Quat& tool_q) noexcept {
  const Vec3 axis = tool_q * Vec3::UnitZ();
  const double along = axis.dot(cp.tangent);
  // The ring is symmetric under a half turn, so aim at whichever end of the tangent is nearer.
  const Vec3 b = along >= 0.0 ? Vec3(cp.tangent) : Vec3(-cp.tangent);
  Pose t;
  t.p = cp.point;
  // No renormalisation: a product of unit quaternions is unit to rounding, and an aligned tool
  // then keeps its exact orientation.
  t.q = shortest_arc(axis, b) * tool_q;
  return t;
}

}  // namespace sh
