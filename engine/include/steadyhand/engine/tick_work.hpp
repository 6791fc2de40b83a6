#pragma once
/// The work of one session tick, counted item by item, and its bound.
///
/// A tick's time grows with a few counts: the control points the wire's random walk moves (and
/// the state hash reads), the centreline points sampled on the spline (only near the ring: see
/// centreline.hpp), and what the closest-point query and the collider's broad- and narrowphase look
/// at. Each count has a bound set by the pathway's size alone (the narrowphase's by a constant cap),
/// so the pathway limits of pathway_spec.hpp bound the work of every tick of every accepted
/// pathway. The session reports each tick's counts (TickOutput::work); tests check them against
/// max_tick_work as counts, and `bench_session` times a pathway that reaches the bound (the
/// figure is in docs/performance.md).
#include "steadyhand/engine/closest_point.hpp"
#include "steadyhand/engine/collision_settings.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

namespace sh {

/// What one tick did, item by item.
struct TickWork {
  /// Control points moved by the random walk and read by the state hash.
  int control_points = 0;
  /// Centreline points sampled on the spline this tick (the lazy centreline computes each at most once).
  int samples = 0;
  /// The closest-point query's and the collider's run search's group boxes, and the query's segments.
  QueryWork query;
  /// Centreline points the collider's broadphase looked at.
  int broadphase_points = 0;
  /// Wire segments the collider tested against the ring's chord tree.
  int tested_segments = 0;
  /// Chord–segment pairs given to Bullet's narrowphase.
  int narrowphase_pairs = 0;

  /// True when every count is at most the same count of `bound`.
  bool within(const TickWork& bound) const noexcept;
};

/// The most work any tick can do for a pathway of `control_points` control points sampled into
/// `segments` segments, and a ring of `chord_count` chords (each ≥ 0): what the walk, the sampling
/// and the index always do, every group box of the lazy centreline and every segment for the query, every point for the
/// broadphase, and kMaxTestedSegments segments of chord_count pairs each for the narrowphase. It
/// grows with every argument. The pathway limits (kMaxPathwayPoints, kMaxPathwaySegments) and the
/// chord limit (kMaxChordCount) bound it for every session there can be.
TickWork max_tick_work(int control_points, int segments, int chord_count) noexcept;

/// A pathway that makes a ring of `ring`'s shape at the origin, its axis along z, do the most
/// work a tick can: a wire folded onto one point inside the ring's tube (on its core circle,
/// midway along a chord). Its `control_points` control points (≥ 4) all stand still there, so its
/// `segments` segments all have length 0 there and are all as near as the nearest: the query
/// samples and ranks every segment, the broadphase looks at every point, and the collider tests
/// segments up to its cap. For tests and benchmarks of the bound.
PathwaySpec folded_pathway(int control_points, int segments, const CollisionSettings& ring = {});

}  // namespace sh
