#include "steadyhand/engine/closest_point.hpp"

#include "segment_math.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace sh {

namespace {
using namespace detail;

// seg_closest's d² for the kLeafSegments segments of one leaf, from their precomputed start,
// direction and squared length stored component by component. The same operations in the same
// order as seg_closest (its branches become selects), so the same bits; the fixed-length loop
// over independent lanes lets the compiler use SIMD without reordering any arithmetic.
inline void leaf_d2(const double* g, const Vec3& x, double* out) noexcept {
  constexpr int n = ClosestPointIndex::kLeafSegments;
  const double x0 = x.x(), x1 = x.y(), x2 = x.z();
  for (int k = 0; k < n; ++k) {
    const double ax = g[k], ay = g[n + k], az = g[2 * n + k];
    const double dx = g[3 * n + k], dy = g[4 * n + k], dz = g[5 * n + k], dd = g[6 * n + k];
    const double wx = x0 - ax, wy = x1 - ay, wz = x2 - az;
    double t = (wx * dx + wy * dy + wz * dz) / dd;
    t = dd > 0.0 ? t : 0.0;
    t = t > 0.0 ? t : 0.0;
    t = t > 1.0 ? 1.0 : t;
    const double ex = x0 - (ax + t * dx);
    const double ey = x1 - (ay + t * dy);
    const double ez = x2 - (az + t * dz);
    out[k] = ex * ex + ey * ey + ez * ez;
  }
}

}  // namespace

void cumulative_arc_length(std::span<const Vec3> pts, std::span<double> out) noexcept {
  if (pts.empty()) return;
  out[0] = 0.0;
  extend_arc_length(pts, out, 0, pts.size() - 1);
}

ClosestPoint closest_point_exhaustive(std::span<const Vec3> pts, const Vec3& x) noexcept {
  if (pts.size() < 2) return {};
  const int nseg = static_cast<int>(pts.size()) - 1;
  int best = 0;
  double best_d2 = seg_closest(pts[0], pts[1], x).d2;
  for (int i = 1; i < nseg; ++i) {
    const double d2 = seg_closest(pts[static_cast<std::size_t>(i)], pts[static_cast<std::size_t>(i) + 1], x).d2;
    // Strict: at equal distance the lower index stays.
    if (d2 < best_d2) {
      best_d2 = d2;
      best = i;
    }
  }
  double arc0 = 0.0;
  for (int j = 0; j < best; ++j)
    arc0 += seg_length(pts[static_cast<std::size_t>(j)], pts[static_cast<std::size_t>(j) + 1]);
  const auto b = static_cast<std::size_t>(best);
  return finish(pts[b], pts[b + 1], best, arc0, x);
}

ClosestPointIndex::ClosestPointIndex(int max_points) : max_points_(std::max(max_points, 2)) {
  const int max_leaves = (max_points_ - 1 + kLeafSegments - 1) / kLeafSegments;
  int base = 1;
  while (base < max_leaves) base *= 2;
  pts_.resize(static_cast<std::size_t>(max_points_));
  seg_.resize(static_cast<std::size_t>(kSegStride * kLeafSegments * max_leaves));
  arc_.resize(static_cast<std::size_t>(max_points_));
  nodes_.resize(static_cast<std::size_t>(2 * base));
}

void ClosestPointIndex::rebuild(std::span<const Vec3> pts) noexcept {
  const std::span<Vec3> dst = storage(pts.size());  // empty when the size is out of range
  if (!dst.empty()) std::copy(pts.begin(), pts.end(), dst.begin());
  rebuild_stored(pts.size());
}

std::span<Vec3> ClosestPointIndex::storage(std::size_t n) noexcept {
  if (n < 2 || n > static_cast<std::size_t>(max_points_)) return {};
  return {pts_.data(), n};
}

