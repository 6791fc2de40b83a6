// Ring–wire collider against an independent reference: the TRUE torus surface, densely sampled,
// against the analytic tube around the discretised centreline.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include <steadyhand/base/errors.hpp>
#include <steadyhand/engine/collision.hpp>
#include <steadyhand/engine/ring_geometry.hpp>

#include "support/simd_builds.hpp"

namespace {

using sh::Vec3;
constexpr double kPi = std::numbers::pi;

double point_segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 e = b - a;
  const double ee = e.squaredNorm();
  const double t = ee > 0.0 ? std::clamp((p - a).dot(e) / ee, 0.0, 1.0) : 0.0;
  return (a + t * e - p).norm();
}

std::vector<Vec3> straight_wire(double x, double y, int n, double half_length) {
  std::vector<Vec3> pts;
  for (int i = 0; i <= n; ++i) pts.emplace_back(x, y, -half_length + 2.0 * half_length * i / n);
  return pts;
}

// Helix of radius 20 mm, pitch 60 mm, three turns.
Vec3 helix(double t) { return {20.0 * std::cos(t), 20.0 * std::sin(t), 60.0 / (2.0 * kPi) * t}; }
Vec3 helix_tangent(double t) { return Vec3(-20.0 * std::sin(t), 20.0 * std::cos(t), 60.0 / (2.0 * kPi)).normalized(); }
std::vector<Vec3> helix_wire(int n) {
  std::vector<Vec3> pts;
  for (int i = 0; i <= n; ++i) pts.push_back(helix(6.0 * kPi * i / n));
  return pts;
}

// Independent reference for one pose. Only segments that can be within range are kept.
struct Reference {
  Reference(const sh::Pose& pose, const std::vector<Vec3>& wire, const sh::CollisionSettings& s)
      : q(pose.q.normalized()),
        p(pose.p),
        major(s.ring_inner_radius + s.ring_tube_radius),
        tube(s.ring_tube_radius),
        wire_radius(s.wire_radius) {
    const double reach = major + tube + wire_radius + s.max_separation + 1.0;
    for (std::size_t i = 0; i + 1 < wire.size(); ++i)
      if (point_segment_distance(p, wire[i], wire[i + 1]) <= reach) segs.push_back({wire[i], wire[i + 1]});
  }
  double wire_distance(const Vec3& x) const {
    double d = 1e300;
    for (const auto& sg : segs) d = std::min(d, point_segment_distance(x, sg.first, sg.second));
    return d;
  }
  Vec3 surface(double u, double v) const {
    const double rho = major + tube * std::cos(v);
    return p + q * Vec3(rho * std::cos(u), rho * std::sin(u), tube * std::sin(v));
  }
  Vec3 core(double u) const { return p + q * Vec3(major * std::cos(u), major * std::sin(u), 0.0); }

