#pragma once
/// Projections of a candidate elastic displacement into the constraint sets of section II-B.
#include "steadyhand/constraints/types.hpp"

namespace sh {

/// Below this penetration length (mm or rad) the tool is on its target and z is reset to zero.
inline constexpr double kMinPenetration = 1e-9;

/// Which branch of the closed-form projection produced the result.
enum class ConeCase {
  Inside,     ///< z_c lies in the set: returned unchanged (eq 15, first case).
  Truncated,  ///< z_c is within the apex angle but longer than the radius: scaled down (second case).
  Edge,       ///< z_c is outside the apex angle: projected onto the cone's edge (third case, eq 16).
  Zero,       ///< Degenerate: no penetration, or z_c anti-parallel to p, or behind the edge.
};

struct ConeProjection {
  Vec3 z = Vec3::Zero();
  ConeCase branch = ConeCase::Zero;
};

/// Eq (9): clamp z_c into the ball of the given radius centred at the origin.
Vec3 clamp_ball(const Vec3& zc, double radius) noexcept;

/// The angle Θ(a, b) between two vectors, in [0, π]; 0 when either is zero.
double angle_between(const Vec3& a, const Vec3& b) noexcept;

/// The apex angle θ in [0, π/2] rad with its cosine and sine, computed once per model.
struct ConeAngle {
  double theta = 0.0;
  double cos_theta = 1.0;
  double sin_theta = 0.0;
  static ConeAngle of(double theta) noexcept;
};

/// Eqs (13)–(16): the closest point to z_c in C = { w : Θ(w, p) ≤ θ, ‖w‖ ≤ radius }.
/// θ in [0, π/2] rad; radius > 0; p is the penetration vector (the cone's axis).
ConeProjection project_cone(const Vec3& zc, const Vec3& p, const ConeAngle& theta, double radius) noexcept;

/// The same, computing cos θ and sin θ on the way.
ConeProjection project_cone(const Vec3& zc, const Vec3& p, double theta, double radius) noexcept;

}  // namespace sh
