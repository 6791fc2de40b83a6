#include "steadyhand/engine/closest_point.hpp"

#include "steadyhand/engine/pathway.hpp"
#include "steadyhand/engine/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace sh {
namespace {

void expect_identical(const ClosestPoint& a, const ClosestPoint& b) {
  EXPECT_EQ(a.segment, b.segment);
  EXPECT_EQ(a.t, b.t);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.point[k], b.point[k]);
    EXPECT_EQ(a.tangent[k], b.tangent[k]);
  }
  EXPECT_EQ(a.distance, b.distance);
  EXPECT_EQ(a.arc_length, b.arc_length);
}

TEST(ClosestPoint, SimpleClosedForms) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  ClosestPoint c = closest_point_exhaustive(pts, Vec3(4, 3, 0));
  EXPECT_EQ(c.segment, 0);
  EXPECT_DOUBLE_EQ(c.t, 0.4);
  EXPECT_EQ(c.point, Vec3(4, 0, 0));
  EXPECT_EQ(c.tangent, Vec3(1, 0, 0));
  EXPECT_DOUBLE_EQ(c.distance, 3.0);
  EXPECT_DOUBLE_EQ(c.arc_length, 4.0);
  c = closest_point_exhaustive(pts, Vec3(12, 7, 1));
  EXPECT_EQ(c.segment, 1);
  EXPECT_DOUBLE_EQ(c.t, 0.7);
  EXPECT_EQ(c.tangent, Vec3(0, 1, 0));
  EXPECT_DOUBLE_EQ(c.distance, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(c.arc_length, 17.0);
  // Beyond the start: clamped to t = 0.
  c = closest_point_exhaustive(pts, Vec3(-5, -1, 0));
  EXPECT_EQ(c.segment, 0);
  EXPECT_EQ(c.t, 0.0);
}

TEST(ClosestPoint, TieGoesToTheLowestSegment) {
  // The corner point (10,0,0) belongs to segments 0 (t = 1) and 1 (t = 0) at equal distance.
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 10, 0)};
  const Vec3 x(13, -3, 0);
  const ClosestPoint e = closest_point_exhaustive(pts, x);
  EXPECT_EQ(e.segment, 0);
  EXPECT_EQ(e.t, 1.0);
  ClosestPointIndex idx(3);
  idx.rebuild(pts);
  expect_identical(idx.query(x), e);
  expect_identical(idx.query(x, 1), e);
  // A polyline that doubles back over itself: equal distances on segments 0 and 2.
  const std::vector<Vec3> back = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 0, 0.0), Vec3(0, 0, 0)};
  idx = ClosestPointIndex(4);
  idx.rebuild(back);
  const ClosestPoint b = closest_point_exhaustive(back, Vec3(5, 2, 0));
  EXPECT_EQ(b.segment, 0);
  expect_identical(idx.query(Vec3(5, 2, 0), 2), b);
}

TEST(ClosestPoint, IndexAndLazyCentrelineMatchExhaustiveOnDeformedPathways) {
  // Random deformed pathways (two segment counts, so the tree has both full and padded leaves)
  // and thousands of queries: near the wire, far away, exactly on sample points. The lazy
  // pathway is stepped before every query, so each query starts with no sample computed.
  Rng r(2024);
  int queries = 0;
  for (int trial = 0; trial < 12; ++trial) {
    PathwaySpec s;
    s.name = "rand";
    s.segments = trial % 2 ? 1000 : 397;
    s.tension = r.uniform(0.0, 0.8);
    s.walk.seed = 1000 + static_cast<std::uint64_t>(trial);
    s.walk.speed_mm_s = 200.0;  // deform quickly
    for (int i = 0; i < 8; ++i) s.points.emplace_back(30.0 * i, r.uniform(-40, 40), r.uniform(-40, 40));
    Pathway lazy(s), full(s);
    for (int n = 0; n < 200; ++n) lazy.step(1e-2), full.step(1e-2);
    ClosestPointIndex index(s.segments + 1);
    int hint = -1;
    for (int q = 0; q < 400; ++q) {
      lazy.step(1e-4);
      full.step(1e-4);
      const auto pts = full.centreline_points();
      index.rebuild(pts);
      Vec3 x;
      if (q % 10 == 0) {
        x = pts[static_cast<std::size_t>(r.next_u64() % pts.size())];  // exactly on the polyline
      } else if (q % 10 == 1) {
        x = Vec3(r.uniform(-300, 500), r.uniform(-300, 300), r.uniform(-300, 300));  // far
      } else {
        const Vec3& c = pts[static_cast<std::size_t>(r.next_u64() % pts.size())];
        x = c + Vec3(r.normal(), r.normal(), r.normal()) * 6.0;
      }
      const ClosestPoint e = closest_point_exhaustive(pts, x);
      ClosestPoint n = lazy.nearest(x);
      EXPECT_TRUE(std::isnan(n.arc_length));
      ASSERT_EQ(e.segment, n.segment) << "trial " << trial << " query " << q;
      n.arc_length = lazy.arc_length_at(n);
      expect_identical(n, e);
      expect_identical(lazy.closest_point(x), e);
      expect_identical(index.query(x), e);
      expect_identical(index.query(x, hint), e);
      expect_identical(index.query(x, static_cast<int>(r.next_u64() % pts.size())), e);
      hint = e.segment;
      ++queries;
    }
    // Computed piece by piece, the centreline has the bits of the whole sampling.
    for (std::size_t j = 0; j < full.centreline_points().size(); ++j)
      ASSERT_EQ(lazy.centreline_points()[j], full.centreline_points()[j]) << j;
  }
  EXPECT_EQ(queries, 4800);
}