  // min over the true torus surface of (distance to the wire centreline − wire radius).
  double surface_min() const {
    if (segs.empty()) return 1e300;
    constexpr int nu = 192;
    constexpr int nv = 24;
    const double du = 2.0 * kPi / nu;
    const double dv = 2.0 * kPi / nv;
    std::vector<double> f(nu * nv);
    double fmin = 1e300;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        f[i * nv + j] = wire_distance(surface(i * du, j * dv)) - wire_radius;
        fmin = std::min(fmin, f[i * nv + j]);
      }
    // The sampled function is 1-Lipschitz in surface arc length; a grid cell's half diagonal
    // is < 0.27 mm, so the true minimum lies near a grid local minimum within 0.6 mm of fmin.
    double best = fmin;
    for (int i = 0; i < nu; ++i)
      for (int j = 0; j < nv; ++j) {
        const double fij = f[i * nv + j];
        if (fij > fmin + 0.6) continue;
        bool local = true;
        for (int di = -1; di <= 1 && local; ++di)
          for (int dj = -1; dj <= 1; ++dj)
            if (f[((i + di + nu) % nu) * nv + (j + dj + nv) % nv] < fij) local = false;
        if (!local) continue;
        // Pattern search from the grid point.
        double u = i * du;
        double v = j * dv;
        double fu = fij;
        double su = du;
        double sv = dv;
        for (int it = 0; it < 40 && su > 1e-6; ++it) {
          double bu = u, bv = v, bf = fu;
          for (int a = -1; a <= 1; ++a)
            for (int b = -1; b <= 1; ++b) {
              if (a == 0 && b == 0) continue;
              const double val = wire_distance(surface(u + a * su, v + b * sv)) - wire_radius;
              if (val < bf) bf = val, bu = u + a * su, bv = v + b * sv;
            }
          if (bf < fu) {
            u = bu, v = bv, fu = bf;
          } else {
            su *= 0.5, sv *= 0.5;
          }
        }
        best = std::min(best, fu);
      }
    return best;
  }

  // min over the true major circle of (distance to the wire centreline) − tube − wire radius,
  // with the closest circle parameter.
  double core_min(double* u_best = nullptr) const {
    if (segs.empty()) return 1e300;
    constexpr int n = 2048;
    double g = 1e300;
    double ub = 0.0;
    for (int i = 0; i < n; ++i) {
      const double u = 2.0 * kPi * i / n;
      const double val = wire_distance(core(u));
      if (val < g) g = val, ub = u;
    }
    double step = 2.0 * kPi / n;
    for (int it = 0; it < 40; ++it) {
      const double l = wire_distance(core(ub - step));
      const double r = wire_distance(core(ub + step));
      if (l < g && l <= r)
        g = l, ub -= step;
      else if (r < g)
        g = r, ub += step;
      else
        step *= 0.5;
    }
    if (u_best) *u_best = ub;
    return g - tube - wire_radius;
  }

  sh::Quat q;
  Vec3 p;
  double major, tube, wire_radius;
  std::vector<std::pair<Vec3, Vec3>> segs;
};

