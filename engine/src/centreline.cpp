#include "steadyhand/engine/centreline.hpp"

#include "segment_math.hpp"
#include "steadyhand/base/simd_build.hpp"
#include "steadyhand/base/simd_intrinsics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sh {

using namespace detail;

namespace {

double l1(const Vec3& v) noexcept { return std::abs(v.x()) + std::abs(v.y()) + std::abs(v.z()); }

// nearest()'s ranking of segments first … end − 1 (points pts[first … end]): seg_closest's d² of
// each, taken in index order. The scalar build, and every build's but AVX-512's.
void rank_segments_scalar(const Vec3* pts, int first, int end, const Vec3& x, double& best_d2, int& best) noexcept {
  for (int i = first; i < end; ++i) {
    const auto u = static_cast<std::size_t>(i);
    take_nearer(i, seg_closest(pts[u], pts[u + 1], x).d2, best_d2, best);
  }
}

#if SH_HAVE_SIMD_BUILDS
SH_AVX512_BEGIN
// The same, eight segments at a time, lane k segment i + k: seg_closest's operations lane by lane
// (its branches as a mask, maxpd and minpd: dd > 0 ? q : 0, then t > 0 ? t : 0 with a NaN to 0,
// then t < 1 ? t : 1, which is t > 1 ? 1 : t once t is no NaN), so the same d²; then taken in
// index order as the scalar build takes them (tests/engine/test_centreline.cpp compares them).
[[gnu::target("avx512f,avx512cd,avx512dq,avx512vl")]] void rank_segments_avx512(const Vec3* pts, int first, int end,
                                                                                const Vec3& x, double& best_d2,
                                                                                int& best) noexcept {
  const __m512d x0 = _mm512_set1_pd(x.x()), x1 = _mm512_set1_pd(x.y()), x2 = _mm512_set1_pd(x.z());
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  // The x coordinates of eight consecutive points (three doubles each).
  const __m512i stride = _mm512_set_epi64(21, 18, 15, 12, 9, 6, 3, 0);
  for (int i = first; i < end; i += 8) {
    const int m = std::min(8, end - i);
    const auto lanes = static_cast<__mmask8>((1U << m) - 1U);
    const double* a = pts[static_cast<std::size_t>(i)].data();
    const double* b = a + 3;
    const __m512d ax = _mm512_mask_i64gather_pd(zero, lanes, stride, a, 8);
    const __m512d ay = _mm512_mask_i64gather_pd(zero, lanes, stride, a + 1, 8);
    const __m512d az = _mm512_mask_i64gather_pd(zero, lanes, stride, a + 2, 8);
    const __m512d dx = _mm512_sub_pd(_mm512_mask_i64gather_pd(zero, lanes, stride, b, 8), ax);
    const __m512d dy = _mm512_sub_pd(_mm512_mask_i64gather_pd(zero, lanes, stride, b + 1, 8), ay);
    const __m512d dz = _mm512_sub_pd(_mm512_mask_i64gather_pd(zero, lanes, stride, b + 2, 8), az);
    const __m512d wx = _mm512_sub_pd(x0, ax), wy = _mm512_sub_pd(x1, ay), wz = _mm512_sub_pd(x2, az);
    const __m512d dd =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), _mm512_mul_pd(dz, dz));
    const __m512d wd =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(wx, dx), _mm512_mul_pd(wy, dy)), _mm512_mul_pd(wz, dz));
    __m512d t = _mm512_maskz_div_pd(_mm512_cmp_pd_mask(dd, zero, _CMP_GT_OQ), wd, dd);
    t = _mm512_min_pd(_mm512_max_pd(t, zero), one);
    const __m512d ex = _mm512_sub_pd(x0, _mm512_add_pd(ax, _mm512_mul_pd(t, dx)));
    const __m512d ey = _mm512_sub_pd(x1, _mm512_add_pd(ay, _mm512_mul_pd(t, dy)));
    const __m512d ez = _mm512_sub_pd(x2, _mm512_add_pd(az, _mm512_mul_pd(t, dz)));
    const __m512d d2 =
        _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(ex, ex), _mm512_mul_pd(ey, ey)), _mm512_mul_pd(ez, ez));
    // Only lanes that could be taken go to the scalar rule (d² <= best; NaNs never).
    __mmask8 maybe = _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_set1_pd(best_d2), _CMP_LE_OQ);
    if (maybe == 0) continue;
    alignas(64) double v[8];
    _mm512_store_pd(v, d2);
    for (int k = 0; k < m; ++k)
      if ((maybe >> k) & 1U) take_nearer(i + k, v[k], best_d2, best);
  }
}
SH_AVX512_END
#endif

