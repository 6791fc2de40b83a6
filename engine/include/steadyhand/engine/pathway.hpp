#pragma once
/// The game's moving pathway: a wire whose centreline is a cardinal spline through control points
/// that random-walk inside boxes around their rest positions.
///
/// A pathway is specified by a TOML file (see pathway_spec.hpp for the parser):
///
///     name     = "S-curve"          # required, non-empty string
///     tension  = 0.0                # optional, 0 ≤ tension < 1 (0 = Catmull–Rom), default 0
///     segments = 240                # optional integer in [1, 100000]: centreline segments
///     tangent  = "spline"           # optional, "spline" (default) or "segment": see tangent_at
///     points   = [[x, y, z], ...]   # required: ≥ 4 rest control points, mm, finite
///     [walk]                        # optional table, every key optional
///     speed_mm_s = 20.0             # control-point speed, mm/s, ≥ 0
///     bound_mm   = 15.0             # each point stays in the box ±bound_mm (per axis) around
///                                   # its rest position, mm, ≥ 0
///     turn_rate  = 1.0              # direction diffusion, rad/√s, ≥ 0: the walk direction's
///                                   # autocorrelation decays as exp(−turn_rate²·t)
///     seed       = 1                # integer ≥ 0
///
/// Each tick: step(dt) moves every control point (BoundedWalk), resamples the spline into
/// `segments` segments (segments + 1 points, evenly spaced in the spline parameter; ends padded by
/// reflection, see spline.hpp), recomputes cumulative arc lengths and rebuilds the closest-point
/// index. Nothing in step() or the accessors allocates.
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/pathway_spec.hpp"
#include "steadyhand/engine/walk.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace sh {

class Pathway {
 public:
  /// Validates spec (InputError with pathway_spec_error's message when invalid),
  /// preallocates everything and samples the rest-pose centreline.
  explicit Pathway(PathwaySpec spec);

  /// Advances the walk by dt seconds and updates the centreline. No allocation.
  void step(double dt) noexcept;

  const PathwaySpec& spec() const noexcept { return spec_; }
  /// Current control points, mm.
  std::span<const Vec3> control_points() const noexcept { return walk_.points(); }
  /// The walk's state (offsets, directions, generators, time).
  const WalkState& walk_state() const noexcept { return walk_.state(); }
  /// Simulated time since construction, s.
  double time() const noexcept { return walk_.state().time_s; }

  /// The centreline polyline: segments + 1 points, mm.
  std::span<const Vec3> centreline_points() const noexcept { return index_.points(); }
  /// Cumulative arc length at each centreline point, mm (first 0, last == length()).
  std::span<const double> arc_lengths() const noexcept { return index_.arc_lengths(); }
  /// Total centreline length, mm.
  double length() const noexcept { return index_.arc_lengths().back(); }

  /// The closest centreline point to x (mm): identical to closest_point_exhaustive over
  /// centreline_points(), found through the AABB tree; `hint` as in ClosestPointIndex::query.
  /// Its tangent is the SEGMENT's direction whatever the mode; tangent_at gives the mode's.
  ClosestPoint closest_point(const Vec3& x, int hint = -1, QueryWork* work = nullptr) const noexcept {
    return index_.query(x, hint, work);
  }
  /// The most work closest_point can do over the current centreline.
  QueryWork max_query_work() const noexcept { return index_.max_query_work(); }

  /// The unit tangent of the pathway at cp (a closest point of the current centreline), in the
  /// spec's tangent mode:
  /// - Segment: cp.tangent, the direction of the polyline segment P_i → P_{i+1};
  /// - Spline: the cardinal spline's own tangent dP/du / ‖dP/du‖ over the current (walked)
  ///   control points with the spec's tension, at u = (cp.segment + cp.t)·(K − 1)/segments, the
  ///   spline parameter of the point (the centreline samples are evenly spaced in u). It points
  ///   the same way as the segment (increasing u) and is continuous across the vertices: both
  ///   sides of a vertex give the same u. Falls back to cp.tangent when ‖dP/du‖ is about 0
  ///   (coincident control points) or cp has no segment.
  /// No allocation.
  Vec3 tangent_at(const ClosestPoint& cp) const noexcept;

  /// A 64-bit digest of the whole mutable state (control-point offsets and directions bit
  /// patterns, generator states, time), by our own mixing: equal states give equal hashes.
  std::uint64_t state_hash() const noexcept;

 private:
  void update_centreline() noexcept;

  PathwaySpec spec_;
  BoundedWalk walk_;
  ClosestPointIndex index_;
};

}  // namespace sh
