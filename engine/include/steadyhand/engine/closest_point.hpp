#pragma once
/// Closest point on a polyline centreline: the paper's exhaustive search over all segments, and
/// a pruned search (AABB tree over runs of consecutive segments) that returns the identical answer.
///
/// Both searches rank segment i by the squared distance d²_i from x to segment_closest(P_i, P_{i+1},
/// x), computed by the same function, and pick the smallest d²; at equal d² the LOWEST segment
/// index wins. The tree only skips segments whose distance provably exceeds the best found (with
/// a safety margin for rounding), so it returns the same segment, t and point bit for bit.
#include "steadyhand/constraints/types.hpp"

#include <span>
#include <vector>

namespace sh {

/// The closest point of a centreline to a query point.
struct ClosestPoint {
  /// Segment index i: the point lies on P_i P_{i+1}. −1 when the polyline had < 2 points.
  int segment = -1;
  /// Position along the segment, in [0, 1].
  double t = 0.0;
  /// The closest point, mm (world).
  Vec3 point = Vec3::Zero();
  /// Unit direction of the segment P_i → P_{i+1} (+z for a zero-length segment), as the searches
  /// return it. In a session's TickOutput it is the pathway's tangent in its tangent mode
  /// (Pathway::tangent_at): the segment's direction, or the spline's own tangent at the point.
  Vec3 tangent = Vec3::UnitZ();
  /// Distance from the query point, mm.
  double distance = 0.0;
  /// Arc length from P_0 to the point along the polyline, mm.
  double arc_length = 0.0;
};

/// The work of one ClosestPointIndex::query, item by item (tick_work.hpp bounds it).
struct QueryWork {
  /// Boxes of the tree whose distance to the query point was computed.
  int boxes = 0;
  /// Segments whose distance to the query point was computed (a leaf counts all its lanes).
  int segments = 0;
};

/// Writes the cumulative arc lengths, mm: out[0] = 0, out[j+1] = out[j] + ‖P_{j+1} − P_j‖
/// (the summation order every function of this header uses). out.size() == pts.size().
void cumulative_arc_length(std::span<const Vec3> pts, std::span<double> out) noexcept;

/// The paper's search: every segment of the polyline pts (≥ 2 points) in index order.
ClosestPoint closest_point_exhaustive(std::span<const Vec3> pts, const Vec3& x) noexcept;

/// An AABB tree over a polyline for fast closest-point queries with the exhaustive answer.
/// Leaves hold kLeafSegments consecutive segments (consecutive segments of a curve are close in
/// space, so a balanced tree over index ranges is a good hierarchy and rebuilds in O(n)).
class ClosestPointIndex {
 public:
  static constexpr int kLeafSegments = 16;

  /// Preallocates for polylines of up to max_points points (≥ 2).
  explicit ClosestPointIndex(int max_points);

  /// Copies pts (2 ≤ size ≤ max_points, else the index becomes empty) and rebuilds the boxes and
  /// arc lengths. No allocation.
  void rebuild(std::span<const Vec3> pts) noexcept;
  /// In-place update without the copy: write the n points into storage(n) (empty when n is out
  /// of 2..max_points), then call rebuild_stored(n). Same result as rebuild(). No allocation.
  std::span<Vec3> storage(std::size_t n) noexcept;
  void rebuild_stored(std::size_t n) noexcept;

  /// The same result as closest_point_exhaustive(points(), x), bit for bit. `hint` (a segment,
  /// e.g. the previous answer's; ignored when out of range) is searched first so that the bound
  /// is tight from the start; it never changes the result. No allocation. When `work` is given,
  /// the query adds what it did to it: at most max_query_work().
  ClosestPoint query(const Vec3& x, int hint = -1, QueryWork* work = nullptr) const noexcept;

  /// The most work one query can do over the current polyline: every box and every leaf lane, and
  /// the hint's three segments.
  QueryWork max_query_work() const noexcept;

  std::span<const Vec3> points() const noexcept { return {pts_.data(), static_cast<std::size_t>(n_points_)}; }
  /// Cumulative arc lengths of points(), mm (see cumulative_arc_length).
  std::span<const double> arc_lengths() const noexcept { return {arc_.data(), static_cast<std::size_t>(n_points_)}; }

 private:
  struct Box {
    Vec3 lo, hi;
  };
  int max_points_;
  int n_points_ = 0;
  int n_leaves_ = 0;
  int leaf_base_ = 1;  // index of the first leaf node in the implicit tree (a power of two)
  std::vector<Vec3> pts_;
  // Per leaf, component by component: start (3), direction (3), squared length of each segment.
  static constexpr int kSegStride = 7;
  std::vector<double> seg_;
  std::vector<double> arc_;
  std::vector<Box> nodes_;  // implicit binary tree: node k has children 2k, 2k+1; root 1
};

}  // namespace sh