using RankSegments = void (*)(const Vec3*, int, int, const Vec3&, double&, int&) noexcept;

// The ranking of build b (chosen_simd_build's).
RankSegments rank_segments_of(SimdBuild b) noexcept {
#if SH_HAVE_SIMD_BUILDS
  if (b == SimdBuild::Avx512) return &rank_segments_avx512;
#endif
  static_cast<void>(b);
  return &rank_segments_scalar;
}

}  // namespace

Centreline::Centreline(int control_points, int segments, double tension)
    : k_(std::max(control_points, 2)), n_(std::max(segments, 1) + 1), tension_(tension) {
  ctrl_.resize(static_cast<std::size_t>(k_));
  pieces_.resize(static_cast<std::size_t>(k_ - 1));
  piece_lo_.resize(pieces_.size());
  piece_hi_.resize(pieces_.size());
  // Segment j belongs to the piece of its first sample; the pieces of the samples never decrease
  // along the polyline (u_j grows with j), so each group is one run of segments.
  for (int j = 0; j + 1 < n_; ++j) {
    const int piece = spline_piece_of(spline_sample_u(j, k_, n_), k_);
    if (groups_.empty() || groups_.back().piece != piece) {
      if (!groups_.empty()) groups_.back().end_segment = j;
      groups_.push_back(Group{piece, j, j + 1, Vec3::Zero(), Vec3::Zero()});
    }
  }
  groups_.back().end_segment = n_ - 1;
  // Each sample's parameter on its piece, as spline_sample computes it: constant for the pathway.
  local_s_.assign(static_cast<std::size_t>(n_), 0.0);
  for (const Group& g : groups_)
    for (int j = g.first_segment; j < g.end_segment; ++j)
      local_s_[static_cast<std::size_t>(j)] = spline_sample_u(j, k_, n_) - static_cast<double>(g.piece);
  pts_.resize(static_cast<std::size_t>(n_));
  arc_.resize(static_cast<std::size_t>(n_));
  ready_.assign(groups_.size(), 0);
  longest_sq_.assign(groups_.size(), -1.0);
  lb_.resize(groups_.size());
}

void Centreline::update(std::span<const Vec3> ctrl) noexcept {
  std::copy(ctrl.begin(), ctrl.begin() + std::min<std::ptrdiff_t>(k_, std::ssize(ctrl)), ctrl_.begin());
  length_bound_ = 0.0;
  max_abs_ = 0.0;
  // Each piece's Bézier control points a, a + b/3, a + (2b + c)/3 and p1 bound it (convex hull).
  // Its box is widened by far more than the rounding of those points and of Horner's rule (a few
  // ulps of the coefficients' size), so it holds every computed sample of the piece. (So a third
  // is a product by 1/3, an ulp off a division, well inside the widening.)
  constexpr double kThird = 1.0 / 3.0;
  for (int i = 0; i + 1 < k_; ++i) {
    const auto u = static_cast<std::size_t>(i);
    SplinePiece& p = pieces_[u];
    p = spline_piece(ctrl_, tension_, i);
    const Vec3 b1 = p.a + p.b * kThird;
    const Vec3 b2 = p.a + (2.0 * p.b + p.c) * kThird;
    length_bound_ += l1(b1 - p.a) + l1(b2 - b1) + l1(p.p1 - b2);
    const double size = p.a.cwiseAbs().maxCoeff() + p.b.cwiseAbs().maxCoeff() + p.c.cwiseAbs().maxCoeff() +
                        p.d.cwiseAbs().maxCoeff() + p.p1.cwiseAbs().maxCoeff();
    max_abs_ = std::max(max_abs_, size);
    const Vec3 pad = Vec3::Constant(1e-9 * (1.0 + size));
    piece_lo_[u] = p.a.cwiseMin(b1).cwiseMin(b2).cwiseMin(p.p1) - pad;
    piece_hi_[u] = p.a.cwiseMax(b1).cwiseMax(b2).cwiseMax(p.p1) + pad;
  }
  // The groups' first samples, and the last point: every group's box holds its last sample, the
  // next group's first, which lies on the next piece.
  for (const Group& g : groups_)
    pts_[static_cast<std::size_t>(g.first_segment)] =
        spline_sample_at(ctrl_, pieces_[static_cast<std::size_t>(g.piece)], g.piece, g.first_segment, n_);
  pts_[static_cast<std::size_t>(n_ - 1)] = ctrl_[static_cast<std::size_t>(k_ - 1)];
  samples_computed_ = static_cast<int>(groups_.size()) + 1;
  for (Group& g : groups_) {
    const Vec3& end = pts_[static_cast<std::size_t>(g.end_segment)];
    g.lo = piece_lo_[static_cast<std::size_t>(g.piece)].cwiseMin(end);
    g.hi = piece_hi_[static_cast<std::size_t>(g.piece)].cwiseMax(end);
  }
  std::fill(ready_.begin(), ready_.end(), 0);
  std::fill(longest_sq_.begin(), longest_sq_.end(), -1.0);
  all_ready_ = false;
  arc_ready_ = false;
}