sh::Quat random_quat(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  sh::Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

TEST(RingGeometry, ChordDeviationBoundHoldsAndIsTight) {
  const double major = 8.5;
  const double tube = 1.5;
  for (int k : {12, 21, 24, 32}) {
    const double bound = sh::chord_deviation_bound(major, k);
    double worst = 0.0;
    // True torus surface points against the capsule-union surface (distance to chord cores − tube).
    for (int i = 0; i < 720; ++i)
      for (int j = 0; j < 24; ++j) {
        const double u = 2.0 * kPi * i / 720.0;
        const double v = 2.0 * kPi * j / 24.0;
        const double rho = major + tube * std::cos(v);
        const Vec3 x(rho * std::cos(u), rho * std::sin(u), tube * std::sin(v));
        double d = 1e300;
        for (int c = 0; c < k; ++c) {
          const sh::ChordSegment sg = sh::chord_segment(major, k, c);
          d = std::min(d, point_segment_distance(x, sg.a, sg.b));
        }
        worst = std::max(worst, std::abs(d - tube));
      }
    EXPECT_LE(worst, bound + 1e-12) << k;
    EXPECT_GE(worst, 0.9 * bound) << k;
  }
  EXPECT_LE(sh::chord_deviation_bound(major, 24), 0.05);
  EXPECT_NEAR(sh::chord_deviation_bound(major, 24), 0.0365, 5e-4);
  EXPECT_EQ(sh::min_chord_count(major, 0.05), 21);
}

TEST(RingWireCollider, ThreadedCentredOnStraightWireIsThreeMillimetres) {
  const sh::CollisionSettings s;
  const auto wire = straight_wire(0.0, 0.0, 400, 200.0);
  sh::RingWireCollider col(s, wire);
  const sh::ContactResult r = col.query(sh::Pose{});
  ASSERT_FALSE(r.beyond_range);
  EXPECT_FALSE(r.contact);
  EXPECT_NEAR(r.separation, 3.0, col.ring_deviation_bound() + 1e-9);
  EXPECT_EQ(r.penetration, 0.0);
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  EXPECT_NEAR(r.normal.z(), 0.0, 1e-9);
  EXPECT_NEAR(std::hypot(r.point_on_wire.x(), r.point_on_wire.y()), 4.0, 1e-9);
}

TEST(RingWireCollider, UpdateWireMovesTheAnswer) {
  const sh::CollisionSettings s;
  sh::RingWireCollider col(s, straight_wire(0.0, 0.0, 400, 200.0));
  const sh::Pose ring{};
  const double before = col.query(ring).separation;
  ASSERT_TRUE(col.update_wire(straight_wire(2.0, 0.0, 400, 200.0)));
  const sh::ContactResult r = col.query(ring);
  EXPECT_NEAR(before, 3.0, 0.05);
  EXPECT_NEAR(r.separation, 1.0, col.ring_deviation_bound() + 1e-9);
  // Wire at +x, nearest ring side at +x: the true normal is +x; the chord polygon tilts it by
  // at most half a chord angle, π/K.
  EXPECT_GE(r.normal.x(), std::cos(kPi / s.chord_count) - 1e-9);
  ASSERT_TRUE(col.update_wire(straight_wire(4.0, 0.0, 400, 200.0)));
  const sh::ContactResult c = col.query(ring);
  EXPECT_TRUE(c.contact);
  EXPECT_EQ(c.separation, 0.0);
  EXPECT_NEAR(c.penetration, 1.0, col.ring_deviation_bound() + 1e-9);
  // The segment index follows the wire: z = 0 is between points 200 and 201.
  EXPECT_TRUE(c.segment == 199 || c.segment == 200) << c.segment;
}

TEST(RingWireCollider, FarRingIsBeyondRange) {
  const sh::CollisionSettings s;
  sh::RingWireCollider col(s, straight_wire(0.0, 0.0, 100, 50.0));
  sh::Pose ring;
  ring.p = Vec3(30.0, 0.0, 0.0);  // nearest surfaces 30 − 10 − 4 = 16 mm apart
  const sh::ContactResult r = col.query(ring);
  EXPECT_TRUE(r.beyond_range);
  EXPECT_FALSE(r.contact);
  EXPECT_EQ(r.separation, s.max_separation);
  EXPECT_EQ(r.segment, -1);
  ring.p = Vec3(22.0, 0.0, 0.0);  // 8 mm: measured
  const sh::ContactResult m = col.query(ring);
  EXPECT_FALSE(m.beyond_range);
  EXPECT_NEAR(m.separation, 8.0, 0.05);
}

TEST(RingWireCollider, WireTruncationAndEmptyWire) {
  sh::CollisionSettings s;
  s.max_segments = 10;
  sh::RingWireCollider col(s, straight_wire(0.0, 0.0, 10, 50.0));
  EXPECT_EQ(col.capacity(), 10);
  EXPECT_FALSE(col.update_wire(straight_wire(0.0, 0.0, 20, 50.0)));
  EXPECT_EQ(col.segment_count(), 10);
  const std::vector<Vec3> one{Vec3::Zero()};
  EXPECT_FALSE(col.update_wire(one));
  EXPECT_TRUE(col.query(sh::Pose{}).beyond_range);
}

TEST(RingWireCollider, InvalidSettingsThrow) {
  sh::CollisionSettings s;
  s.chord_count = 2;
  EXPECT_THROW(sh::RingWireCollider(s, straight_wire(0, 0, 4, 1)), sh::InputError);
  s = {};
  s.wire_radius = 0.0;
  EXPECT_THROW(sh::RingWireCollider(s, straight_wire(0, 0, 4, 1)), sh::InputError);
}

// Thousands of poses near a helix: threaded, random near, tube through the wire, and grazing.
TEST(RingWireCollider, MatchesTrueTorusReference) {
  const sh::CollisionSettings s;
  const auto wire = helix_wire(240);
  sh::RingWireCollider col(s, wire);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  constexpr double kTol = 0.05;
  int compared = 0, contacts = 0, deep = 0, beyond = 0, grazing = 0;
  double worst = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const int kind = n % 4;
    const double t = 1.0 + (6.0 * kPi - 2.0) * uni(rng);  // away from the wire's ends
    const Vec3 c = helix(t);
    const Vec3 tan = helix_tangent(t);
    sh::Pose pose;
    if (kind == 0 || kind == 3) {  // threaded: axis near the tangent, centre off the centreline
      Vec3 perp = random_unit(rng);
      perp = (perp - perp.dot(tan) * tan).normalized();
      pose.p = c + 6.5 * uni(rng) * perp;
      const Vec3 tilt_axis = (random_unit(rng).cross(tan)).normalized();
      const Vec3 axis = Eigen::AngleAxisd(0.8 * uni(rng), tilt_axis) * tan;
      pose.q = sh::Quat::FromTwoVectors(Vec3::UnitZ(), axis) *
               sh::Quat(Eigen::AngleAxisd(2 * kPi * uni(rng), Vec3::UnitZ()));
    } else if (kind == 1) {  // anywhere near, any orientation
      pose.q = random_quat(rng);
      pose.p = c + 28.0 * uni(rng) * random_unit(rng);
    } else {  // the wire through the ring's tube
      pose.q = random_quat(rng);
      const double phi = 2 * kPi * uni(rng);
      pose.p = c - pose.q * Vec3(8.5 * std::cos(phi), 8.5 * std::sin(phi), 0.0) + 4.0 * uni(rng) * random_unit(rng);
    }
    if (kind == 3) {  // grazing: move the threaded ring so the reference distance is about ±0.2 mm
      const Reference pre(pose, wire, s);
      double u = 0.0;
      const double g = pre.core_min(&u);
      const Vec3 cp = pre.core(u);
      double dw = 1e300;
      Vec3 wp = Vec3::Zero();
      for (const auto& sg : pre.segs) {
        const Vec3 e = sg.second - sg.first;
        const double tt = std::clamp((cp - sg.first).dot(e) / e.squaredNorm(), 0.0, 1.0);
        const Vec3 x = sg.first + tt * e;
        if ((x - cp).norm() < dw) dw = (x - cp).norm(), wp = x;
      }
      const Vec3 nrm = (cp - wp).normalized();
      pose.p -= (g - (0.4 * uni(rng) - 0.2)) * nrm;
    }

    const Reference ref(pose, wire, s);
    const double surf = ref.surface_min();
    const double core = ref.core_min();
    const sh::ContactResult r = col.query(pose);
    if (surf > s.max_separation + kTol) {
      EXPECT_TRUE(r.beyond_range) << n;
      EXPECT_EQ(r.separation, s.max_separation);
      ++beyond;
      continue;
    }
    if (surf > s.max_separation - kTol) continue;  // at the edge of the range either answer is right
    ASSERT_FALSE(r.beyond_range) << n << " surf " << surf;
    // The surface sampling saturates at −wire radius once the centreline enters the ring tube;
    // there the depth comes from the true core circle.
    const bool centreline_in_tube = surf < -s.wire_radius + 0.1;
    if (!centreline_in_tube) {
      EXPECT_NEAR(surf, core, 0.02) << n;  // the two references agree
    }
    const double expected = centreline_in_tube ? core : surf;
    const double measured = r.separation - r.penetration;
    EXPECT_NEAR(measured, expected, kTol) << n << " kind " << kind;
    worst = std::max(worst, std::abs(measured - expected));
    EXPECT_GE(r.separation, 0.0);
    EXPECT_GE(r.penetration, 0.0);
    EXPECT_TRUE(r.separation == 0.0 || r.penetration == 0.0);
    EXPECT_EQ(r.contact, measured <= 0.0);
    // Output consistency: unit normal, points on the right surfaces, named segment.
    EXPECT_NEAR(r.normal.norm(), 1.0, 1e-9);
    EXPECT_LT((r.point_on_ring - r.point_on_wire - measured * r.normal).norm(), 1e-9);
    ASSERT_GE(r.segment, 0);
    EXPECT_NEAR(point_segment_distance(r.point_on_wire, wire[r.segment], wire[r.segment + 1]), s.wire_radius, 1e-6);
    ++compared;
    contacts += r.contact ? 1 : 0;
    deep += centreline_in_tube ? 1 : 0;
    grazing += std::abs(expected) < 0.2 ? 1 : 0;
  }
  // The mix really covers the cases.
  EXPECT_GT(compared, 1500);
  EXPECT_GT(contacts, 400);
  EXPECT_GT(deep, 50);
  EXPECT_GT(grazing, 200);
  RecordProperty("worst_abs_error_um", static_cast<int>(std::lround(worst * 1000)));
  std::printf("compared %d contacts %d deep %d grazing %d beyond %d worst %.4f mm\n", compared, contacts, deep, grazing,
              beyond, worst);
}

