// The 6-DOF step: dissipativity, the violation states of section II-B, the methods, faults.
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"

#include "constraints/random_motion.hpp"

#include <gtest/gtest.h>

namespace sh {
namespace {

using test::RandomMotion;

TEST(Dfc, DiscreteDissipationInequalityHoldsAtEveryStep) {
  for (Method m : {Method::DFC6, Method::FC6}) {
    const DfcModel model = DfcModel::make(m);
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      RandomMotion mo(seed);
      DfcState s;
      for (int k = 0; k < 20000; ++k) {
        mo.advance();
        const Vec3 zt0 = s.z_t, zr0 = s.z_r, x0 = s.x_prev;
        const Quat q0 = s.q_prev;
        const bool first = s.ticks == 0;
        dfc_step(model, s, mo.tool, mo.target);
        const Vec3 dx = first ? Vec3::Zero() : Vec3(mo.tool.p - x0);
        const Vec3 dr = first ? Vec3::Zero() : log_map(delta_rotation(mo.tool.q, q0));
        // Eq (39), translation: exact up to rounding.
        const double lhs_t = s.z_t.norm() > 0 ? s.z_t.normalized().dot(dx) : 0.0;
        ASSERT_GE(lhs_t, s.z_t.norm() - zt0.norm() - 1e-12) << "translation, seed " << seed << " tick " << k;
        // Eq (39), rotation: to small-angle accuracy; the composition's second-order term is at most
        // ½‖Δr‖‖z_{k−1}‖ (Baker–Campbell–Hausdorff).
        const double lhs_r = s.z_r.norm() > 0 ? s.z_r.normalized().dot(dr) : 0.0;
        ASSERT_GE(lhs_r, s.z_r.norm() - zr0.norm() - 0.5 * dr.norm() * zr0.norm() - 1e-12)
            << "rotation, seed " << seed << " tick " << k;
      }
    }
  }
}

TEST(Dfc, EnergyLedgerNeverShowsEnergyGenerated) {
  // Translation: the work delivered to the tool never exceeds minus the stored energy (it starts at
  // zero), so the constraint gives back at most what the user put in, and usually dissipates it.
  for (Method m : {Method::DFC3T, Method::FC6, Method::DFC6, Method::DFC3R}) {
    const DfcModel model = DfcModel::make(m);
    for (std::uint64_t seed = 20; seed < 26; ++seed) {
      RandomMotion mo(seed);
      DfcState s;
      double scale = 0.0;
      for (int k = 0; k < 20000; ++k) {
        mo.advance();
        dfc_step(model, s, mo.tool, mo.target);
        scale = std::max(scale, std::fabs(s.energy.work_mJ));
        // Rotation holds to small-angle accuracy: allow a relative 1e-3 of the energy moved.
        const double tol = model.rotate ? 1e-3 * scale + 1e-9 : 1e-9 * (1.0 + scale);
        ASSERT_LE(s.energy.work_mJ + s.energy.stored_mJ, tol) << method_name(m) << " seed " << seed << " tick " << k;
        ASSERT_GE(s.energy.dissipated_mJ, -tol);
      }
      EXPECT_LT(s.energy.work_mJ, 0.0) << "a moving tool loses energy to the constraint";
    }
  }
}

DfcParams no_viscosity() {
  DfcParams p;
  p.sigma_t2 = 0.0;
  p.sigma_r2 = 0.0;
  return p;
}

TEST(Dfc, OrthogonalViolationIsOpposedWithAtMostTheCoulombForce) {
  const DfcModel model = DfcModel::make(Method::DFC6, no_viscosity());
  DfcState s;
  Pose target, tool;
  tool.p = Vec3(0, 0, 0.5);
  for (int k = 0; k < 100; ++k) {
    tool.p.z() += 0.05;  // straight into the constraint, along p
    const Wrench w = dfc_step(model, s, tool, target).wrench;
    EXPECT_LE(w.force.z(), 0.0);
    EXPECT_NEAR(w.force.x(), 0.0, 1e-15);
    EXPECT_LE(w.force.norm(), model.params.f_c + 1e-12);
    if (k >= 60) {
      EXPECT_NEAR(w.force.norm(), model.params.f_c, 1e-12) << "saturated after 3 mm";
    }
  }
}

TEST(Dfc, OrthogonalRetractionGivesZeroForce) {
  const DfcModel model = DfcModel::make(Method::DFC6, no_viscosity());
  DfcState s;
  Pose target, tool;
  tool.p = Vec3(0, 0, 1.0);
  for (int k = 0; k < 20; ++k) tool.p.z() += 0.05, dfc_step(model, s, tool, target);
  ASSERT_GT(s.z_t.norm(), 0.5);
  tool.p.z() -= 1.5;  // back towards the target, further than z
  const Wrench w = dfc_step(model, s, tool, target).wrench;
  EXPECT_EQ(w.force, Vec3::Zero());
}

TEST(Dfc, ParallelViolationRedirectsTowardsTheTargetOnlyWithRedirection) {
  for (Method m : {Method::DFC6, Method::FC6}) {
    const DfcModel model = DfcModel::make(m, no_viscosity());
    DfcState s;
    Pose target, tool;
    tool.p = Vec3(0, 0, 1.0);  // inside the constraint, 1 mm deep
    dfc_step(model, s, tool, target);
    double towards = 0.0;
    for (int k = 0; k < 50; ++k) {
      tool.p.x() += 0.05;  // parallel to the surface
      target.p.x() += 0.05;
      towards = -dfc_step(model, s, tool, target).wrench.force.z();
    }
    if (m == Method::DFC6) {
      EXPECT_GT(towards, 0.1) << "DFC6 pushes back towards the target";
    } else {
      EXPECT_EQ(towards, 0.0) << "FC6 lets the tool slide parallel, inside the constraint";
    }
  }
}

TEST(Dfc, StepMatchesTheClosedFormOfOneTick) {
  const DfcModel model = DfcModel::make(Method::DFC6);
  DfcState s;
  Pose target, tool;
  tool.p = Vec3(0, 0, 1.0);
  dfc_step(model, s, tool, target);  // first tick: Δx = 0, z = 0, no force
  EXPECT_EQ(s.z_t, Vec3::Zero());
  tool.p.z() += 0.1;
  const Wrench w = dfc_step(model, s, tool, target).wrench;
  // z = 0.1 along p; f = −(σ0 z + σ2 Δx/Δt) = −(0.1 + 0.0025 · 100) = −0.35 N.
  EXPECT_NEAR(w.force.z(), -0.35, 1e-12);
  EXPECT_NEAR(s.z_t.z(), 0.1, 1e-15);
  EXPECT_NEAR(s.energy.power_mW, -0.35 * 100.0, 1e-9);
}

TEST(Dfc, UcRendersNothingDfc3tNoTorqueDfc3rNoForce) {
  for (Method m : kAllMethods) {
    const DfcModel model = DfcModel::make(m);
    RandomMotion mo(99);
    DfcState s;
    double fmax = 0, tmax = 0;
    for (int k = 0; k < 5000; ++k) {
      mo.advance();
      const Wrench w = dfc_step(model, s, mo.tool, mo.target).wrench;
      fmax = std::max(fmax, w.force.norm());
      tmax = std::max(tmax, w.torque.norm());
    }
    EXPECT_EQ(fmax > 0, method_translates(m)) << method_name(m);
    EXPECT_EQ(tmax > 0, method_rotates(m)) << method_name(m);
  }
}

TEST(Dfc, Fc6UsesThetaZeroWhateverTheParametersSay) {
  DfcParams p;
  p.theta = 1.0;
  EXPECT_EQ(DfcModel::make(Method::FC6, p).theta, 0.0);
  EXPECT_EQ(DfcModel::make(Method::DFC6, p).theta, 1.0);
}

TEST(Dfc, NonFiniteInputGivesZeroWrenchAndLeavesTheStateAlone) {
  const DfcModel model = DfcModel::make(Method::DFC6);
  RandomMotion mo(5);
  DfcState s;
  for (int k = 0; k < 100; ++k) mo.advance(), dfc_step(model, s, mo.tool, mo.target);
  const DfcState before = s;
  Pose bad = mo.tool;
  bad.p.y() = std::numeric_limits<double>::quiet_NaN();
  const DfcOutput o = dfc_step(model, s, bad, mo.target);
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.wrench.force, Vec3::Zero());
  EXPECT_EQ(o.wrench.torque, Vec3::Zero());
  EXPECT_EQ(s.ticks, before.ticks);
  EXPECT_EQ(s.z_t, before.z_t);
  Pose bad_target = mo.target;
  bad_target.q.w() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(dfc_step(model, s, mo.tool, bad_target).fault);
}

TEST(Dfc, ElasticDisplacementStaysWithinTheCones) {
  const DfcModel model = DfcModel::make(Method::DFC6);
  RandomMotion mo(77);
  DfcState s;
  for (int k = 0; k < 20000; ++k) {
    mo.advance();
    const DfcOutput o = dfc_step(model, s, mo.tool, mo.target);
    ASSERT_LE(s.z_t.norm(), model.zt_css * (1 + 1e-12));
    ASSERT_LE(s.z_r.norm(), model.zr_css * (1 + 1e-12));
    if (s.z_t.norm() > 0) {
      ASSERT_LE(angle_between(s.z_t, o.p_t), model.theta + 1e-9);
    }
    if (s.z_r.norm() > 0) {
      ASSERT_LE(angle_between(s.z_r, o.p_r), model.theta + 1e-9);
    }
  }
}

}  // namespace
}  // namespace sh