void Centreline::materialise(int gi) const noexcept {
  unsigned char& ready = ready_[static_cast<std::size_t>(gi)];
  if (ready != 0) return;
  const Group& g = groups_[static_cast<std::size_t>(gi)];
  const SplinePiece& p = pieces_[static_cast<std::size_t>(g.piece)];
  const auto j0 = static_cast<std::size_t>(g.first_segment) + 1;
  const auto count = static_cast<std::size_t>(g.end_segment - g.first_segment - 1);
  spline_piece_at_each(p, std::span<const double>(local_s_).subspan(j0, count),
                       std::span<Vec3>(pts_).subspan(j0, count));
  samples_computed_ += g.end_segment - g.first_segment - 1;
  ready = 1;
}

void Centreline::materialise_all() const noexcept {
  if (all_ready_) return;
  for (int g = 0; g < static_cast<int>(groups_.size()); ++g) materialise(g);
  all_ready_ = true;
}

std::span<const Vec3> Centreline::points() const noexcept {
  materialise_all();
  return {pts_.data(), pts_.size()};
}

std::span<const double> Centreline::arc_lengths() const noexcept {
  if (!arc_ready_) {
    // cumulative_arc_length's sum, group by group as each group's samples are computed: the sum's
    // chain of dependent additions then overlaps the next group's evaluation. (A group's last
    // segment ends at the next group's first sample, which update() computed.)
    arc_[0] = 0.0;
    for (int g = 0; g < static_cast<int>(groups_.size()); ++g) {
      materialise(g);
      const Group& gr = groups_[static_cast<std::size_t>(g)];
      extend_arc_length(pts_, arc_, static_cast<std::size_t>(gr.first_segment),
                        static_cast<std::size_t>(gr.end_segment));
    }
    all_ready_ = true;
    arc_ready_ = true;
  }
  return {arc_.data(), arc_.size()};
}

ClosestPoint Centreline::nearest(const Vec3& x, QueryWork* work) const noexcept {
  const int ng = static_cast<int>(groups_.size());
  if (!x.allFinite()) {
    // The pruning argument needs finite distances; a non-finite query takes the plain path.
    ClosestPoint cp = closest_point_exhaustive(points(), x);
    cp.arc_length = std::numeric_limits<double>::quiet_NaN();
    if (work != nullptr) work->segments += n_ - 1;
    return cp;
  }
  int segments = 0;
  int best = std::numeric_limits<int>::max();
  double best_d2 = kInf;
  const RankSegments rank_segments = rank_segments_of(chosen_simd_build());
  auto rank = [&](int gi) noexcept {
    materialise(gi);
    const Group& g = groups_[static_cast<std::size_t>(gi)];
    rank_segments(pts_.data(), g.first_segment, g.end_segment, x, best_d2, best);
    segments += g.end_segment - g.first_segment;
  };
  // The group of the nearest box first, so that the bound is tight; then every group whose box
  // could hold a segment as near as the best, in index order.
  int first = 0;
  for (int g = 0; g < ng; ++g) {
    const Group& gr = groups_[static_cast<std::size_t>(g)];
    lb_[static_cast<std::size_t>(g)] = box_d2(gr.lo, gr.hi, x);
    if (lb_[static_cast<std::size_t>(g)] < lb_[static_cast<std::size_t>(first)]) first = g;
  }
  rank(first);
  for (int g = 0; g < ng; ++g)
    if (g != first && lb_[static_cast<std::size_t>(g)] <= prune_threshold(best_d2)) rank(g);
  if (work != nullptr) {
    work->boxes += ng;
    work->segments += segments;
  }
  const auto b = static_cast<std::size_t>(best);
  ClosestPoint cp = finish(pts_[b], pts_[b + 1], best, 0.0, x);
  cp.arc_length = std::numeric_limits<double>::quiet_NaN();
  return cp;
}