// The 400-segment helix deformed by phase w, as a wire that moves every tick.
void deform_helix(std::vector<Vec3>& wire, double w) {
  for (std::size_t i = 0; i < wire.size(); ++i) {
    const double t = 6.0 * kPi * static_cast<double>(i) / 400.0;
    wire[i] = helix(t) + Vec3(std::sin(t + w), 0.0, std::cos(2 * t - w));
  }
}

// A random ring pose within `radius` mm of the undeformed helix.
sh::Pose random_pose_near_helix(std::mt19937_64& rng, double radius) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  sh::Pose pose;
  pose.q = random_quat(rng);
  pose.p = helix(6.0 * kPi * uni(rng));
  pose.p += radius * uni(rng) * random_unit(rng);
  return pose;
}

TEST(RingWireCollider, DeterministicRepeatIsBitIdentical) {
  const sh::CollisionSettings s;
  auto run = [&](std::vector<std::uint64_t>& out) {
    auto wire = helix_wire(400);
    sh::RingWireCollider col(s, wire);
    std::mt19937_64 rng(7);
    for (int n = 0; n < 300; ++n) {
      deform_helix(wire, 0.01 * n);  // the wire deforms every tick
      const sh::Pose pose = random_pose_near_helix(rng, 10.0);
      const sh::ContactResult r = col.step(wire, pose);
      for (double v :
           {r.separation, r.penetration, r.point_on_ring.x(), r.point_on_ring.y(), r.point_on_ring.z(),
            r.point_on_wire.x(), r.point_on_wire.y(), r.point_on_wire.z(), r.normal.x(), r.normal.y(), r.normal.z()})
        out.push_back(std::bit_cast<std::uint64_t>(v));
      out.push_back(static_cast<std::uint64_t>(r.segment) * 4096u + static_cast<std::uint64_t>(r.chord) +
                    (r.contact ? 1u << 30 : 0u) + (r.beyond_range ? 1u << 31 : 0u));
    }
  };
  std::vector<std::uint64_t> a, b;
  run(a);
  run(b);
  EXPECT_EQ(a, b);
}

