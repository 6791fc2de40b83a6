#include "steadyhand/engine/spline.hpp"

#include "steadyhand/engine/rng.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace sh {
namespace {

std::vector<Vec3> random_points(Rng& r, int k) {
  std::vector<Vec3> p;
  for (int i = 0; i < k; ++i) p.emplace_back(r.uniform(-50, 50), r.uniform(-50, 50), r.uniform(-50, 50));
  return p;
}

TEST(Spline, PassesThroughControlPoints) {
  Rng r(1);
  for (double tension : {0.0, 0.3, 0.9}) {
    const auto p = random_points(r, 7);
    for (int i = 0; i < 7; ++i) EXPECT_LT((spline_position(p, tension, i) - p[i]).norm(), 1e-12) << i;
  }
}

TEST(Spline, TangentFormulaAtControlPoints) {
  Rng r(2);
  for (double tension : {0.0, 0.5}) {
    const auto p = random_points(r, 6);
    const double k = 0.5 * (1.0 - tension);
    for (int i = 1; i < 5; ++i)
      EXPECT_LT((spline_derivative(p, tension, i) - k * (p[i + 1] - p[i - 1])).norm(), 1e-12) << i;
    // Reflection padding: m_0 = (1 − τ)(P_1 − P_0), m_{K−1} = (1 − τ)(P_{K−1} − P_{K−2}).
    EXPECT_LT((spline_derivative(p, tension, 0) - (1 - tension) * (p[1] - p[0])).norm(), 1e-12);
    EXPECT_LT((spline_derivative(p, tension, 5) - (1 - tension) * (p[5] - p[4])).norm(), 1e-12);
  }
}

TEST(Spline, DerivativeMatchesFiniteDifference) {
  Rng r(3);
  const auto p = random_points(r, 5);
  for (double u : {0.1, 0.77, 1.5, 2.25, 3.9}) {
    const double h = 1e-6;
    const Vec3 fd = (spline_position(p, 0.2, u + h) - spline_position(p, 0.2, u - h)) / (2 * h);
    EXPECT_LT((spline_derivative(p, 0.2, u) - fd).norm(), 1e-6) << u;
  }
}

TEST(Spline, CollinearEvenlySpacedIsStraightUniformLine) {
  const Vec3 a(1, 2, 3), h(10, -5, 2);
  std::vector<Vec3> p;
  for (int i = 0; i < 5; ++i) p.push_back(a + i * h);
  for (double u = 0; u <= 4.0; u += 0.125) {
    // Catmull–Rom: exactly the line at uniform speed, ends included (reflection padding).
    EXPECT_LT((spline_position(p, 0.0, u) - (a + u * h)).norm(), 1e-12) << u;
    EXPECT_LT((spline_derivative(p, 0.0, u) - h).norm(), 1e-12) << u;
    // Other tensions: still on the line.
    const Vec3 q = spline_position(p, 0.6, u) - a;
    EXPECT_LT((q - q.dot(h.normalized()) * h.normalized()).norm(), 1e-12) << u;
  }
}

TEST(Spline, SampleEndsAndSpacing) {
  Rng r(4);
  const auto p = random_points(r, 6);
  std::vector<Vec3> out(51);
  spline_sample(p, 0.0, out);
  EXPECT_EQ(out.front(), p.front());
  EXPECT_EQ(out.back(), p.back());
  for (int j = 0; j < 51; ++j) EXPECT_EQ(out[j], spline_position(p, 0.0, j * 5.0 / 50.0)) << j;
  // Every tenth sample is a control point.
  for (int i = 0; i < 6; ++i) EXPECT_LT((out[10 * i] - p[i]).norm(), 1e-12);
}

TEST(Spline, ClampsParameter) {
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 1, 0), Vec3(3, 1, 1)};
  EXPECT_EQ(spline_position(p, 0.0, -1.0), p[0]);
  EXPECT_LT((spline_position(p, 0.0, 7.0) - p[3]).norm(), 1e-15);
}

}  // namespace
}  // namespace sh
