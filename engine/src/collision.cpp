#include "steadyhand/engine/collision.hpp"
#include "steadyhand/base/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "steadyhand/base/simd_build.hpp"
#include "steadyhand/base/simd_intrinsics.hpp"
#include "steadyhand/engine/ring_geometry.hpp"

// Bullet's headers are not warning-clean under -Wall -Wextra -Wpedantic.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#pragma GCC diagnostic ignored "-Wunused-variable"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#include <BulletCollision/BroadphaseCollision/btCollisionAlgorithm.h>
#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletCollision/CollisionDispatch/btCollisionObjectWrapper.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#pragma GCC diagnostic pop

namespace sh {
namespace {

btVector3 to_bt(const Vec3& v) noexcept { return btVector3(v.x(), v.y(), v.z()); }
Vec3 to_vec(const btVector3& v) noexcept { return Vec3(v.x(), v.y(), v.z()); }

/// Transform placing a Z-capsule's core on segment [a, b]; returns the half length (mm).
double capsule_transform(const Vec3& a, const Vec3& b, btTransform& tf) noexcept {
  const Vec3 d = b - a;
  const double len = d.norm();
  const Vec3 axis = len > 0.0 ? Vec3(d / len) : Vec3::UnitZ();
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 u = helper.cross(axis).normalized();
  const Vec3 v = axis.cross(u);
  tf.setBasis(btMatrix3x3(u.x(), v.x(), axis.x(), u.y(), v.y(), axis.y(), u.z(), v.z(), axis.z()));
  tf.setOrigin(to_bt(0.5 * (a + b)));
  return 0.5 * len;
}

// The squared least |z| over segment [a, b] (ring frame): its distance to the ring plane, squared
// (0 when it touches or crosses the plane).
double plane_gap_sq(const Vec3& a, const Vec3& b) noexcept {
  const double za = a.z();
  const double zb = b.z();
  const double dz = (za > 0.0) == (zb > 0.0) && za != 0.0 && zb != 0.0 ? std::min(std::abs(za), std::abs(zb)) : 0.0;
  return dz * dz;
}

// Squared lower bound (mm²) on the distance from segment [a, b] (ring frame) to any point of
// the chord polygon, which lies in the plane z = 0 within the annulus r_in ≤ ρ ≤ r_out. For y on
// the segment and x on the polygon, |y − x|² ≥ (ρ(y) − |x|)² + z(y)², and the segment's ρ and z
// ranges bound each term from below. Tight enough to prune all but the segments nearest the
// ring plane when the ring is threaded, where every chord is equally near and must be tested.
// Squared, so that at most one square root is taken per segment: this runs for every segment
// near the ring.
//
// A bound at or above `enough` is all its caller needs to know: when the plane term alone reaches
// it, that term is returned without the in-plane one (whose sum with it would be no smaller: it
// is finite and ≥ 0 when ra2 and rb2 are finite). Near a threaded ring most segments lie well off
// its plane, and this skips their square root.
double core_lower_bound_sq(const Vec3& a, const Vec3& b, double r_in, double r_out, double enough) noexcept {
  const double ra2 = a.x() * a.x() + a.y() * a.y();
  const double rb2 = b.x() * b.x() + b.y() * b.y();
  const double plane = plane_gap_sq(a, b);
  if (plane >= enough && std::isfinite(ra2) && std::isfinite(rb2)) return plane;
  const double rho_max2 = std::max(ra2, rb2);
  double gap = 0.0;
  if (rho_max2 < r_in * r_in) {
    gap = r_in - std::sqrt(rho_max2);
  } else {
    // Squared distance from the ring axis to the projected segment.
    const double ex = b.x() - a.x();
    const double ey = b.y() - a.y();
    const double ee = ex * ex + ey * ey;
    const double t = ee > 0.0 ? std::clamp(-(a.x() * ex + a.y() * ey) / ee, 0.0, 1.0) : 0.0;
    const double px = a.x() + t * ex;
    const double py = a.y() + t * ey;
    const double rho_min2 = px * px + py * py;
    if (rho_min2 > r_out * r_out) gap = std::sqrt(rho_min2) - r_out;
  }
  return gap * gap + plane;
}

// A segment [p, p + d] with |d|² and its reciprocal, for segment_distance_sq.
struct SegmentProbe {
  Vec3 p, d;
  double dd = 0.0, inv_dd = 0.0;
  SegmentProbe() = default;
  SegmentProbe(const Vec3& a, const Vec3& b) noexcept : p(a), d(b - a), dd(d.squaredNorm()) {
    inv_dd = dd > 0.0 ? 1.0 / dd : 0.0;
  }
};

// Squared distance between a chord core (|d| > 0) and a wire segment (mm²): the closest points'
// parameters, clamped in turn (Ericson, Real-Time Collision Detection, 5.1.9), which holds for
// parallel and zero-length wire segments too. Accurate to a few ulps of the coordinates, far
// below the 1e-6 mm margin the collider gives it.
double segment_distance_sq(const SegmentProbe& chord, const SegmentProbe& wire) noexcept {
  const Vec3 r = chord.p - wire.p;
  const double c = chord.d.dot(r);
  double s = 0.0, t = 0.0;
  if (wire.dd <= 0.0) {
    s = std::clamp(-c * chord.inv_dd, 0.0, 1.0);
  } else {
    const double f = wire.d.dot(r), b = chord.d.dot(wire.d);
    const double denom = chord.dd * wire.dd - b * b;
    s = denom > 0.0 ? std::clamp((b * f - c * wire.dd) / denom, 0.0, 1.0) : 0.0;
    t = (b * s + f) * wire.inv_dd;
    if (t < 0.0) {
      t = 0.0;
      s = std::clamp(-c * chord.inv_dd, 0.0, 1.0);
    } else if (t > 1.0) {
      t = 1.0;
      s = std::clamp((b - c) * chord.inv_dd, 0.0, 1.0);
    }
  }
  return (r + s * chord.d - t * wire.d).squaredNorm();
}

// What a lower bound must exceed a distance by to prove the computed exact distance exceeds it
// too (mm): far above the rounding of either at these sizes (below 1e-13 mm).
constexpr double kBoundSlack = 1e-9;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The squared bound a lower bound must exceed to prove a computed distance to exceed d (mm,
// d ≥ 0): computed once for the chords a d is tested against.
double exceeding_sq(double d) noexcept {
  const double m = d + kBoundSlack;
  return m * m;
}

/// Keeps the closest point Bullet reports for one chord–segment pair (Bullet gives at most one
/// for two capsules) instead of storing it in a persistent manifold, so no history is kept.
class ClosestPointResult final : public btManifoldResult {
 public:
  ClosestPointResult(const btCollisionObjectWrapper* w0, const btCollisionObjectWrapper* w1, double threshold) noexcept
      : btManifoldResult(w0, w1) {
    m_closestPointDistanceThreshold = threshold;
  }
  void addContactPoint(const btVector3& normal_on_b, const btVector3& point_on_b, btScalar distance) override {
    if (!found || distance < this->distance) {
      found = true;
      this->distance = distance;
      normal = normal_on_b;
      point = point_on_b;
    }
  }
  bool found = false;
  double distance = 0.0;
  btVector3 normal{0.0, 0.0, 0.0};
  btVector3 point{0.0, 0.0, 0.0};
};

/// Collects the chord indices whose tree leaves overlap a query box, into preallocated storage.
struct ChordCollector final : btDbvt::ICollide {
  using btDbvt::ICollide::Process;
  explicit ChordCollector(int* out) noexcept : hits(out) {}
  void Process(const btDbvtNode* leaf) override { hits[count++] = leaf->dataAsInt; }
  int* hits;
  int count = 0;
};

struct Candidate {
  Vec3 a;           // segment start, ring frame (mm)
  Vec3 b;           // segment end, ring frame (mm)
  double bound_sq;  // squared lower bound on the core distance to the chord polygon (mm²)
  int segment;
};

btDefaultCollisionConstructionInfo small_pools() {
  // One algorithm and no Bullet-owned manifold are ever used: keep Bullet's pools tiny.
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 4;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 4;
  return info;
}

void validate(const CollisionSettings& s) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("CollisionSettings: ") + what);
  };
  need(std::isfinite(s.ring_inner_radius) && s.ring_inner_radius > 0.0, "ring_inner_radius must be > 0");
  need(std::isfinite(s.ring_tube_radius) && s.ring_tube_radius > 0.0, "ring_tube_radius must be > 0");
  need(std::isfinite(s.wire_radius) && s.wire_radius > 0.0, "wire_radius must be > 0");
  need(std::isfinite(s.max_separation) && s.max_separation > 0.0, "max_separation must be > 0");
  static_assert(kMaxChordCount == 64, "the message below names the chord limit");
  need(s.chord_count >= 3 && s.chord_count <= kMaxChordCount, "chord_count must be in [3, 64]");
  need(s.max_segments >= 1, "max_segments must be >= 1");
}

}  // namespace

