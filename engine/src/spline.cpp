#include "steadyhand/engine/spline.hpp"

#include <cmath>

namespace sh {

namespace {

struct Piece {
  Vec3 p0, p1, m0, m1;
  double s;  // local parameter in [0, 1]
};

// Control point i with reflection padding at both ends.
Vec3 padded(std::span<const Vec3> c, long i) noexcept {
  const long k = static_cast<long>(c.size());
  if (i < 0) return 2.0 * c[0] - c[1];
  if (i >= k) return 2.0 * c[static_cast<std::size_t>(k - 1)] - c[static_cast<std::size_t>(k - 2)];
  return c[static_cast<std::size_t>(i)];
}

Piece piece_at(std::span<const Vec3> c, double tension, double u) noexcept {
  const long last = static_cast<long>(c.size()) - 1;
  if (!(u > 0.0)) u = 0.0;  // also catches NaN
  if (u > static_cast<double>(last)) u = static_cast<double>(last);
  long i = static_cast<long>(std::floor(u));
  if (i > last - 1) i = last - 1;  // u = K−1 is the end of the last piece
  const double k = 0.5 * (1.0 - tension);
  Piece p;
  p.p0 = c[static_cast<std::size_t>(i)];
  p.p1 = c[static_cast<std::size_t>(i + 1)];
  p.m0 = k * (p.p1 - padded(c, i - 1));
  p.m1 = k * (padded(c, i + 2) - p.p0);
  p.s = u - static_cast<double>(i);
  return p;
}

}  // namespace

Vec3 spline_position(std::span<const Vec3> ctrl, double tension, double u) noexcept {
  const Piece p = piece_at(ctrl, tension, u);
  const double s = p.s, s2 = s * s, s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  const double h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2;
  const double h11 = s3 - s2;
  return h00 * p.p0 + h10 * p.m0 + h01 * p.p1 + h11 * p.m1;
}

Vec3 spline_derivative(std::span<const Vec3> ctrl, double tension, double u) noexcept {
  const Piece p = piece_at(ctrl, tension, u);
  const double s = p.s, s2 = s * s;
  const double d00 = 6.0 * s2 - 6.0 * s;
  const double d10 = 3.0 * s2 - 4.0 * s + 1.0;
  const double d01 = -6.0 * s2 + 6.0 * s;
  const double d11 = 3.0 * s2 - 2.0 * s;
  return d00 * p.p0 + d10 * p.m0 + d01 * p.p1 + d11 * p.m1;
}

void spline_sample(std::span<const Vec3> ctrl, double tension, std::span<Vec3> out) noexcept {
  const std::size_t n = out.size();
  const double span_u = static_cast<double>(ctrl.size() - 1);
  const double denom = static_cast<double>(n - 1);
  for (std::size_t j = 0; j < n; ++j) out[j] = spline_position(ctrl, tension, static_cast<double>(j) * span_u / denom);
  // The ends exactly at the end control points, whatever the rounding of u.
  out[0] = ctrl[0];
  out[n - 1] = ctrl[ctrl.size() - 1];
}

}  // namespace sh
