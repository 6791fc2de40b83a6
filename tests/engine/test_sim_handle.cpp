// The simulated handle: stable and passive in its documented ranges; the constraint acts on it.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/sim_handle.hpp"

#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"
#include "steadyhand/engine/rng.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace sh {
namespace {

TEST(SimHandle, FirstStepPlacesTheToolOnTheHand) {
  HandleSettings s;
  HandleState st;
  Pose hand;
  hand.p = Vec3(1, 2, 3);
  EXPECT_EQ(handle_step(s, st, hand, {}, 0.001).p, hand.p);
}

TEST(SimHandle, EnergyNeverGrowsWithTheHandAtRest) {
  Rng r(3);
  for (int trial = 0; trial < 40; ++trial) {
    HandleSettings s;
    s.mass_kg = r.uniform(0.05, 1.0);
    s.inertia_kgmm2 = r.uniform(20, 500);
    s.coupling_N_mm = r.uniform(0.05, 1.0);
    s.coupling_damping_Ns_mm = r.uniform(0.0, 0.02);
    s.rot_coupling_Nmm_rad = r.uniform(20, 400);
    s.rot_coupling_damping = r.uniform(0.0, 3.0);
    ASSERT_NO_THROW(validate(s));
    HandleState st;
    Pose hand;
    handle_step(s, st, hand, {}, 0.001);
    st.tool.p = Vec3(r.normal(), r.normal(), r.normal()) * 5.0;  // displaced and spinning
    st.w = Vec3(r.normal(), r.normal(), r.normal());
    double e = handle_energy(s, st, hand);
    const double e0 = e;
    for (int k = 0; k < 5000; ++k) {
      handle_step(s, st, hand, {}, 0.001);
      const double e1 = handle_energy(s, st, hand);
      // Semi-implicit Euler conserves a modified energy; the true one may wobble by O(ω·dt).
      ASSERT_LE(e1, e0 * 1.05 + 1e-12) << "trial " << trial << " tick " << k;
      e = e1;
    }
    EXPECT_LT(e, 0.5 * e0) << "damping removes energy";
  }
}

TEST(SimHandle, ConstantForceDeflectsTheToolByForceOverStiffness) {
  HandleSettings s;
  HandleState st;
  Pose hand;
  Wrench push;
  push.force = Vec3(0, 0, -1.2);  // N
  push.torque = Vec3(3.0, 0, 0);  // N·mm
  for (int k = 0; k < 20000; ++k) handle_step(s, st, hand, push, 0.001);
  EXPECT_NEAR(st.tool.p.z(), -1.2 / s.coupling_N_mm, 1e-6);
  EXPECT_NEAR(log_map(st.tool.q).x(), 3.0 / s.rot_coupling_Nmm_rad, 1e-6);
}

TEST(SimHandle, TheConstraintResistsAHandPushingIntoIt) {
  // A hand pushing steadily past the target. Below saturation the constraint is a spring σ_t0 in
  // series with the coupling k: the tool settles at x = k·h/(k + σ_t0). Beyond it, the friction
  // slides at f_C and the tool settles at h − f_C/k.
  for (const double h : {10.0, 20.0}) {
    HandleSettings s;
    HandleState st;
    const DfcModel m = DfcModel::make(Method::DFC6);
    DfcState c;
    Pose hand, target;
    Wrench w;
    for (int k = 0; k < 8000; ++k) {
      hand.p = Vec3(0, 0, std::min(h, k * 0.01));
      const Pose& tool = handle_step(s, st, hand, w, 0.001);
      w = dfc_step(m, c, tool, target).wrench;
    }
    const double k = s.coupling_N_mm, elastic = k * h / (k + m.params.sigma_t0);
    if (elastic < m.zt_css) {
      EXPECT_NEAR(st.tool.p.z(), elastic, 0.01) << "hand at " << h << " mm";
    } else {
      // Static friction holds the tool wherever the pull k(h − x) is at most f_C: it stops just past
      // h − f_C/k, by however far it overshoots while decelerating.
      EXPECT_GE(st.tool.p.z(), h - m.params.f_c / k - 1e-3) << "hand at " << h << " mm";
      EXPECT_LE(st.tool.p.z(), h - m.params.f_c / k + 0.05) << "hand at " << h << " mm";
    }
  }
}

TEST(SimHandle, ValidateRejectsUnstableOrOutOfRangeSettings) {
  HandleSettings s;
  s.mass_kg = 0;
  EXPECT_THAT([&] { validate(s); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("mass_kg = 0: must be in (0.01, 10]")));
  s = HandleSettings{};
  s.coupling_N_mm = 5.0;
  s.mass_kg = 0.011;
  EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<InputError>(::testing::HasSubstr("too stiff")));
}

}  // namespace
}  // namespace sh
