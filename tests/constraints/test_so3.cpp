// The rotation-vector (azimuthal equidistant) mapping of unit quaternions.
#include "steadyhand/constraints/so3.hpp"

#include "support/random.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace sh {
namespace {

TEST(So3, LogThenExpIsTheSameRotation) {
  test::Random r(1);
  for (int i = 0; i < 10000; ++i) {
    const Quat q = r.quat();
    const Vec3 v = log_map(q);
    EXPECT_LE(v.norm(), std::numbers::pi + 1e-12);
    const Quat back = exp_map(v);
    EXPECT_NEAR(std::fabs(back.dot(q)), 1.0, 1e-12);
    EXPECT_GE(back.w(), -1e-15);
  }
}

TEST(So3, ExpThenLogIsTheIdentityWithinPi) {
  test::Random r(2);
  for (int i = 0; i < 10000; ++i) {
    const Vec3 v = r.unit3() * r.uniform(0.0, std::numbers::pi - 1e-6);
    EXPECT_NEAR((log_map(exp_map(v)) - v).norm(), 0.0, 1e-11);
  }
}

TEST(So3, LogUsesTheRepresentativeWithNonNegativeW) {
  const Quat q = exp_map(Vec3(0.3, -0.2, 0.1));
  Quat neg = q;
  neg.coeffs() = -q.coeffs();
  EXPECT_NEAR((log_map(neg) - log_map(q)).norm(), 0.0, 1e-15);
}

TEST(So3, SmallAnglesAreAccurate) {
  for (double a : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15}) {
    const Vec3 v = Vec3(1, 2, -2).normalized() * a;
    EXPECT_NEAR((log_map(exp_map(v)) - v).norm() / a, 0.0, 1e-9) << a;
  }
}

TEST(So3, PenetrationIsTheRotationFromTargetToTool) {
  test::Random r(4);
  for (int i = 0; i < 1000; ++i) {
    const Quat t = r.quat();
    const Vec3 d = r.unit3() * r.uniform(0, 2.5);
    const Quat tool = exp_map(d) * t;  // tool = (rotation by d in the world frame) ∘ target
    EXPECT_NEAR((rotation_penetration(tool, t) - d).norm(), 0.0, 1e-10);
  }
}

TEST(So3, CandidateComposesTheIncrementWithThePreviousZ) {
  const Vec3 zprev(0.05, 0, 0);
  const Quat dq = exp_map(Vec3(0.01, 0, 0));
  EXPECT_NEAR((rotation_candidate(dq, zprev) - Vec3(0.06, 0, 0)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace sh
