#include "steadyhand/constraints/so3.hpp"

#include <cmath>

namespace sh {

Vec3 log_map(const Quat& q_in) noexcept {
  Quat q = q_in;
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3 v = q.vec();
  const double n = v.norm();
  // 2·atan2(n, w)/n = (2/w)·atan(x)/x with x = n/w. Per-tick increments are tiny rotations: for
  // x < 1e-2 the series 1 − x²/3 + x⁴/5 − x⁶/7 + x⁸/9 is exact to ~1e-22, and much cheaper.
  double scale;
  if (n < 1e-2 * q.w()) {
    const double x = n / q.w();
    const double x2 = x * x;
    scale = (2.0 / q.w()) * (1.0 - x2 * (1.0 / 3 - x2 * (1.0 / 5 - x2 * (1.0 / 7 - x2 * (1.0 / 9)))));
  } else {
    scale = 2.0 * std::atan2(n, q.w()) / n;
  }
  return scale * v;
}

Quat exp_map(const Vec3& r) noexcept {
  const double a = r.norm();
  const double h = 0.5 * a;
  // sin(a/2)/a tends to 1/2 − a²/48 as a → 0.
  const double s = a < 1e-6 ? 0.5 - a * a / 48.0 : std::sin(h) / a;
  return Quat(std::cos(h), s * r.x(), s * r.y(), s * r.z());
}

Quat delta_rotation(const Quat& q_now, const Quat& q_prev) noexcept { return q_now * q_prev.conjugate(); }

Vec3 rotation_candidate(const Quat& dq, const Vec3& zr_prev) noexcept { return log_map(dq * exp_map(zr_prev)); }

Vec3 rotation_penetration(const Quat& tool, const Quat& target) noexcept { return log_map(tool * target.conjugate()); }

}  // namespace sh