// The exact prefilter (a bound from the first candidate, pairs skipped by their exact core
// distance) and the query over the runs near the ring change no answer, bit for bit, while Bullet
// sees fewer pairs: random poses in contact, near and far from a deforming helix.
TEST(RingWireCollider, ThePrefilterAndTheRunsChangeNoAnswer) {
  const sh::CollisionSettings s;
  auto wire = helix_wire(400);
  sh::RingWireCollider filtered(s, wire), plain(s, wire), by_runs(s, wire);
  plain.set_exact_prefilter(false);
  std::mt19937_64 rng(11);
  long pairs_filtered = 0, pairs_plain = 0;
  int in_contact = 0;
  for (int n = 0; n < 3000; ++n) {
    deform_helix(wire, 0.01 * n);
    const sh::Pose pose = random_pose_near_helix(rng, 12.0);
    const sh::ContactResult a = filtered.step(wire, pose);
    pairs_filtered += filtered.last_query_stats().narrowphase_pairs;
    const sh::ContactResult b = plain.step(wire, pose);
    pairs_plain += plain.last_query_stats().narrowphase_pairs;
    // The same wire given as two runs.
    const std::vector<sh::WireRun> runs = {{0, {wire.data(), 201}}, {200, {wire.data() + 200, 201}}};
    const sh::ContactResult c = by_runs.query(runs, pose, static_cast<int>(rng() % 400));
    for (const sh::ContactResult* r : {&b, &c}) {
      ASSERT_EQ(a.contact, r->contact) << n;
      ASSERT_EQ(a.beyond_range, r->beyond_range) << n;
      ASSERT_EQ(a.segment, r->segment) << n;
      ASSERT_EQ(a.chord, r->chord) << n;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.separation), std::bit_cast<std::uint64_t>(r->separation)) << n;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.penetration), std::bit_cast<std::uint64_t>(r->penetration)) << n;
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(a.point_on_wire[k], r->point_on_wire[k]) << n;
        ASSERT_EQ(a.point_on_ring[k], r->point_on_ring[k]) << n;
        ASSERT_EQ(a.normal[k], r->normal[k]) << n;
      }
    }
    in_contact += a.contact ? 1 : 0;
  }
  EXPECT_GT(in_contact, 100);
  EXPECT_LT(pairs_filtered * 3, pairs_plain);
}

}  // namespace

