#include "steadyhand/engine/spline.hpp"

#include <algorithm>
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

// The piece as a cubic in s, evaluated by Horner's rule: spline_position, spline_sample and
// spline_sample_at share this arithmetic, so they agree bit for bit.
static SplinePiece cubic_of(const Vec3& p0, const Vec3& p1, const Vec3& m0, const Vec3& m1) noexcept {
  return {p0, m0, 3.0 * (p1 - p0) - 2.0 * m0 - m1, 2.0 * (p0 - p1) + m0 + m1, p1};
}

// At s = 1 the expanded form rounds; the Hermite form is exactly the end point there.
static Vec3 horner(const SplinePiece& k, double s) noexcept {
  return s == 1.0 ? k.p1 : Vec3(((k.d * s + k.c) * s + k.b) * s + k.a);
}

SplinePiece spline_piece(std::span<const Vec3> ctrl, double tension, int i) noexcept {
  const double kt = 0.5 * (1.0 - tension);
  const Vec3& p0 = ctrl[static_cast<std::size_t>(i)];
  const Vec3& p1 = ctrl[static_cast<std::size_t>(i) + 1];
  return cubic_of(p0, p1, kt * (p1 - padded(ctrl, i - 1)), kt * (padded(ctrl, i + 2) - p0));
}

Vec3 spline_position(std::span<const Vec3> ctrl, double tension, double u) noexcept {
  const Piece p = piece_at(ctrl, tension, u);
  return horner(cubic_of(p.p0, p.p1, p.m0, p.m1), p.s);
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

namespace {

// u_j, clamped as piece_at clamps it.
inline double sample_u(std::size_t j, double span_u, double denom) noexcept {
  double u = static_cast<double>(j) * span_u / denom;
  if (!(u > 0.0)) u = 0.0;
  if (u > span_u) u = span_u;
  return u;
}

inline long piece_of(double u, long last) noexcept {
  long i = static_cast<long>(std::floor(u));
  if (i > last - 1) i = last - 1;
  return i;
}

}  // namespace

double spline_sample_u(int j, int control_points, int n) noexcept {
  return sample_u(static_cast<std::size_t>(j), static_cast<double>(control_points - 1), static_cast<double>(n - 1));
}

int spline_piece_of(double u, int control_points) noexcept {
  return static_cast<int>(piece_of(u, static_cast<long>(control_points) - 1));
}

Vec3 spline_sample_at(std::span<const Vec3> ctrl, const SplinePiece& piece, int i, int j, int n) noexcept {
  if (j == 0) return ctrl[0];
  if (j == n - 1) return ctrl[ctrl.size() - 1];
  const int k = static_cast<int>(ctrl.size());
  return horner(piece, spline_sample_u(j, k, n) - static_cast<double>(i));
}

void spline_piece_at_each(const SplinePiece& piece, std::span<const double> s, std::span<Vec3> out) noexcept {
  // horner's arithmetic written out component by component, two samples side by side (the same
  // operations in the same order lane by lane, no contraction: the same bits), its s == 1 case a
  // select. The coefficients are copied first: out may not alias them, which the compiler cannot see.
  using Pair = double __attribute__((vector_size(2 * sizeof(double))));
  const SplinePiece k = piece;
  std::size_t m = 0;
  for (; m + 2 <= s.size(); m += 2) {
    const Pair u = {s[m], s[m + 1]};
    const Pair x = ((k.d.x() * u + k.c.x()) * u + k.b.x()) * u + k.a.x();
    const Pair y = ((k.d.y() * u + k.c.y()) * u + k.b.y()) * u + k.a.y();
    const Pair z = ((k.d.z() * u + k.c.z()) * u + k.b.z()) * u + k.a.z();
    for (int l = 0; l < 2; ++l) {
      const bool end = u[l] == 1.0;
      out[m + static_cast<std::size_t>(l)] = Vec3(end ? k.p1.x() : x[l], end ? k.p1.y() : y[l], end ? k.p1.z() : z[l]);
    }
  }
  for (; m < s.size(); ++m) out[m] = horner(k, s[m]);
}

void spline_sample(std::span<const Vec3> ctrl, double tension, std::span<Vec3> out) noexcept {
  const std::size_t n = out.size();
  const long last = static_cast<long>(ctrl.size()) - 1;
  const double span_u = static_cast<double>(last);
  const double denom = static_cast<double>(n - 1);
  // Piece by piece: build the piece's cubic once, then evaluate its samples with the same
  // parameter, clamping and arithmetic as spline_position (so the same bits).
  std::size_t j = 0;
  while (j < n) {
    const long i = piece_of(sample_u(j, span_u, denom), last);
    const SplinePiece k = spline_piece(ctrl, tension, static_cast<int>(i));
    // The first sample of the next piece: guessed from u_j = j·(K−1)/(n−1), then confirmed with
    // the exact per-sample test (two or three evaluations per piece instead of one per sample).
    std::size_t end = n;
    if (i < last - 1) {
      const double guess = std::ceil(static_cast<double>(i + 1) * denom / span_u);
      end = guess <= static_cast<double>(j + 1) ? j + 1 : std::min(n, static_cast<std::size_t>(guess));
      while (end > j + 1 && piece_of(sample_u(end - 1, span_u, denom), last) > i) --end;
      while (end < n && piece_of(sample_u(end, span_u, denom), last) <= i) ++end;
    }
    const double di = static_cast<double>(i);
    for (std::size_t q = j; q < end; ++q) out[q] = horner(k, sample_u(q, span_u, denom) - di);
    j = end;
  }
  // The ends exactly at the end control points, whatever the rounding of u.
  out[0] = ctrl[0];
  out[n - 1] = ctrl[ctrl.size() - 1];
}

}  // namespace sh
