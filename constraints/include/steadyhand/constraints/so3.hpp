#pragma once
/// Rotations as rotation vectors: the azimuthal equidistant mapping of S³ (section II-C).
#include "steadyhand/constraints/types.hpp"

namespace sh {

/// log(q): the rotation vector (rad) of a unit quaternion, angle in [0, π], taken from the
/// representative with w ≥ 0.
Vec3 log_map(const Quat& q) noexcept;

/// exp(r): the unit quaternion of a rotation vector r (rad), w ≥ 0 for ‖r‖ ≤ π.
Quat exp_map(const Vec3& r) noexcept;

/// Eq (18): Δq_k = q_k ⊗ q_{k−1}⁻¹, the change of orientation in the world frame.
Quat delta_rotation(const Quat& q_now, const Quat& q_prev) noexcept;

/// Eq (17): the candidate z_q,c = Δq_k ⊗ exp(z_r,k−1), returned as a rotation vector z_r,c.
Vec3 rotation_candidate(const Quat& dq, const Vec3& zr_prev) noexcept;

/// The rotational penetration p_r = log(q ⊗ t⁻¹): the rotation taking target t to tool q.
Vec3 rotation_penetration(const Quat& tool, const Quat& target) noexcept;

}  // namespace sh
