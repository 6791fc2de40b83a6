#pragma once
/// The target pose of the ring for the constraint (paper section III): at the closest centreline
/// point, with the ring's axis along the pathway's tangent.
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/closest_point.hpp"

namespace sh {

/// Position: cp.point (mm). Orientation: tool_q turned (in the world frame) by the shortest arc
/// that takes the ring axis a = tool_q·(+z) onto b = ±cp.tangent, with the sign that makes
/// a·b ≥ 0 (the ring is symmetric; +tangent when a·b = 0 exactly). The turn is at most π/2 and
/// about a × b, so the rotational penetration log(tool_q ⊗ t⁻¹) is perpendicular to the ring
/// axis: it has no twist component. tool_q must be a unit quaternion; the result is one (to
/// rounding), and equals tool_q exactly when the axis is already exactly along ±tangent.
Pose target_pose(const ClosestPoint& cp, const Quat& tool_q) noexcept;

/// The shortest-arc unit quaternion taking unit vector a to unit vector b, for a·b > −1:
/// normalise (w = 1 + a·b, xyz = a × b). Returns identity when a and b are anti-parallel to
/// rounding (the arc is not unique there); target_pose never meets that case (a·b ≥ 0).
/// Exactly identity when a × b = 0 and a·b > 0.
Quat shortest_arc(const Vec3& a, const Vec3& b) noexcept;

}  // namespace sh
