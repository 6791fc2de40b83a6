#pragma once
// The arithmetic every closest-point search shares (ClosestPointIndex, closest_point_exhaustive,
// Centreline): one ranking function, one finishing function and one pruning rule, so that every
// search returns the same bits. Private to the engine.
#include "steadyhand/engine/closest_point.hpp"

#include "sqrt_pair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace sh::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct SegHit {
  double t;
  double d2;
};

// The one ranking function both searches use, in explicit scalar arithmetic so that its bits do
// not depend on how Eigen or the compiler vectorise it in a given context.
inline SegHit seg_closest(const Vec3& a, const Vec3& b, const Vec3& x) noexcept {
  const double dx = b.x() - a.x(), dy = b.y() - a.y(), dz = b.z() - a.z();
  const double wx = x.x() - a.x(), wy = x.y() - a.y(), wz = x.z() - a.z();
  const double dd = dx * dx + dy * dy + dz * dz;
  double t = 0.0;
  if (dd > 0.0) {
    t = (wx * dx + wy * dy + wz * dz) / dd;
    if (!(t > 0.0)) t = 0.0;
    if (t > 1.0) t = 1.0;
  }
  const double ex = x.x() - (a.x() + t * dx);
  const double ey = x.y() - (a.y() + t * dy);
  const double ez = x.z() - (a.z() + t * dz);
  return {t, ex * ex + ey * ey + ez * ez};
}

// Takes segment i at d² into the best so far (best_d2, best): (d², index) order, the exhaustive
// scan's winner whatever the visiting order.
inline void take_nearer(int i, double d2, double& best_d2, int& best) noexcept {
  if (d2 < best_d2 || (d2 == best_d2 && i < best)) {
    best_d2 = d2;
    best = i;
  }
}

inline double seg_length(const Vec3& a, const Vec3& b) noexcept {
  const double dx = b.x() - a.x(), dy = b.y() - a.y(), dz = b.z() - a.z();
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// cumulative_arc_length's sum from out[from] on: out[j + 1] = out[j] + seg_length(j) for
// j = from … to − 1 (pts holds points to and before). Two segments a step: their squared lengths
// as seg_length computes them, both square roots at once (sqrt_pair), then the
// additions in segment order (the same bits as one by one). The sum is a chain of dependent
// additions; the roots, off that chain, overlap it.
inline void extend_arc_length(std::span<const Vec3> pts, std::span<double> out, std::size_t from,
                              std::size_t to) noexcept {
  std::size_t j = from;
  double sum = out[from];
  for (; j + 2 <= to; j += 2) {
    const Vec3 &a = pts[j], &b = pts[j + 1], &c = pts[j + 2];
    const double ax = b.x() - a.x(), ay = b.y() - a.y(), az = b.z() - a.z();
    const double bx = c.x() - b.x(), by = c.y() - b.y(), bz = c.z() - b.z();
    const auto [la, lb] = sqrt_pair(ax * ax + ay * ay + az * az, bx * bx + by * by + bz * bz);
    sum += la;
    out[j + 1] = sum;
    sum += lb;
    out[j + 2] = sum;
  }
  if (j < to) {
    sum += seg_length(pts[j], pts[j + 1]);
    out[j + 1] = sum;
  }
}

// The full answer for the chosen segment; arc0 is the arc length at its start point.
inline ClosestPoint finish(const Vec3& a, const Vec3& b, int seg, double arc0, const Vec3& x) noexcept {
  const SegHit h = seg_closest(a, b, x);
  const double dx = b.x() - a.x(), dy = b.y() - a.y(), dz = b.z() - a.z();
  const double len = seg_length(a, b);
  ClosestPoint cp;
  cp.segment = seg;
  cp.t = h.t;
  cp.point = Vec3(a.x() + h.t * dx, a.y() + h.t * dy, a.z() + h.t * dz);
  cp.tangent = len > 0.0 ? Vec3(dx / len, dy / len, dz / len) : Vec3::UnitZ();
  cp.distance = std::sqrt(h.d2);
  cp.arc_length = arc0 + h.t * len;
  return cp;
}

// Lower bound of the squared distance from x to anything inside the box.
inline double box_d2(const Vec3& lo, const Vec3& hi, const Vec3& x) noexcept {
  double s = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double e = std::max({lo[a] - x[a], x[a] - hi[a], 0.0});
    s += e * e;
  }
  return s;
}

// A box may be skipped only when its bound exceeds the best d² by more than rounding could
// explain (relative 1e-9 plus 1e-12 mm²: far above the ~1e-13 mm errors of coordinates below
// 1e6 mm), so no segment that could equal or beat the best is ever skipped.
inline double prune_threshold(double best_d2) noexcept { return best_d2 * (1.0 + 1e-9) + 1e-12; }

}  // namespace sh::detail