struct RingWireCollider::Impl {
  explicit Impl(const CollisionSettings& settings, std::size_t initial_segments)
      : s(settings), config(small_pools()), dispatcher(&config) {
    major = s.ring_inner_radius + s.ring_tube_radius;
    r_out = chord_circle_radius(major, s.chord_count);
    r_in = r_out * std::cos(std::numbers::pi / static_cast<double>(s.chord_count));
    deviation = chord_deviation_bound(major, s.chord_count);

    // Ring: one capsule per chord of the polygon inscribed in circle r_out, in a compound whose
    // dynamic AABB tree (built once; the ring is rigid) serves as the chord midphase.
    ring_shape = std::make_unique<btCompoundShape>(true, s.chord_count);
    chord_tf.resize(static_cast<std::size_t>(s.chord_count));
    for (int k = 0; k < s.chord_count; ++k) {
      const ChordSegment seg = chord_segment(major, s.chord_count, k);
      chord_core.emplace_back(seg.a, seg.b);
      // The chord's line in the ring plane: its unit normal there, pointing out, and the range of
      // n·x over the chord (one value but for rounding).
      const Vec3 mid = 0.5 * (seg.a + seg.b);
      const double len = std::sqrt(mid.x() * mid.x() + mid.y() * mid.y());
      const auto ku = static_cast<std::size_t>(k);
      ChordLines& line = chord_lines;
      line.nx[ku] = mid.x() / len;
      line.ny[ku] = mid.y() / len;
      const double ca = line.nx[ku] * seg.a.x() + line.ny[ku] * seg.a.y();
      const double cb = line.nx[ku] * seg.b.x() + line.ny[ku] * seg.b.y();
      line.c_lo[ku] = std::min(ca, cb);
      line.c_hi[ku] = std::max(ca, cb);
      const double half = capsule_transform(seg.a, seg.b, chord_tf[static_cast<std::size_t>(k)]);
      chord_shapes.push_back(std::make_unique<btCapsuleShapeZ>(s.ring_tube_radius, 2.0 * half));
      ring_shape->addChildShape(chord_tf[static_cast<std::size_t>(k)], chord_shapes.back().get());
    }
    ring_shape->recalculateLocalAabb();
    // The tree's order of all its chords: a query's order is this one with some left out.
    {
      const btDbvt* tree = ring_shape->getDynamicAabbTree();
      std::vector<int> all(static_cast<std::size_t>(s.chord_count));
      ChordCollector every(all.data());
      const btVector3 big(1e30, 1e30, 1e30);
      btAlignedObjectArray<const btDbvtNode*> work;
      tree->collideTVNoStackAlloc(tree->m_root, btDbvtVolume::FromMM(-big, big), work, every);
      chord_order.assign(all.begin(), all.begin() + every.count);
    }

    // Wire: one capsule per segment (radius = margin = wire radius). Only the segments near the
    // ring are re-posed and resized, lazily in query(), because that costs more than the query.
    capacity = std::max<std::size_t>(static_cast<std::size_t>(s.max_segments), initial_segments);
    wire_shapes.reserve(capacity);
    for (std::size_t i = 0; i < capacity; ++i)
      wire_shapes.push_back(std::make_unique<btCapsuleShapeZ>(s.wire_radius, 0.0));
    points.resize(capacity + 1);
    candidates.resize(capacity);
    chord_hits.resize(static_cast<std::size_t>(s.chord_count));
    stack.reserve(4 * s.chord_count + 64);

    ring_object.setCollisionShape(ring_shape.get());
    wire_object.setCollisionShape(wire_shapes.front().get());
    // A manifold of our own with zero breaking threshold: Bullet's capsule–capsule test then
    // reports a pair exactly when its distance is below the result's closest-point threshold.
    manifold = std::make_unique<btPersistentManifold>(&ring_object, &wire_object, 0, 0.0, 0.0);
    const btTransform identity = btTransform::getIdentity();
    btCollisionObjectWrapper w0(nullptr, chord_shapes.front().get(), &ring_object, identity, -1, 0);
    btCollisionObjectWrapper w1(nullptr, wire_shapes.front().get(), &wire_object, identity, -1, 0);
    algorithm = dispatcher.findAlgorithm(&w0, &w1, manifold.get(), BT_CLOSEST_POINT_ALGORITHMS);
    SH_DEMAND(algorithm != nullptr, "Bullet has no capsule-capsule closest-point algorithm");
  }

