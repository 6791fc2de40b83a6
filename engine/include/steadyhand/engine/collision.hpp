#pragma once
/// Bullet ring–wire collision: the ring (a torus of capsule chords) against the wire (a tube of
/// one capsule per centreline segment). Units: mm, rad.
#include <memory>
#include <span>

#include <steadyhand/constraints/types.hpp>
#include <steadyhand/engine/centreline.hpp>
#include <steadyhand/engine/collision_settings.hpp>

namespace sh {

/// Closest approach of ring and wire surfaces, all in the world frame.
struct ContactResult {
  /// True when the surfaces touch or overlap (signed distance ≤ 0).
  bool contact = false;
  /// True when no point pair is closer than CollisionSettings::max_separation; the points,
  /// normal and segment are then meaningless (zero, segment −1) and separation = max_separation.
  bool beyond_range = true;
  /// Minimum surface distance (mm) ≥ 0; 0 in contact; capped at max_separation.
  double separation = 0.0;
  /// Overlap depth (mm) ≥ 0, 0 unless in contact: r_tube + r_wire − (distance between the two
  /// swept cores: the ring's major circle and the wire centreline). Up to the wire radius this is
  /// the depth of the ring surface inside the wire tube; it keeps growing when the wire
  /// centreline enters the ring's tube.
  double penetration = 0.0;
  /// Closest point on the ring surface (mm, world). In contact: the ring point deepest in the wire.
  Vec3 point_on_ring = Vec3::Zero();
  /// Closest point on the wire surface (mm, world).
  Vec3 point_on_wire = Vec3::Zero();
  /// Unit normal from the wire to the ring (world): point_on_ring = point_on_wire + normal × d,
  /// d = separation − penetration.
  Vec3 normal = Vec3::Zero();
  /// Index i of the wire segment [centreline[i], centreline[i+1]] holding point_on_wire; −1 beyond range.
  int segment = -1;
  /// Index of the ring chord capsule holding point_on_ring; −1 beyond range.
  int chord = -1;
};

/// Most wire segments one query re-poses and tests against the ring's chord tree (each then
/// gives at most chord_count pairs to Bullet's narrowphase). A wire coiled within reach of the
/// ring all round could otherwise have every segment tested; the query then stops here, with the
/// closest pair found so far (the candidate with the smallest lower bound is tested first), and
/// says so in CollisionQueryStats::truncated. The built-in pathways test at most 18 (tested), so
/// the cap changes none of their results.
inline constexpr int kMaxTestedSegments = 64;

/// Most chords a ring may have (CollisionSettings::chord_count): 64 chords are within 0.005 mm of
/// the torus. With kMaxTestedSegments it bounds the narrowphase pairs of a query.
inline constexpr int kMaxChordCount = 64;

/// Work done by the last query, for profiling and tests.
struct CollisionQueryStats {
  /// Centreline points the broadphase pass looked at (every point of the runs it was given): ≤ segments.
  int broadphase_points = 0;
  /// Wire segments whose lower bound put them within range.
  int candidate_segments = 0;
  /// Segments whose capsule was re-posed and tested against the ring's chord tree: ≤ kMaxTestedSegments.
  int tested_segments = 0;
  /// Chord–segment capsule pairs handed to Bullet's narrowphase: ≤ chord_count per tested segment.
  int narrowphase_pairs = 0;
  /// Exact chord–segment core distances the narrowphase computed to spare Bullet a pair (with the
  /// exact prefilter); the chords' lower bounds spare the others.
  int core_distances = 0;
  /// The query stopped at kMaxTestedSegments with segments left to test.
  bool truncated = false;
};

/// Ring–wire collider. Per-tick calls are noexcept, allocation-free and deterministic: the answer
/// depends only on the latest centreline and the ring pose (no history is carried between
/// queries). Not thread-safe; one instance per session.
class RingWireCollider {
 public:
  /// Builds the Bullet shapes. Throws InputError for invalid settings.
  RingWireCollider(const CollisionSettings& settings, std::span<const Vec3> centreline);
  ~RingWireCollider();
  RingWireCollider(const RingWireCollider&) = delete;
  RingWireCollider& operator=(const RingWireCollider&) = delete;
  RingWireCollider(RingWireCollider&&) noexcept;
  RingWireCollider& operator=(RingWireCollider&&) noexcept;

  /// Replaces the wire centreline (N+1 points in mm, world, N segments). Returns false (and keeps
  /// only the first capacity() segments) when N exceeds capacity(), or when fewer than 2 points
  /// are given (the wire is then empty and every query is beyond range).
  bool update_wire(std::span<const Vec3> centreline) noexcept;

  /// Closest approach between the ring at `ring` (tool→world; the quaternion need not be exactly
  /// unit, it is normalised) and the current wire.
  ContactResult query(const Pose& ring) noexcept;

  /// update_wire(centreline) then query(ring).
  ContactResult step(std::span<const Vec3> centreline, const Pose& ring) noexcept;

  /// The same answer as query(ring) over a wire of which only `runs` are given: runs of segments in
  /// increasing segment order (their indices as in the whole wire, below capacity()) that hold
  /// every segment within reach() of the ring's centre, such as Centreline::runs_near gives. The
  /// stored wire is neither used nor changed. `hint`, a segment likely near the ring (the session
  /// gives the centreline's closest to the ring's centre), only narrows the search: the answer is
  /// the same for every hint. A run's longest_sq, when known (>= 0), is taken as given.
  ContactResult query(std::span<const WireRun> runs, const Pose& ring, int hint = -1) noexcept;

  /// Whether a query bounds its answer, skips the segments beyond the ring plane's slab, and skips
  /// chord–segment pairs by their exact core distance before Bullet sees them (on by default). The
  /// answer is the same either way, bit for bit; off, every segment near the ring is bounded and
  /// every pair the chord tree yields goes to Bullet, for tests and benchmarks that compare.
  void set_exact_prefilter(bool on) noexcept;

  /// The distance from the ring's centre beyond which no wire segment can matter, mm: the chord
  /// polygon's circumradius plus max_separation, the tube and the wire radius.
  double reach() const noexcept;

  /// Work done by the last query().
  CollisionQueryStats last_query_stats() const noexcept;
  /// Settings in use.
  const CollisionSettings& settings() const noexcept;
  /// Maximum number of wire segments accepted.
  int capacity() const noexcept;
  /// Current number of wire segments.
  int segment_count() const noexcept;
  /// Distance bound (mm) between the capsule ring and the true torus surface.
  double ring_deviation_bound() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sh