namespace {

// Uneven segments: dense far away, one long segment through the ring. The broadphase's reach
// (widened by the longest segment) must not leave it out, nor short segments after long ones.
TEST(RingWireCollider, UnevenSegmentsAreNotSkipped) {
  std::vector<Vec3> wire;
  for (int i = 0; i <= 200; ++i) wire.emplace_back(0.0, 0.0, -300.0 + i * 0.5);  // z in [-300, -200]
  wire.emplace_back(0.0, 0.0, 100.0);                                            // one 300 mm segment
  for (int i = 1; i <= 200; ++i) wire.emplace_back(0.0, 0.0, 100.0 + i * 0.5);
  sh::RingWireCollider col(sh::CollisionSettings{}, wire);
  sh::ContactResult r = col.query(sh::Pose{});
  ASSERT_FALSE(r.beyond_range);
  EXPECT_NEAR(r.separation, 3.0, 0.05);
  EXPECT_EQ(r.segment, 200);
  sh::Pose at_end;
  at_end.p = Vec3(2.0, 0.0, 150.0);  // among the short segments after the long one
  r = col.query(at_end);
  ASSERT_FALSE(r.beyond_range);
  EXPECT_NEAR(r.separation, 1.0, 0.05);
  EXPECT_GT(r.segment, 200);
}

}  // namespace

namespace {

// Each build of the chord bounds beside Scalar (support/simd_builds.hpp), compared with it through
// the collider's answers and its work (the bounds decide which chords' exact distances are
// computed): random poses in contact, near and far from a deforming helix, chord counts of both
// parities.
class RingWireColliderBuild : public testing::TestWithParam<sh::SimdBuild> {};

TEST_P(RingWireColliderBuild, AnswersHaveTheScalarBuildsBits) {
  const sh::SimdBuild b = GetParam();
  SH_SKIP_UNLESS_CPU_HAS(b);
  int in_contact = 0, core_distances = 0;
  for (const int chords : {15, 16, 31, 64}) {
    sh::CollisionSettings s;
    s.chord_count = chords;
    auto wire = helix_wire(400);
    sh::RingWireCollider scalar(s, wire), built(s, wire);
    std::mt19937_64 rng(static_cast<std::uint64_t>(chords));
    for (int n = 0; n < 500; ++n) {
      deform_helix(wire, 0.01 * n);
      const sh::Pose pose = random_pose_near_helix(rng, 12.0);
      sh::ContactResult a, r;
      {
        const sh::SimdBuildOverride use(sh::SimdBuild::Scalar);
        a = scalar.step(wire, pose);
      }
      {
        const sh::SimdBuildOverride use(b);
        r = built.step(wire, pose);
      }
      ASSERT_EQ(a.contact, r.contact) << sh::simd_build_name(b) << ", " << chords << " chords, pose " << n;
      ASSERT_EQ(a.beyond_range, r.beyond_range);
      ASSERT_EQ(a.segment, r.segment);
      ASSERT_EQ(a.chord, r.chord);
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.separation), std::bit_cast<std::uint64_t>(r.separation));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.penetration), std::bit_cast<std::uint64_t>(r.penetration));
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.point_on_wire[k]), std::bit_cast<std::uint64_t>(r.point_on_wire[k]));
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.point_on_ring[k]), std::bit_cast<std::uint64_t>(r.point_on_ring[k]));
        ASSERT_EQ(std::bit_cast<std::uint64_t>(a.normal[k]), std::bit_cast<std::uint64_t>(r.normal[k]));
      }
      ASSERT_EQ(scalar.last_query_stats().narrowphase_pairs, built.last_query_stats().narrowphase_pairs);
      ASSERT_EQ(scalar.last_query_stats().tested_segments, built.last_query_stats().tested_segments);
      // The bounds' own outcome: which chords they spare the exact distance.
      ASSERT_EQ(scalar.last_query_stats().core_distances, built.last_query_stats().core_distances);
      in_contact += a.contact ? 1 : 0;
      core_distances += a.contact ? 0 : scalar.last_query_stats().core_distances;
    }
  }
  EXPECT_GT(in_contact, 100);
  EXPECT_GT(core_distances, 1000);
}

INSTANTIATE_TEST_SUITE_P(SimdBuilds, RingWireColliderBuild, sh::test::kWiderSimdBuilds, sh::test::SimdBuildParamName{});

}  // namespace
