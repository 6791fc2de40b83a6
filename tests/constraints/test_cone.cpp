// The closed-form projections of section II-B equal the brute-force arg-min over the set.
#include "steadyhand/constraints/cone.hpp"

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace sh {
namespace {

// Dense search over C = {w : angle(w, p) <= theta, |w| <= radius}, parameterised as
// w = s (cos φ p̂ + sin φ (cos ψ e1 + sin ψ e2)), then two rounds of local refinement.
Vec3 brute_force_projection(const Vec3& zc, const Vec3& p, double theta, double radius) {
  const Vec3 ph = p.normalized();
  const Vec3 e1 = ph.unitOrthogonal();
  const Vec3 e2 = ph.cross(e1);
  const auto point = [&](double s, double phi, double psi) {
    return Vec3(s * (std::cos(phi) * ph + std::sin(phi) * (std::cos(psi) * e1 + std::sin(psi) * e2)));
  };
  double best = std::numeric_limits<double>::infinity();
  double bs = 0, bphi = 0, bpsi = 0;
  const auto search = [&](double s0, double s1, double f0, double f1, double g0, double g1, int n) {
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j)
        for (int l = 0; l <= n; ++l) {
          const double s = std::clamp(s0 + (s1 - s0) * i / n, 0.0, radius);
          const double f = std::clamp(f0 + (f1 - f0) * j / n, 0.0, theta);
          const double g = g0 + (g1 - g0) * l / n;
          const double d = (point(s, f, g) - zc).squaredNorm();
          if (d < best) best = d, bs = s, bphi = f, bpsi = g;
        }
  };
  search(0, radius, 0, theta, 0, 2 * std::numbers::pi, 32);
  double hs = radius / 32, hf = theta / 32 + 1e-3, hg = 2 * std::numbers::pi / 32;
  for (int round = 0; round < 6; ++round) {
    search(bs - hs, bs + hs, bphi - hf, bphi + hf, bpsi - hg, bpsi + hg, 12);
    hs /= 5, hf /= 5, hg /= 5;
  }
  return point(bs, bphi, bpsi);
}

bool in_set(const Vec3& w, const Vec3& p, double theta, double radius) {
  return w.norm() <= radius * (1 + 1e-12) && (w.norm() == 0.0 || angle_between(w, p) <= theta + 1e-9);
}

void expect_is_projection(const Vec3& zc, const Vec3& p, double theta, double radius, const char* what) {
  SCOPED_TRACE(what);
  const ConeProjection got = project_cone(zc, p, theta, radius);
  ASSERT_TRUE(in_set(got.z, p, theta, radius)) << got.z.transpose();
  const Vec3 brute = brute_force_projection(zc, p, theta, radius);
  // The closed form is never beaten by any point of the set, and coincides with the search's best.
  EXPECT_LE((got.z - zc).norm(), (brute - zc).norm() + 1e-9);
  EXPECT_NEAR((got.z - brute).norm(), 0.0, 1e-4 * std::max(1.0, radius));
}

TEST(ConeProjection, EqualsTheBruteForceArgMinOverTheSet) {
  test::Random r(11);
  for (int i = 0; i < 150; ++i) {
    const Vec3 p = r.unit3() * r.uniform(0.1, 5.0);
    const double theta = i % 10 == 0 ? 0.0 : (i % 10 == 1 ? std::numbers::pi / 2 : r.uniform(0.0, 1.5));
    const double radius = r.uniform(0.2, 4.0);
    const Vec3 zc = r.normal3(r.uniform(0.1, 3.0) * radius);
    expect_is_projection(zc, p, theta, radius, "random");
  }
}

TEST(ConeProjection, CoversEveryBranch) {
  const Vec3 p(0, 0, 2);
  const double theta = 0.4, radius = 3.0;
  // inside
  EXPECT_EQ(project_cone(Vec3(0.1, 0, 1), p, theta, radius).branch, ConeCase::Inside);
  expect_is_projection(Vec3(0.1, 0, 1), p, theta, radius, "inside");
  // within the angle, beyond the radius
  const ConeProjection far = project_cone(Vec3(0.5, 0, 10), p, theta, radius);
  EXPECT_EQ(far.branch, ConeCase::Truncated);
  EXPECT_NEAR(far.z.norm(), radius, 1e-12);
  expect_is_projection(Vec3(0.5, 0, 10), p, theta, radius, "beyond radius");
  // outside the angle: onto the edge
  const ConeProjection edge = project_cone(Vec3(2, 0, 1), p, theta, radius);
  EXPECT_EQ(edge.branch, ConeCase::Edge);
  EXPECT_NEAR(angle_between(edge.z, p), theta, 1e-12);
  expect_is_projection(Vec3(2, 0, 1), p, theta, radius, "edge");
  // outside the angle and beyond the radius
  expect_is_projection(Vec3(20, 0, 10), p, theta, radius, "edge beyond radius");
  // exactly on the edge
  const Vec3 on_edge = 2.0 * Vec3(std::sin(theta), 0, std::cos(theta));
  EXPECT_NEAR((project_cone(on_edge, p, theta, radius).z - on_edge).norm(), 0.0, 1e-12);
  // behind the edge (retraction): zero
  EXPECT_EQ(project_cone(Vec3(1, 0, -1), p, theta, radius).branch, ConeCase::Zero);
  expect_is_projection(Vec3(1, 0, -1), p, theta, radius, "behind");
  // anti-parallel: zero
  const ConeProjection anti = project_cone(Vec3(0, 0, -1), p, theta, radius);
  EXPECT_EQ(anti.branch, ConeCase::Zero);
  EXPECT_EQ(anti.z, Vec3::Zero());
  // no penetration: zero
  EXPECT_EQ(project_cone(Vec3(1, 1, 1), Vec3(0, 0, 1e-10), theta, radius).z, Vec3::Zero());
}

TEST(ConeProjection, ThetaZeroIsTheRayAlongThePenetration) {
  test::Random r(3);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p = r.unit3();
    const Vec3 zc = r.normal3();
    const Vec3 z = project_cone(zc, p, 0.0, 2.0).z;
    EXPECT_NEAR(z.cross(p).norm(), 0.0, 1e-12);
    EXPECT_NEAR(z.norm(), std::clamp(zc.dot(p), 0.0, 2.0), 1e-12);
  }
}

TEST(BallClamp, IsTheProjectionOntoTheBall) {
  test::Random r(5);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 zc = r.normal3(3.0);
    const Vec3 z = clamp_ball(zc, 2.0);
    EXPECT_LE(z.norm(), 2.0 + 1e-12);
    if (zc.norm() <= 2.0) {
      EXPECT_EQ(z, zc);
    } else {
      EXPECT_NEAR((z - zc.normalized() * 2.0).norm(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace sh