  ~Impl() {
    algorithm->~btCollisionAlgorithm();
    dispatcher.freeCollisionAlgorithm(algorithm);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  bool update_wire(std::span<const Vec3> centreline) noexcept {
    if (centreline.size() < 2) {
      segments = 0;
      return false;
    }
    const std::size_t n = std::min(centreline.size() - 1, capacity);
    std::copy(centreline.begin(), centreline.begin() + static_cast<std::ptrdiff_t>(n + 1), points.begin());
    segments = n;
    return n == centreline.size() - 1;
  }

  ContactResult query(const Pose& ring) noexcept {
    if (segments == 0) return query_runs({}, ring);
    const WireRun whole{0, {points.data(), segments + 1}};
    return query_runs({&whole, 1}, ring);
  }

  double reach() const noexcept { return r_out + s.max_separation + s.ring_tube_radius + s.wire_radius; }

  // The narrowphase's closest pair, ring frame.
  struct Narrow {
    bool found = false;
    double best = 0.0;
    btVector3 normal{0.0, 0.0, 0.0};
    btVector3 point{0.0, 0.0, 0.0};
    int segment = -1;
    int chord = -1;
  };

  // The ring's pose as the queries use it: its rotation both ways, its axis and its centre.
  struct RingFrame {
    [[gnu::always_inline]] explicit RingFrame(const Pose& ring) noexcept
        : rot(ring.q.normalized().toRotationMatrix()), rot_t(rot.transpose()), axis(rot.col(2)), c(ring.p) {}
    Eigen::Matrix3d rot;
    Eigen::Matrix3d rot_t;
    Vec3 axis;  // the ring's axis: a point's ring-frame z is axis·(p − c)
    Vec3 c;
  };

  ContactResult query_runs(std::span<const WireRun> runs, const Pose& ring, int hint = -1) noexcept {
    ContactResult out;
    out.separation = s.max_separation;
    if (runs.empty()) {
      stats = {};
      return out;
    }

    const RingFrame f(ring);
    const double rsum = s.ring_tube_radius + s.wire_radius;
    // best: surface distance every new pair must beat (starts at the measuring range).
    const double best = s.max_separation;
    // A bound on the answer from the hint's segment, when it is in the runs: the broadphase then
    // keeps only segments that could come nearer (the first candidate stays the same, see below).
    const double hinted = prefilter ? hint_bound(runs, hint, f.rot_t, f.c) - rsum + 1e-6 : best;
    const double core_cut = std::min(best, hinted) + rsum;
    std::size_t first = 0;
    int looked = 0;
    const std::size_t nc = broadphase(runs, f, core_cut, first, looked);

    stats = {};
    stats.broadphase_points = looked;
    stats.candidate_segments = static_cast<int>(nc);
    if (nc == 0) return out;
    // An upper bound on the answer before Bullet runs: the exact distance of a segment (the hint's,
    // else the first candidate's) to its nearest chord, plus far more than the rounding between
    // that and Bullet's value of the same pair. Bullet then reports only pairs below it, which
    // every pair that could be the answer is. Such a pair, or one equal to it, lies in a segment
    // whose bound is below the answer plus rsum, hence below core_cut, so the candidate with the
    // smallest bound (tested first) is the one a search from the measuring range would test
    // first: the answer, and the first pair found among equals, are the same. Should Bullet find
    // none (it disagreeing with the bound), the query runs again unbounded.
    const double seed = !prefilter ? best : hinted < best ? hinted : first_pair_bound(candidates[first]) - rsum + 1e-6;
    const Narrow r = narrowphase(nc, first, std::min(seed, best), rsum);
    if (!r.found && seed < best) {
      // Bullet disagreed with the bound (it never has): the whole query again, unbounded.
      prefilter = false;
      out = query_runs(runs, ring, hint);
      prefilter = true;
      return out;
    }
    if (r.found) contact_of(r, f, out);
    return out;
  }

  // The candidates of a query (the segments of the runs whose bound is below core_cut) into
  // candidates[0 … the count returned), `first` the one with the smallest bound (the lowest index
  // among equals), `looked` the points the broadphase looked at.
  // Inlined into query_runs, whose body it was.
  [[gnu::always_inline]] std::size_t broadphase(std::span<const WireRun> runs, const RingFrame& f, double core_cut,
                                                std::size_t& first, int& looked) noexcept {
    const double cut_sq = core_cut * core_cut;
    std::size_t nc = 0;
    for (const WireRun& run : runs) {
      const std::size_t n = run.points.size() < 2 ? 0 : run.points.size() - 1;
      const std::size_t base = static_cast<std::size_t>(std::max(run.first_segment, 0));
      if (n == 0 || base + n > capacity) continue;
      const double longest_run = std::sqrt(run.longest_sq >= 0.0 ? run.longest_sq : longest_segment_sq(run.points));
      // Broadphase: any point within core_cut of the chord polygon is within `reach` of the ring
      // centre, so segment i matters only if |p_i − c| ≤ reach + L (L: the run's longest
      // segment). The runs are the wire near the ring already (Centreline::runs_near), so a plain
      // pass over their points, one independent test each, beats jumping over the far ones (a
      // square root in a chain of dependent steps).
      const double reach = r_out + core_cut;
      const double near = reach + longest_run + 1e-9 * (1.0 + reach);
      const double near_sq = near * near;
      // The ring plane's slab: a segment whose start is farther than core_cut + L from the plane
      // (plus far more than the rounding of its ring-frame z, a few ulps of mm) lies wholly on one
      // side of it, farther than core_cut: its plane gap alone puts its bound at or above cut_sq,
      // so it would not be a candidate. Its start's z alone, three products, spares the rest.
      // Off with the other exact prefilters (set_exact_prefilter), so tests compare with and without.
      const double slab = prefilter ? core_cut + longest_run + 1e-9 * (1.0 + near) : kInf;
      std::size_t prev_end = 0;
      Vec3 prev_b = Vec3::Zero();
      looked += static_cast<int>(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Vec3 d = run.points[i] - f.c;
        if (d.squaredNorm() > near_sq) continue;
        if (std::abs(f.axis.x() * d.x() + f.axis.y() * d.y() + f.axis.z() * d.z()) > slab) continue;
        Candidate& cand = candidates[nc];
        // The previous segment's end, when it was the one before: the same bits, computed once.
        cand.a = i > 0 && prev_end == i ? prev_b : Vec3(f.rot_t * d);
        cand.b = f.rot_t * (run.points[i + 1] - f.c);
        prev_b = cand.b;
        prev_end = i + 1;
        cand.bound_sq = core_lower_bound_sq(cand.a, cand.b, r_in, r_out, cut_sq);
        cand.segment = static_cast<int>(base + i);
        if (cand.bound_sq >= cut_sq) continue;
        if (nc == 0 || cand.bound_sq < candidates[first].bound_sq) first = nc;
        ++nc;
      }
    }
    return nc;
  }

  // The contact of the narrowphase's pair, back in the world frame.
  void contact_of(const Narrow& r, const RingFrame& f, ContactResult& out) const noexcept {
    const double best = r.best;
    out.beyond_range = false;
    out.contact = best <= 0.0;
    out.separation = std::max(best, 0.0);
    out.penetration = std::max(-best, 0.0);
    out.normal = f.rot * to_vec(r.normal);
    out.point_on_wire = f.rot * to_vec(r.point) + f.c;
    out.point_on_ring = out.point_on_wire + best * out.normal;
    out.segment = r.segment;
    out.chord = r.chord;
  }

  // The nearest chord core's distance to segment `hint` of the runs (infinity when it is in none), mm.
  double hint_bound(std::span<const WireRun> runs, int hint, const Eigen::Matrix3d& rot_t,
                    const Vec3& c) const noexcept {
    for (const WireRun& run : runs) {
      const int local = hint - run.first_segment;
      if (hint < 0 || local < 0 || local + 1 >= static_cast<int>(run.points.size())) continue;
      Candidate cand;
      cand.a = rot_t * (run.points[static_cast<std::size_t>(local)] - c);
      cand.b = rot_t * (run.points[static_cast<std::size_t>(local) + 1] - c);
      return first_pair_bound(cand);
    }
    return kInf;
  }

  // The nearest chord core's distance to the candidate's segment (both in the ring frame), mm:
  // the least exact distance over the chords. A chord whose lower bound proves its distance
  // greater than the least so far cannot change that least, and is not computed; the chord with
  // the smallest bound is computed first.
  double first_pair_bound(const Candidate& cand) const noexcept {
    // Left uninitialised: chord_bounds_sq writes every chord's (zeroing 64 a query costs more).
    std::array<double, kMaxChordCount> bound_sq;
    chord_bounds_sq(cand.a, cand.b, bound_sq.data());
    const std::size_t n = chord_core.size();
    std::size_t start = 0;
    for (std::size_t k = 1; k < n; ++k)
      if (bound_sq[k] < bound_sq[start]) start = k;
    const SegmentProbe wire(cand.a, cand.b);
    // From infinity, as the plain minimum starts (a NaN distance then never becomes the least).
    double d2 = std::min(kInf, segment_distance_sq(chord_core[start], wire));
    double skip_above = exceeding_sq(std::sqrt(d2));
    for (std::size_t k = 0; k < n; ++k) {
      if (k == start || bound_sq[k] > skip_above) continue;
      // std::min(d2, e): e only when it is less (never a NaN).
      if (const double e = segment_distance_sq(chord_core[k], wire); e < d2) {
        d2 = e;
        skip_above = exceeding_sq(std::sqrt(d2));
      }
    }
    return std::sqrt(d2);
  }

  // Squared lower bounds on the distance from segment [a, b] (ring frame) to each chord's core,
  // into bound_sq[k] (mm²). Chord k lies in the plane z = 0 on the line n_k·x = c_k (n_k its unit
  // normal in the plane). With n_k and z orthogonal, |y − x|² ≥ (n_k·y − c_k)² + y_z² for y on
  // the segment and x on the chord; over the segment the first term is least at an end (n_k·y is
  // linear in it) and the second where |z| is. A few multiplications a chord, against the exact
  // distance's dozens and its branches.
  // bound_sq holds kMaxChordCount values; those past the chord count are left meaningless.
  // Inlined into its two callers, as before it had a scalar build beside its SSE2 one.
  [[gnu::always_inline]] void chord_bounds_sq(const Vec3& a, const Vec3& b, double* bound_sq) const noexcept {
    const double dz2 = plane_gap_sq(a, b);
    const std::size_t n = chord_core.size();
    const double ax = a.x(), ay = a.y(), bx = b.x(), by = b.y();
    const ChordLines& l = chord_lines;
#if SH_HAVE_SSE2
    // The Baseline build and those above it (simd_build.hpp): two chords at a time, each lane the
    // scalar loop's operations (GCC leaves that loop's std::max and std::min as branches):
    // std::max(u, v) is maxpd(v, u) and std::min(u, v) minpd(v, u), NaNs and signed zeros
    // included. The lines are stored field by field, padded to kMaxChordCount, so that an odd
    // count's last pair reads and writes within the arrays.
    if (chosen_simd_build() != SimdBuild::Scalar) {
      const __m128d vax = _mm_set1_pd(ax), vay = _mm_set1_pd(ay), vbx = _mm_set1_pd(bx), vby = _mm_set1_pd(by);
      const __m128d vdz2 = _mm_set1_pd(dz2), zero = _mm_setzero_pd();
      for (std::size_t k = 0; k < n; k += 2) {
        const __m128d nx = _mm_loadu_pd(&l.nx[k]), ny = _mm_loadu_pd(&l.ny[k]);
        const __m128d na = _mm_add_pd(_mm_mul_pd(nx, vax), _mm_mul_pd(ny, vay));
        const __m128d nb = _mm_add_pd(_mm_mul_pd(nx, vbx), _mm_mul_pd(ny, vby));
        const __m128d above = _mm_sub_pd(_mm_loadu_pd(&l.c_lo[k]), _mm_max_pd(nb, na));
        const __m128d below = _mm_sub_pd(_mm_min_pd(nb, na), _mm_loadu_pd(&l.c_hi[k]));
        const __m128d gap = _mm_max_pd(zero, _mm_max_pd(below, above));
        _mm_storeu_pd(bound_sq + k, _mm_add_pd(_mm_mul_pd(gap, gap), vdz2));
      }
      return;
    }
#endif
    // The scalar build, the reference (tests/engine/test_collision.cpp compares the builds).
    for (std::size_t k = 0; k < n; ++k) {
      const double na = l.nx[k] * ax + l.ny[k] * ay;
      const double nb = l.nx[k] * bx + l.ny[k] * by;
      const double gap = std::max(std::max(l.c_lo[k] - std::max(na, nb), std::min(na, nb) - l.c_hi[k]), 0.0);
      bound_sq[k] = gap * gap + dz2;
    }
  }

  // Bullet's closest pair below `best` over the candidates: the one with the smallest bound first
  // (lowest index among equals), so that `best` shrinks at once and prunes the rest; then the
  // others in index order. The order, and hence the tie-breaking (first pair found wins), is
  // fixed by the inputs alone.
  Narrow narrowphase(std::size_t nc, std::size_t first, double best, double rsum) noexcept {
    Narrow r;
    r.best = best;
    for (std::size_t jj = 0; jj <= nc && !stats.truncated; ++jj) {
      const std::size_t j = jj == 0 ? first : jj - 1;
      if (jj > 0 && j == first) continue;
      const Candidate& cand = candidates[j];
      if (cand.bound_sq >= (r.best + rsum) * (r.best + rsum)) continue;
      if (stats.tested_segments == kMaxTestedSegments) {
        stats.truncated = true;
        break;
      }
      ++stats.tested_segments;
      narrow_candidate(cand, rsum, r);
    }
    return r;
  }

  // A candidate's wire capsule. The narrowphase runs in the ring frame: the chord transforms are
  // then constants. The capsule is posed when Bullet is first asked about it (prefiltered, every
  // chord may be spared), or at once for the tree's query (chords_near).
  struct LazyCapsule {
    const Candidate& cand;
    btCapsuleShapeZ& shape;
    double radius;
    btTransform tf;
    bool posed = false;
    void pose() noexcept {
      if (posed) return;
      const double half = capsule_transform(cand.a, cand.b, tf);
      shape.setImplicitShapeDimensions(btVector3(radius, radius, half));
      posed = true;
    }
  };

  // The pairs of one candidate's segment with the chords, into r when closer than r.best.
  void narrow_candidate(const Candidate& cand, double rsum, Narrow& r) noexcept {
    const auto i = static_cast<std::size_t>(cand.segment);
    LazyCapsule capsule{cand, *wire_shapes[i], s.wire_radius, {}};

    // The chords to try, in the order the chord tree yields them. Prefiltered, every chord in
    // the tree's full order: those the tree would leave out (their boxes apart by more than
    // the best) fail the exact test below, or else Bullet does not report them.
    const int* chords = chord_order.data();
    int count = static_cast<int>(chord_order.size());
    if (!prefilter) {
      count = chords_near(capsule, r.best);
      chords = chord_hits.data();
    }

    const SegmentProbe wire(cand.a, cand.b);
    // Read only when prefiltered, and then written for every chord first.
    std::array<double, kMaxChordCount> bound_sq;
    if (prefilter) chord_bounds_sq(cand.a, cand.b, bound_sq.data());
    // A pair whose exact core distance leaves it above the best by more than any rounding could
    // not be reported: Bullet is not asked. A chord's lower bound that proves as much spares the
    // exact distance (the same pairs are skipped). Both limits follow the best, set again
    // whenever it shrinks.
    double cut = 0.0, skip_above = 0.0;
    const auto cut_at_best = [&]() noexcept {
      cut = r.best + rsum + 1e-6;
      skip_above = cut > 0.0 ? exceeding_sq(cut) : 0.0;
    };
    cut_at_best();
    // Counted in a register, not in the stats each chord.
    int core_distances = 0;
    for (int h = 0; h < count; ++h) {
      const int k = chords[h];
      const auto ku = static_cast<std::size_t>(k);
      if (prefilter && cut > 0.0) {
        if (bound_sq[ku] > skip_above) continue;
        ++core_distances;
        if (segment_distance_sq(chord_core[ku], wire) >= cut * cut) continue;
      }
      if (bullet_pair(capsule, k, r)) cut_at_best();
    }
    stats.core_distances += core_distances;
  }

  // The chords whose tree leaves' boxes come within `best` of the capsule's (posed now), into
  // chord_hits in the tree's order: their count.
  int chords_near(LazyCapsule& capsule, double best) noexcept {
    capsule.pose();
    btVector3 box_min;
    btVector3 box_max;
    capsule.shape.getAabb(capsule.tf, box_min, box_max);
    const btVector3 grow(best, best, best);
    ChordCollector collector(chord_hits.data());
    const btDbvt* tree = ring_shape->getDynamicAabbTree();
    tree->collideTVNoStackAlloc(tree->m_root, btDbvtVolume::FromMM(box_min - grow, box_max + grow), stack, collector);
    return collector.count;
  }

  // Bullet's closest pair of chord k and the capsule (posed now): into r, and true, when it is
  // strictly closer than r.best.
  bool bullet_pair(LazyCapsule& capsule, int k, Narrow& r) noexcept {
    capsule.pose();
    const int segment = capsule.cand.segment;
    btCollisionObjectWrapper w1(nullptr, &capsule.shape, &wire_object, capsule.tf, -1, segment);
    btCollisionObjectWrapper w0(nullptr, chord_shapes[static_cast<std::size_t>(k)].get(), &ring_object,
                                chord_tf[static_cast<std::size_t>(k)], -1, k);
    // Only pairs strictly closer than the best so far are reported.
    ClosestPointResult result(&w0, &w1, r.best);
    ++stats.narrowphase_pairs;
    algorithm->processCollision(&w0, &w1, dispatch_info, &result);
    if (!result.found || !(result.distance < r.best)) return false;
    r.found = true;
    r.best = result.distance;
    r.normal = result.normal;
    r.point = result.point;
    r.segment = segment;
    r.chord = k;
    return true;
  }

  CollisionSettings s;
  double major = 0.0;
  double r_in = 0.0;
  double r_out = 0.0;
  double deviation = 0.0;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher;
  std::vector<std::unique_ptr<btCapsuleShapeZ>> chord_shapes;
  std::vector<btTransform> chord_tf;
  std::vector<SegmentProbe> chord_core;  // the chords' cores, ring frame (mm)
  // The chords' lines, as chord_core, field by field.
  struct ChordLines {
    std::array<double, kMaxChordCount> nx{}, ny{};      // unit normal of the chord's line in the ring plane
    std::array<double, kMaxChordCount> c_lo{}, c_hi{};  // n·x over the chord (mm)
  };
  ChordLines chord_lines;
  std::vector<int> chord_order;  // the chord tree's order of its chords
  bool prefilter = true;
  std::unique_ptr<btCompoundShape> ring_shape;
  std::vector<std::unique_ptr<btCapsuleShapeZ>> wire_shapes;
  btCollisionObject ring_object;
  btCollisionObject wire_object;
  std::unique_ptr<btPersistentManifold> manifold;
  btCollisionAlgorithm* algorithm = nullptr;
  btDispatcherInfo dispatch_info;
  btNodeStack stack;
  std::size_t capacity = 0;
  std::size_t segments = 0;
  std::vector<Vec3> points;
  std::vector<Candidate> candidates;
  std::vector<int> chord_hits;
  CollisionQueryStats stats;
};

RingWireCollider::RingWireCollider(const CollisionSettings& settings, std::span<const Vec3> centreline) {
  validate(settings);
  impl_ = std::make_unique<Impl>(settings, centreline.size() > 1 ? centreline.size() - 1 : 0);
  impl_->update_wire(centreline);
}

RingWireCollider::~RingWireCollider() = default;
RingWireCollider::RingWireCollider(RingWireCollider&&) noexcept = default;
RingWireCollider& RingWireCollider::operator=(RingWireCollider&&) noexcept = default;

bool RingWireCollider::update_wire(std::span<const Vec3> centreline) noexcept { return impl_->update_wire(centreline); }

ContactResult RingWireCollider::query(const Pose& ring) noexcept { return impl_->query(ring); }

ContactResult RingWireCollider::query(std::span<const WireRun> runs, const Pose& ring, int hint) noexcept {
  return impl_->query_runs(runs, ring, hint);
}

double RingWireCollider::reach() const noexcept { return impl_->reach(); }

void RingWireCollider::set_exact_prefilter(bool on) noexcept { impl_->prefilter = on; }

ContactResult RingWireCollider::step(std::span<const Vec3> centreline, const Pose& ring) noexcept {
  impl_->update_wire(centreline);
  return impl_->query(ring);
}

CollisionQueryStats RingWireCollider::last_query_stats() const noexcept { return impl_->stats; }
const CollisionSettings& RingWireCollider::settings() const noexcept { return impl_->s; }
int RingWireCollider::capacity() const noexcept { return static_cast<int>(impl_->capacity); }
int RingWireCollider::segment_count() const noexcept { return static_cast<int>(impl_->segments); }
double RingWireCollider::ring_deviation_bound() const noexcept { return impl_->deviation; }

}  // namespace sh
