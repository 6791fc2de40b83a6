#pragma once
/// The centreline of a walking pathway, sampled only where it is needed.
///
/// The centreline is the polyline through n = segments + 1 samples of a cardinal spline, evenly
/// spaced in its parameter (spline_sample). Every control point walks every tick, so every sample
/// moves every tick; but a tick needs the samples only near the ring. A spline piece is a cubic
/// Bézier curve, which lies in the convex hull of its four Bézier control points, so the box of
/// those points (widened for rounding) bounds every sample of the piece. Segments are grouped by
/// the piece their first sample lies on; a group's box is its piece's box and the group's last
/// sample (the next group's first). A query computes a group's samples only when its box could
/// hold something that matters, and gives the answer the whole polyline gives, bit for bit: a
/// sample computed alone has the bits spline_sample gives it (spline_sample_at).
///
/// The whole centreline (points(), arc_lengths(), length()) is computed on demand, for the
/// renderer, the rules near the ends, and whoever asks. The cache is mutable state behind const
/// accessors: one Centreline must not be used from two threads at once.
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/spline.hpp"

#include <span>
#include <vector>

namespace sh {

/// A run of consecutive centreline segments: segments first_segment … first_segment + count − 1,
/// whose points are points[0 … count] (mm, world).
struct WireRun {
  int first_segment = 0;
  std::span<const Vec3> points;
  /// The squared length of its longest segment (mm²): longest_segment_sq(points). Negative: not
  /// known, and whoever needs it computes it.
  double longest_sq = -1.0;
};

/// The largest squaredNorm() of points[i] − points[i − 1] (mm²), from 0; NaNs are never the
/// largest. 0 for fewer than two points.
double longest_segment_sq(std::span<const Vec3> points) noexcept;

class Centreline {
 public:
  /// Preallocates for a spline of `control_points` (≥ 2) points sampled into `segments` (≥ 1)
  /// segments with `tension`. Call update() before anything else.
  Centreline(int control_points, int segments, double tension);

  /// New control points (control_points of them): recomputes the pieces and their boxes and
  /// forgets every sample. O(control points); no allocation.
  void update(std::span<const Vec3> ctrl) noexcept;

  /// The whole polyline: segments + 1 points, mm (computes the samples not yet computed).
  std::span<const Vec3> points() const noexcept;
  /// Cumulative arc length at each point, mm, summed as cumulative_arc_length sums it.
  std::span<const double> arc_lengths() const noexcept;
  /// Total length, mm: arc_lengths().back().
  double length() const noexcept { return arc_lengths().back(); }

  /// The closest point to x, identical to closest_point_exhaustive(points(), x) in segment, t,
  /// point, tangent and distance; its arc_length is NaN (arc_length_at gives it). `work` counts
  /// the group boxes and segments looked at (at most group_count() and segment_count()).
  /// No allocation.
  ClosestPoint nearest(const Vec3& x, QueryWork* work = nullptr) const noexcept;

  /// The arc length at cp, a closest point of this centreline (segment, t), mm: the bits of
  /// closest_point_exhaustive's arc_length. Computes the whole centreline.
  double arc_length_at(const ClosestPoint& cp) const noexcept;

  /// Whether the arc length at cp is at most `limit` (mm), as arc_length_at(cp) <= limit would
  /// say, computing the whole centreline only when the chord from the first point to cp leaves it
  /// in doubt (the polyline is never shorter than the chord).
  bool arc_length_at_most(const ClosestPoint& cp, double limit) const noexcept;
  /// Whether arc_length_at(cp) >= length() − zone (mm), as that comparison would say, computing the
  /// whole centreline only when the chord from cp to the last point leaves it in doubt.
  bool within_of_end(const ClosestPoint& cp, double zone) const noexcept;

  /// The arc length at cp over the whole length, in [0, 1] (0 without a segment or a length).
  /// Computes the whole centreline.
  double progress_at(const ClosestPoint& cp) const noexcept;

  /// The runs of segments that may come within `radius` (mm) of x, in increasing segment order,
  /// written to `out` (at most run_capacity() of them); returns how many. Every segment that comes
  /// within radius of x is in one, with its longest_sq. Computes the samples of those runs only
  /// (once an update for every query). `work` counts the group boxes looked at (group_count()).
  int runs_near(const Vec3& x, double radius, std::span<WireRun> out, QueryWork* work = nullptr) const noexcept;
  /// The most runs runs_near can return: the number of segment groups.
  int run_capacity() const noexcept { return static_cast<int>(groups_.size()); }

  /// Samples computed since the last update() (each at most once per update).
  int samples_computed() const noexcept { return samples_computed_; }
  /// Number of segment groups: the boxes nearest() may look at.
  int group_count() const noexcept { return static_cast<int>(groups_.size()); }
  int segment_count() const noexcept { return n_ - 1; }

 private:
  struct Group {
    int piece = 0;          // the spline piece of its samples but the last
    int first_segment = 0;  // its segments: first_segment … end_segment − 1
    int end_segment = 0;
    Vec3 lo, hi;  // box of its samples, widened for rounding
  };
  void materialise(int g) const noexcept;
  double group_longest_sq(int g) const noexcept;
  // The margin by which a chord must exceed a limit to decide an arc-length test, mm.
  double chord_margin() const noexcept { return 1e-9 * (1.0 + length_bound_ + max_abs_); }
  void materialise_all() const noexcept;

  int k_ = 0;  // control points
  int n_ = 0;  // samples
  double tension_ = 0.0;
  std::vector<Vec3> ctrl_;
  std::vector<SplinePiece> pieces_;
  std::vector<Vec3> piece_lo_, piece_hi_;  // each piece's box, widened for rounding
  std::vector<Group> groups_;
  std::vector<double> local_s_;  // each sample's parameter on its group's piece
  // A bound on the length of the polyline and the coordinates' size, for the rules' margins.
  double length_bound_ = 0.0;
  double max_abs_ = 0.0;
  mutable std::vector<Vec3> pts_;
  mutable std::vector<double> arc_;
  mutable std::vector<unsigned char> ready_;  // per group: its samples are computed
  mutable std::vector<double> longest_sq_;    // per group: its longest segment (WireRun), -1 until computed
  mutable std::vector<double> lb_;            // nearest()'s scratch: each group box's bound (mm²)
  mutable bool all_ready_ = false;
  mutable bool arc_ready_ = false;
  mutable int samples_computed_ = 0;
};

}  // namespace sh
