// The lazily sampled centreline (centreline.hpp): what it computes alone has the bits of the whole
// sampling, its runs hold every segment near a point, its arc-length tests say what the sum says,
// and a query near the wire computes only the samples near it.
#include "steadyhand/engine/centreline.hpp"

#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/rng.hpp"
#include "steadyhand/engine/spline.hpp"

#include "support/simd_builds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

namespace sh {
namespace {

// A random walked spline of `k` control points and `segments` segments.
std::vector<Vec3> random_points(Rng& r, int k) {
  std::vector<Vec3> c;
  for (int i = 0; i < k; ++i) c.emplace_back(25.0 * i, r.uniform(-40, 40), r.uniform(-40, 40));
  return c;
}

// Distance from x to the segment [a, b], exactly as a reference (plain, not the searches' code).
double segment_distance(const Vec3& a, const Vec3& b, const Vec3& x) {
  const Vec3 d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp((x - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (x - (a + t * d)).norm();
}

TEST(Centreline, SamplesComputedPieceByPieceHaveTheBitsOfTheWholeSampling) {
  Rng r(11);
  // Segment counts below, at and above the piece count, so that some pieces have no sample and
  // some segments span several pieces.
  for (const int segments : {1, 2, 3, 7, 8, 9, 240, 1001}) {
    for (const double tension : {0.0, 0.5}) {
      const std::vector<Vec3> c = random_points(r, 9);
      std::vector<Vec3> whole(static_cast<std::size_t>(segments) + 1);
      spline_sample(c, tension, whole);
      Centreline line(9, segments, tension);
      line.update(c);
      // A query first computes a few pieces; the rest are computed when all are asked for.
      line.nearest(c[4]);
      const auto pts = line.points();
      ASSERT_EQ(pts.size(), whole.size());
      for (std::size_t j = 0; j < whole.size(); ++j) ASSERT_EQ(pts[j], whole[j]) << segments << " " << j;
      EXPECT_EQ(line.samples_computed(), segments + 1);
      std::vector<double> arc(whole.size());
      cumulative_arc_length(whole, arc);
      for (std::size_t j = 0; j < arc.size(); ++j) ASSERT_EQ(line.arc_lengths()[j], arc[j]);
    }
  }
}

TEST(Centreline, ArcLengthsAskedFirstHaveTheBitsOfTheWholeSum) {
  // Asked before any query or points(), the sum runs group by group as each group is computed;
  // asked after a query, some groups are computed already. Either way the bits of the whole sum.
  Rng r(14);
  for (const int segments : {1, 2, 9, 240, 1001}) {
    for (const bool query_first : {false, true}) {
      const std::vector<Vec3> c = random_points(r, 9);
      std::vector<Vec3> whole(static_cast<std::size_t>(segments) + 1);
      spline_sample(c, 0.0, whole);
      std::vector<double> arc(whole.size());
      cumulative_arc_length(whole, arc);
      Centreline line(9, segments, 0.0);
      line.update(c);
      if (query_first) line.nearest(c[4]);
      const auto got = line.arc_lengths();
      ASSERT_EQ(got.size(), arc.size());
      for (std::size_t j = 0; j < arc.size(); ++j) ASSERT_EQ(got[j], arc[j]) << segments << " " << j;
      EXPECT_EQ(line.length(), arc.back());
      EXPECT_EQ(line.samples_computed(), segments + 1);
      for (std::size_t j = 0; j < whole.size(); ++j) ASSERT_EQ(line.points()[j], whole[j]) << segments << " " << j;
    }
  }
}

TEST(Centreline, ANearQueryComputesOnlyTheSamplesNearIt) {
  Rng r(12);
  const std::vector<Vec3> c = random_points(r, 9);
  Centreline line(9, 240, 0.0);
  line.update(c);
  line.nearest(c[4] + Vec3(0, 1, 0));
  // Eight pieces of 30 segments: the query needs the pieces either side of control point 4 and
  // perhaps a neighbour whose box reaches it, far from all 241.
  EXPECT_LE(line.samples_computed(), 4 * 30 + 10);
  EXPECT_GE(line.samples_computed(), 30);
}

TEST(Centreline, RunsNearHoldEverySegmentWithinTheRadiusInOrderWithTheirLongest) {
  Rng r(13);
  for (int trial = 0; trial < 40; ++trial) {
    const std::vector<Vec3> c = random_points(r, 5 + trial % 7);
    const int k = static_cast<int>(c.size());
    const int segments = 50 + 37 * trial;
    Centreline lazy(k, segments, 0.2), full(k, segments, 0.2);
    lazy.update(c);
    full.update(c);
    const auto pts = full.points();
    const Vec3 x = pts[static_cast<std::size_t>(r.next_u64() % pts.size())] + Vec3(r.normal(), r.normal(), r.normal());
    const double radius = r.uniform(1.0, 30.0);
    std::vector<WireRun> runs(static_cast<std::size_t>(lazy.run_capacity()));
    const int n = lazy.runs_near(x, radius, runs);
    std::vector<bool> in_run(static_cast<std::size_t>(segments), false);
    int next = 0;
    for (int i = 0; i < n; ++i) {
      const WireRun& w = runs[static_cast<std::size_t>(i)];
      ASSERT_GE(w.first_segment, next) << "runs in increasing, disjoint order";
      for (std::size_t j = 0; j < w.points.size(); ++j)
        ASSERT_EQ(w.points[j], pts[static_cast<std::size_t>(w.first_segment) + j]);
      // Its longest segment, as a pass over its own points finds it (the same bits).
      double longest_sq = 0.0;
      for (std::size_t j = 0; j + 1 < w.points.size(); ++j) {
        in_run[static_cast<std::size_t>(w.first_segment) + j] = true;
        longest_sq = std::max(longest_sq, (w.points[j + 1] - w.points[j]).squaredNorm());
      }
      ASSERT_EQ(std::bit_cast<std::uint64_t>(w.longest_sq), std::bit_cast<std::uint64_t>(longest_sq))
          << "trial " << trial;
      next = w.first_segment + static_cast<int>(w.points.size()) - 1;
    }
    for (int s = 0; s < segments; ++s) {
      const bool near =
          segment_distance(pts[static_cast<std::size_t>(s)], pts[static_cast<std::size_t>(s) + 1], x) <= radius;
      ASSERT_TRUE(!near || in_run[static_cast<std::size_t>(s)]) << "trial " << trial << " segment " << s;
    }
  }
}

TEST(Centreline, ArcLengthTestsSayWhatTheSumSays) {
  Rng r(14);
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<Vec3> c = random_points(r, 9);
    Centreline line(9, 240, 0.0), probe(9, 240, 0.0);
    line.update(c);
    probe.update(c);
    // Points near the ends and in between, and limits either side of the exact value, some
    // exactly at it (the comparison's edge).
    const auto pts = probe.points();
    const std::size_t j = trial % 3 == 0   ? r.next_u64() % 8
                          : trial % 3 == 1 ? 232 + r.next_u64() % 8
                                           : r.next_u64() % 240;
    const Vec3 x = pts[j] + 0.3 * Vec3(r.normal(), r.normal(), r.normal());
    const ClosestPoint cp = line.nearest(x);
    const double arc = probe.arc_length_at(cp);
    const double len = probe.length();
    for (const double d : {-5.0, -1e-9, 0.0, 1e-9, 5.0, 30.0}) {
      const double limit = arc + d;
      EXPECT_EQ(line.arc_length_at_most(cp, limit), arc <= limit) << trial << " " << d;
      const double zone = len - arc + d;
      EXPECT_EQ(line.within_of_end(cp, zone), arc >= len - zone) << trial << " " << d;
    }
  }
}

TEST(Centreline, AChordFarFromTheEndsDecidesTheRulesWithoutTheWholeWire) {
  Rng r(15);
  const std::vector<Vec3> c = random_points(r, 9);
  Centreline line(9, 240, 0.0);
  line.update(c);
  const ClosestPoint cp = line.nearest(c[4]);
  const int before = line.samples_computed();
  EXPECT_FALSE(line.arc_length_at_most(cp, 20.0));
  EXPECT_FALSE(line.within_of_end(cp, 5.0));
  EXPECT_EQ(line.samples_computed(), before);
}

// Each build of nearest()'s ranking beside Scalar (support/simd_builds.hpp), compared with it: the
// closest point's bits and the work counted, for points on, near and far from wires of every
// segment count around the AVX-512 build's eight lanes, ties (a query on a sample) included.
class CentrelineBuild : public testing::TestWithParam<SimdBuild> {};

TEST_P(CentrelineBuild, NearestHasTheScalarBuildsBits) {
  const SimdBuild b = GetParam();
  SH_SKIP_UNLESS_CPU_HAS(b);
  Rng r(41);
  int queries = 0;
  for (const int segments : {1, 2, 7, 8, 9, 15, 16, 17, 240, 1001}) {
    const std::vector<Vec3> c = random_points(r, 9);
    Centreline line(9, segments, 0.5);
    line.update(c);
    const auto pts = line.points();
    for (int q = 0; q < 200; ++q) {
      const Vec3 x =
          q % 4 == 0 ? pts[static_cast<std::size_t>(q) % pts.size()]
                     : Vec3(r.uniform(-20, 220), r.uniform(-60, 60), r.uniform(-60, 60)) / (q % 4 == 1 ? 1.0 : 50.0);
      QueryWork work_scalar, work_built;
      ClosestPoint scalar, built;
      {
        const SimdBuildOverride use(SimdBuild::Scalar);
        scalar = line.nearest(x, &work_scalar);
      }
      {
        const SimdBuildOverride use(b);
        built = line.nearest(x, &work_built);
      }
      ASSERT_EQ(built.segment, scalar.segment) << simd_build_name(b) << ", " << segments << " segments, query " << q;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(built.t), std::bit_cast<std::uint64_t>(scalar.t));
      ASSERT_EQ(std::bit_cast<std::uint64_t>(built.distance), std::bit_cast<std::uint64_t>(scalar.distance));
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(std::bit_cast<std::uint64_t>(built.point[k]), std::bit_cast<std::uint64_t>(scalar.point[k]));
        ASSERT_EQ(std::bit_cast<std::uint64_t>(built.tangent[k]), std::bit_cast<std::uint64_t>(scalar.tangent[k]));
      }
      ASSERT_EQ(work_built.boxes, work_scalar.boxes);
      ASSERT_EQ(work_built.segments, work_scalar.segments);
      ++queries;
    }
  }
  EXPECT_EQ(queries, 2000);
}

INSTANTIATE_TEST_SUITE_P(SimdBuilds, CentrelineBuild, test::kWiderSimdBuilds, test::SimdBuildParamName{});

}  // namespace
}  // namespace sh