double Centreline::arc_length_at(const ClosestPoint& cp) const noexcept {
  if (cp.segment < 0 || cp.segment + 1 >= n_) return 0.0;
  const std::span<const double> arc = arc_lengths();
  const auto s = static_cast<std::size_t>(cp.segment);
  // finish()'s expression, so the bits of the searches' arc_length.
  return arc[s] + cp.t * seg_length(pts_[s], pts_[s + 1]);
}

// The computed arc length of a point is its polyline length to within a relative 1e-12 (n ≤ 5001
// roundings of ε = 1.1e-16 each), and that length is never below the chord; the chord itself is
// computed to within a few ulps of the coordinates. So a chord longer than the limit by the
// margin decides the comparison without the sum.
bool Centreline::arc_length_at_most(const ClosestPoint& cp, double limit) const noexcept {
  if (cp.segment >= 0 && (cp.point - pts_[0]).norm() > limit + chord_margin()) return false;
  return arc_length_at(cp) <= limit;
}

bool Centreline::within_of_end(const ClosestPoint& cp, double zone) const noexcept {
  if (cp.segment >= 0 && (pts_[static_cast<std::size_t>(n_ - 1)] - cp.point).norm() > zone + chord_margin())
    return false;
  return arc_length_at(cp) >= length() - zone;
}

double Centreline::progress_at(const ClosestPoint& cp) const noexcept {
  if (cp.segment < 0) return 0.0;
  const double len = length();
  return len > 0 ? std::clamp(arc_length_at(cp) / len, 0.0, 1.0) : 0.0;
}

// Squared lengths are at least +0 and a NaN one is never the largest, so the largest is the same in
// any order: four at a time, in four independent chains.
double longest_segment_sq(std::span<const Vec3> points) noexcept {
  double m[4] = {0.0, 0.0, 0.0, 0.0};
  std::size_t i = 1;
  for (; i + 3 < points.size(); i += 4)
    for (std::size_t k = 0; k < 4; ++k) m[k] = std::max(m[k], (points[i + k] - points[i + k - 1]).squaredNorm());
  for (; i < points.size(); ++i) m[0] = std::max(m[0], (points[i] - points[i - 1]).squaredNorm());
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

// Group gi's longest segment, computed once an update for every query on the wire.
double Centreline::group_longest_sq(int gi) const noexcept {
  double& longest = longest_sq_[static_cast<std::size_t>(gi)];
  if (longest >= 0.0) return longest;
  const Group& g = groups_[static_cast<std::size_t>(gi)];
  longest = longest_segment_sq({&pts_[static_cast<std::size_t>(g.first_segment)],
                                static_cast<std::size_t>(g.end_segment - g.first_segment) + 1});
  return longest;
}

int Centreline::runs_near(const Vec3& x, double radius, std::span<WireRun> out, QueryWork* work) const noexcept {
  int count = 0;
  if (!x.allFinite()) return 0;
  if (work != nullptr) work->boxes += static_cast<int>(groups_.size());
  const double r2 = radius * radius * (1.0 + 1e-9) + 1e-12;
  for (int gi = 0; gi < static_cast<int>(groups_.size()) && count < static_cast<int>(out.size()); ++gi) {
    const Group& g = groups_[static_cast<std::size_t>(gi)];
    if (box_d2(g.lo, g.hi, x) > r2) continue;
    materialise(gi);
    const int n_seg = g.end_segment - g.first_segment;
    WireRun* prev = count > 0 ? &out[static_cast<std::size_t>(count - 1)] : nullptr;
    if (prev != nullptr && prev->first_segment + static_cast<int>(prev->points.size()) - 1 == g.first_segment) {
      // Adjacent to the previous run: one longer run over the same contiguous samples.
      // Its longest segment: std::max over the groups' is std::max over their segments in order.
      prev->points = {prev->points.data(), prev->points.size() + static_cast<std::size_t>(n_seg)};
      prev->longest_sq = std::max(prev->longest_sq, group_longest_sq(gi));
    } else {
      out[static_cast<std::size_t>(count++)] = {
          g.first_segment,
          {&pts_[static_cast<std::size_t>(g.first_segment)], static_cast<std::size_t>(n_seg) + 1},
          group_longest_sq(gi)};
    }
  }
  return count;
}

}  // namespace sh
