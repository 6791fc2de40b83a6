#pragma once
/// The documented workspace of a pose input. A session's input outside it (a device's absurd
/// sample, a hand-crafted recording) is a fault: zero wrench, the tick not counted, as for a
/// non-finite input. `trace` refuses such a row as an input error.
#include "steadyhand/constraints/types.hpp"

#include <cmath>

namespace sh {

/// A position within 10 m of the origin, mm (every pathway and device lies well inside it).
inline constexpr double kWorkspaceRadiusMm = 1e4;
/// A quaternion whose norm is within this of 1 (it is normalised before use).
inline constexpr double kWorkspaceQuatNormTolerance = 1e-3;

/// Whether `p` is finite, within kWorkspaceRadiusMm of the origin. No allocation, never throws.
inline bool position_in_workspace(const Vec3& p) noexcept { return p.allFinite() && p.norm() <= kWorkspaceRadiusMm; }

/// Whether `x` is finite, its position in the workspace and its quaternion's norm within
/// kWorkspaceQuatNormTolerance of 1. No allocation, never throws.
inline bool in_workspace(const Pose& x) noexcept {
  return position_in_workspace(x.p) && x.q.coeffs().allFinite() &&
         std::fabs(x.q.norm() - 1.0) <= kWorkspaceQuatNormTolerance;
}

}  // namespace sh