void ClosestPointIndex::rebuild_stored(std::size_t n) noexcept {
  if (n < 2 || n > static_cast<std::size_t>(max_points_)) {
    n_points_ = 0;
    n_leaves_ = 0;
    return;
  }
  n_points_ = static_cast<int>(n);
  const int nseg = n_points_ - 1;
  n_leaves_ = (nseg + kLeafSegments - 1) / kLeafSegments;
  leaf_base_ = 1;
  while (leaf_base_ < n_leaves_) leaf_base_ *= 2;
  // One pass per leaf over its segments: the leaf's SIMD lanes (leaf-major, then component, then
  // segment: 7 runs of kLeafSegments doubles), the arc lengths and the leaf's box. The arc length
  // adds sqrt(dd) with dd summed as seg_length sums it, so the bits are those of
  // cumulative_arc_length; the unused lanes of the last leaf are zeros and are never ranked.
  constexpr int n16 = kLeafSegments;
  const Vec3 empty_lo = Vec3::Constant(kInf), empty_hi = Vec3::Constant(-kInf);
  arc_[0] = 0.0;
  double arc = 0.0;
  for (int l = 0; l < n_leaves_; ++l) {
    double* g = &seg_[static_cast<std::size_t>(kSegStride * n16 * l)];
    const int first = l * n16;
    const int count = std::min(n16, nseg - first);
    double lx = kInf, ly = kInf, lz = kInf, hx = -kInf, hy = -kInf, hz = -kInf;
    double len[n16];
    for (int k = 0; k < count; ++k) {
      const Vec3& a = pts_[static_cast<std::size_t>(first + k)];
      const Vec3& b = pts_[static_cast<std::size_t>(first + k) + 1];
      const double ax = a.x(), ay = a.y(), az = a.z();
      const double dx = b.x() - ax, dy = b.y() - ay, dz = b.z() - az;
      const double dd = dx * dx + dy * dy + dz * dz;
      g[k] = ax;
      g[n16 + k] = ay;
      g[2 * n16 + k] = az;
      g[3 * n16 + k] = dx;
      g[4 * n16 + k] = dy;
      g[5 * n16 + k] = dz;
      g[6 * n16 + k] = dd;
      lx = std::min(lx, ax), ly = std::min(ly, ay), lz = std::min(lz, az);
      hx = std::max(hx, ax), hy = std::max(hy, ay), hz = std::max(hz, az);
    }
    // The square roots apart from the running sum, so they are independent (and vectorise).
    for (int k = 0; k < count; ++k) len[k] = std::sqrt(g[6 * n16 + k]);
    for (int k = 0; k < count; ++k) {
      arc += len[k];
      arc_[static_cast<std::size_t>(first + k) + 1] = arc;
    }
    for (int k = count; k < n16; ++k)
      for (int c = 0; c < kSegStride; ++c) g[c * n16 + k] = 0.0;
    // The box also holds the leaf's last point (the end of its last segment).
    const Vec3& e = pts_[static_cast<std::size_t>(first + count)];
    Box& box = nodes_[static_cast<std::size_t>(leaf_base_ + l)];
    box.lo = Vec3(std::min(lx, e.x()), std::min(ly, e.y()), std::min(lz, e.z()));
    box.hi = Vec3(std::max(hx, e.x()), std::max(hy, e.y()), std::max(hz, e.z()));
  }
  for (int l = n_leaves_; l < leaf_base_; ++l) {
    Box& box = nodes_[static_cast<std::size_t>(leaf_base_ + l)];
    box.lo = empty_lo;
    box.hi = empty_hi;
  }
  for (int k = leaf_base_ - 1; k >= 1; --k) {
    const Box& l = nodes_[static_cast<std::size_t>(2 * k)];
    const Box& r = nodes_[static_cast<std::size_t>(2 * k + 1)];
    nodes_[static_cast<std::size_t>(k)] = {l.lo.cwiseMin(r.lo), l.hi.cwiseMax(r.hi)};
  }
}

QueryWork ClosestPointIndex::max_query_work() const noexcept {
  if (n_points_ < 2) return {};
  return {2 * leaf_base_ - 1, 3 + kLeafSegments * n_leaves_};
}

ClosestPoint ClosestPointIndex::query(const Vec3& x, int hint, QueryWork* work) const noexcept {
  if (n_points_ < 2) return {};
  const int nseg = n_points_ - 1;
  // The pruning argument needs finite distances; a non-finite query takes the plain path.
  if (!x.allFinite()) {
    if (work != nullptr) work->segments += nseg;
    return closest_point_exhaustive(points(), x);
  }
  int boxes = 1;
  int segments = 0;
  int best = std::numeric_limits<int>::max();
  double best_d2 = kInf;
  auto take = [&](int i, double d2) noexcept { take_nearer(i, d2, best_d2, best); };
  if (hint >= 0 && hint < nseg) {
    // The hint's neighbours too: the answer usually moves by at most one segment per tick.
    for (int i = std::max(hint - 1, 0); i <= std::min(hint + 1, nseg - 1); ++i) {
      const auto u = static_cast<std::size_t>(i);
      take(i, seg_closest(pts_[u], pts_[u + 1], x).d2);
      ++segments;
    }
  }

  struct Entry {
    int node;
    double lb2;
  };
  std::array<Entry, 128> stack;
  int top = 0;
  stack[top++] = {1, box_d2(nodes_[1].lo, nodes_[1].hi, x)};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.lb2 > prune_threshold(best_d2)) continue;
    if (e.node >= leaf_base_) {
      const int leaf = e.node - leaf_base_;
      const int first = leaf * kLeafSegments;
      const int end = std::min(first + kLeafSegments, nseg);
      std::array<double, kLeafSegments> d2;
      leaf_d2(&seg_[static_cast<std::size_t>(kSegStride * kLeafSegments * leaf)], x, d2.data());
      segments += kLeafSegments;
      for (int i = first; i < end; ++i) take(i, d2[static_cast<std::size_t>(i - first)]);
      continue;
    }
    const int c0 = 2 * e.node, c1 = c0 + 1;
    const double b0 = box_d2(nodes_[static_cast<std::size_t>(c0)].lo, nodes_[static_cast<std::size_t>(c0)].hi, x);
    const double b1 = box_d2(nodes_[static_cast<std::size_t>(c1)].lo, nodes_[static_cast<std::size_t>(c1)].hi, x);
    boxes += 2;
    // Nearer child on top of the stack, so it is searched first and tightens the bound.
    if (b0 <= b1) {
      stack[top++] = {c1, b1};
      stack[top++] = {c0, b0};
    } else {
      stack[top++] = {c0, b0};
      stack[top++] = {c1, b1};
    }
  }
  if (work != nullptr) {
    work->boxes += boxes;
    work->segments += segments;
  }
  const auto b = static_cast<std::size_t>(best);
  return finish(pts_[b], pts_[b + 1], best, arc_[b], x);
}

}  // namespace sh
