#include "steadyhand/constraints/cone.hpp"

#include <algorithm>
#include <cmath>

namespace sh {

Vec3 clamp_ball(const Vec3& zc, double radius) noexcept {
  const double n = zc.norm();
  if (n <= radius) return zc;
  return zc * (radius / n);
}

double angle_between(const Vec3& a, const Vec3& b) noexcept {
  // atan2 of |a×b| and a·b is accurate near 0 and π, where acos of a normalised dot is not.
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

ConeAngle ConeAngle::of(double theta) noexcept { return {theta, std::cos(theta), std::sin(theta)}; }

ConeProjection project_cone(const Vec3& zc, const Vec3& p, const ConeAngle& a, double radius) noexcept {
  const double pn = p.norm();
  if (!(pn >= kMinPenetration)) return {Vec3::Zero(), ConeCase::Zero};
  const Vec3 phat = p / pn;

  const double along = zc.dot(phat);
  const Vec3 perp = zc - along * phat;
  const double perp_n = perp.norm();
  const double zc_n = zc.norm();
  if (zc_n == 0.0) return {Vec3::Zero(), ConeCase::Inside};

  // Θ(z_c, p) ≤ θ for θ in [0, π/2] is ‖perp‖ cos θ ≤ along · sin θ: no inverse trigonometry.
  if (perp_n * a.cos_theta <= along * a.sin_theta) {
    if (zc_n <= radius) return {zc, ConeCase::Inside};
    return {zc * (radius / zc_n), ConeCase::Truncated};
  }
  // Outside the apex angle. With no part perpendicular to p, z_c is anti-parallel to p.
  if (perp_n == 0.0) return {Vec3::Zero(), ConeCase::Zero};
  const Vec3 yhat = a.cos_theta * phat + a.sin_theta * (perp / perp_n);
  const double s = zc.dot(yhat);
  if (s <= 0.0) return {Vec3::Zero(), ConeCase::Zero};
  return {std::min(s, radius) * yhat, ConeCase::Edge};
}

ConeProjection project_cone(const Vec3& zc, const Vec3& p, double theta, double radius) noexcept {
  return project_cone(zc, p, ConeAngle::of(theta), radius);
}

}  // namespace sh
