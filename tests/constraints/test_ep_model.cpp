// The appendix's chain of forms of the 1-D EP Coulomb model gives the same z_k as eqs (2)-(4).
#include "steadyhand/constraints/ep_model.hpp"

#include "support/random.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

struct Forms {
  double two_stage, consolidated, eq29, eq31, simplified;
};

TEST(EpModel, EveryFormOfTheAppendixGivesTheSameZOnLongRandomSequences) {
  test::Random r(7);
  for (int seq = 0; seq < 50; ++seq) {
    const double zcss = r.uniform(0.05, 5.0);
    Forms z{0, 0, 0, 0, 0};
    for (int k = 0; k < 20000; ++k) {
      // Mix small steps, large steps, exact stationary ticks and long pushes into saturation.
      double dx = r.normal() * zcss * (r.chance(0.1) ? 2.0 : 0.05);
      if (r.chance(0.05)) dx = 0.0;
      const double zp = z.simplified;
      z.two_stage = ep::step_two_stage(z.two_stage, dx, zcss);
      z.consolidated = ep::step_consolidated(z.consolidated, dx, zcss);
      z.eq29 = ep::step_eq29(z.eq29, dx, zcss);
      z.eq31 = ep::step_eq31(z.eq31, dx, zcss);
      z.simplified = ep::step(zp, dx, zcss);
      ASSERT_EQ(z.two_stage, z.simplified) << "seq " << seq << " tick " << k;
      ASSERT_EQ(z.consolidated, z.simplified) << "seq " << seq << " tick " << k;
      ASSERT_EQ(z.eq29, z.simplified) << "seq " << seq << " tick " << k;
      ASSERT_EQ(z.eq31, z.simplified) << "seq " << seq << " tick " << k;
      ASSERT_LE(std::fabs(z.simplified), zcss);
    }
  }
}

TEST(EpModel, SaturatesAtTheCoulombValueAndReleasesOnReversal) {
  const double zcss = 3.0;
  double z = 0.0;
  for (int k = 0; k < 100; ++k) z = ep::step(z, 0.1, zcss);
  EXPECT_EQ(z, zcss);  // pushed past z_css: plastic sliding at the Coulomb force
  z = ep::step(z, -0.5, zcss);
  EXPECT_DOUBLE_EQ(z, 2.5);  // reversal is elastic immediately
}

TEST(EpModel, StationaryTickKeepsANegativeSaturation) {
  // The one point where eq (22)'s ẋ ≥ 0 → +z_css convention would break eq (31).
  const double zcss = 1.0;
  EXPECT_EQ(ep::step_eq31(-zcss, 0.0, zcss), -zcss);
  EXPECT_EQ(ep::step_two_stage(-zcss, 0.0, zcss), -zcss);
  EXPECT_EQ(ep::step(-zcss, 0.0, zcss), -zcss);
}

TEST(EpModel, AlphaIsZeroInsideAndOnReversalAndOneAtSteadyState) {
  EXPECT_EQ(ep::alpha(0.5, 0.1, 0.5, 1.0), 0.0);
  EXPECT_EQ(ep::alpha(1.0, -0.1, 1.0, 1.0), 0.0);
  EXPECT_EQ(ep::alpha(1.0, 0.1, 1.0, 1.0), 1.0);
  EXPECT_EQ(ep::alpha(-1.0, -0.1, -1.0, 1.0), 1.0);
}

}  // namespace
}  // namespace sh