TEST(ClosestPoint, ArcLengthsAgree) {
  Rng r(8);
  std::vector<Vec3> pts;
  for (int i = 0; i < 50; ++i) pts.emplace_back(r.uniform(0, 100), r.uniform(0, 100), r.uniform(0, 100));
  std::vector<double> arc(pts.size());
  cumulative_arc_length(pts, arc);
  ClosestPointIndex idx(64);
  idx.rebuild(pts);
  for (std::size_t j = 0; j < pts.size(); ++j) EXPECT_EQ(idx.arc_lengths()[j], arc[j]);
  const ClosestPoint c = closest_point_exhaustive(pts, Vec3(50, 50, 50));
  EXPECT_EQ(c.arc_length,
            arc[static_cast<std::size_t>(c.segment)] + c.t * (pts[c.segment + 1] - pts[c.segment]).norm());
}

TEST(ClosestPoint, CumulativeArcLengthIsTheOneByOneSumBitForBit) {
  // Odd and even segment counts (the lengths go two to an instruction, the last alone), a
  // repeated point (a zero length) and points far apart in magnitude.
  Rng r(9);
  for (const int n : {1, 2, 3, 4, 5, 17, 240, 241}) {
    std::vector<Vec3> pts;
    for (int i = 0; i < n; ++i) pts.emplace_back(r.uniform(-1e3, 1e3), r.uniform(-1, 1), r.uniform(-1e-3, 1e-3));
    if (n > 2) pts[1] = pts[0];
    std::vector<double> arc(pts.size(), -1.0);
    cumulative_arc_length(pts, arc);
    double sum = 0.0;
    ASSERT_EQ(arc[0], 0.0);
    for (std::size_t j = 0; j + 1 < pts.size(); ++j) {
      const Vec3 d = pts[j + 1] - pts[j];
      sum += std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z());
      ASSERT_EQ(arc[j + 1], sum) << n << " " << j;
    }
  }
}

TEST(ClosestPoint, DegenerateInputs) {
  EXPECT_EQ(closest_point_exhaustive(std::vector<Vec3>{Vec3(1, 2, 3)}, Vec3::Zero()).segment, -1);
  ClosestPointIndex idx(10);
  idx.rebuild(std::vector<Vec3>(11, Vec3::Zero()));  // too many points: empty index
  EXPECT_EQ(idx.query(Vec3::Zero()).segment, -1);
  // Zero-length segments: tangent +z, t = 0.
  const std::vector<Vec3> same(5, Vec3(1, 1, 1));
  idx.rebuild(same);
  const ClosestPoint c = idx.query(Vec3(2, 1, 1));
  expect_identical(c, closest_point_exhaustive(same, Vec3(2, 1, 1)));
  EXPECT_EQ(c.segment, 0);
  EXPECT_EQ(c.tangent, Vec3::UnitZ());
  // A non-finite query takes the exhaustive path.
  const Vec3 nan_x(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  EXPECT_EQ(idx.query(nan_x).segment, closest_point_exhaustive(same, nan_x).segment);
}

}  // namespace
}  // namespace sh
