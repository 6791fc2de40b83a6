// DFC6C: the coupled projection against a brute-force arg-min, its dissipation inequality in the
// total storage, its reduction to DFC6 at zero coupling, and the redirection between the blocks.
#include "steadyhand/constraints/coupled.hpp"
#include "steadyhand/constraints/dfc.hpp"
#include "steadyhand/constraints/so3.hpp"

#include "constraints/random_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sh {
namespace {

using test::RandomMotion;

DfcParams with_coupling(double kappa, double length = 10.0) {
  DfcParams p;
  p.coupling = kappa;
  p.coupling_length = length;
  return p;
}

// RandomMotion with the orientation kept within half a radian of the target's, so that the
// rotational cone's axis moves about as much as the translational one's.
void advance_near(RandomMotion& mo) {
  mo.advance();
  const Vec3 pr = rotation_penetration(mo.tool.q, mo.target.q);
  if (pr.norm() > 0.5) mo.w = -0.01 * pr;
}

TEST(CoupledDfc, ZeroCouplingIsDfc6BitForBit) {
  const DfcModel dfc6 = DfcModel::make(Method::DFC6);
  const DfcModel dfc6c = DfcModel::make(Method::DFC6C, with_coupling(0.0));
  EXPECT_FALSE(dfc6c.coupled);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    RandomMotion mo(seed);
    DfcState a, b;
    for (int k = 0; k < 20000; ++k) {
      advance_near(mo);
      const DfcOutput oa = dfc_step(dfc6, a, mo.tool, mo.target);
      const DfcOutput ob = dfc_step(dfc6c, b, mo.tool, mo.target);
      ASSERT_EQ(oa.wrench.force, ob.wrench.force) << "seed " << seed << " tick " << k;
      ASSERT_EQ(oa.wrench.torque, ob.wrench.torque);
      ASSERT_EQ(a.z_t, b.z_t);
      ASSERT_EQ(a.z_r, b.z_r);
      ASSERT_EQ(oa.case_t, ob.case_t);
      ASSERT_EQ(oa.case_r, ob.case_r);
      ASSERT_EQ(a.energy.work_mJ, b.energy.work_mJ);
      ASSERT_EQ(a.energy.stored_mJ, b.energy.stored_mJ);
    }
  }
}

// Per tick: V_k − V_{k−1} ≤ σ_t0 z_t,k·Δx_k + σ_r0 z_r,k·ω_kΔt + σ_r0 ‖z_r,k‖ ‖ω_kΔt‖², the last
// term the small-rotation allowance and nothing more.
TEST(CoupledDfc, DissipationInequalityInTheTotalStorageHoldsAtEveryTick) {
  long ticks = 0, coupled = 0;
  const double kappas[] = {0.2, 0.5, 0.9};
  const double lengths[] = {10.0, 3.0, 40.0};
  for (int c = 0; c < 9; ++c) {
    DfcParams p = with_coupling(kappas[c % 3], lengths[c / 3]);
    if (c % 2) p.sigma_t1 = 0.001, p.sigma_r1 = 0.001;
    const DfcModel model = DfcModel::make(Method::DFC6C, p);
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      RandomMotion mo(100 * c + seed);
      DfcState s;
      for (int k = 0; k < 20000; ++k) {
        if (seed % 2) {
          advance_near(mo);
        } else {
          mo.advance();
        }
        const DfcState before = s;
        const bool first = s.ticks == 0;
        const DfcOutput o = dfc_step(model, s, mo.tool, mo.target);
        const Vec3 dx = first ? Vec3::Zero() : Vec3(mo.tool.p - before.x_prev);
        const Vec3 dr = first ? Vec3::Zero() : log_map(delta_rotation(mo.tool.q, before.q_prev));
        const double v0 = 0.5 * p.sigma_t0 * before.z_t.squaredNorm() + 0.5 * p.sigma_r0 * before.z_r.squaredNorm();
        const double v1 = 0.5 * p.sigma_t0 * s.z_t.squaredNorm() + 0.5 * p.sigma_r0 * s.z_r.squaredNorm();
        const double supply = p.sigma_t0 * s.z_t.dot(dx) + p.sigma_r0 * s.z_r.dot(dr);
        const double allowance = p.sigma_r0 * s.z_r.norm() * dr.squaredNorm();
        ASSERT_LE(v1 - v0, supply + allowance) << "case " << c << " seed " << seed << " tick " << k;
        ++ticks;
        coupled += o.coupled;
      }
    }
  }
  EXPECT_GE(ticks, 1000000);
  EXPECT_GT(coupled, ticks / 10) << "the wedge is active on a good share of the ticks";
}

TEST(CoupledDfc, EnergyLedgerNeverShowsEnergyGenerated) {
  const DfcModel model = DfcModel::make(Method::DFC6C, with_coupling(0.5));
  for (std::uint64_t seed = 20; seed < 26; ++seed) {
    RandomMotion mo(seed);
    DfcState s;
    double allowance = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const Quat q0 = mo.tool.q;
      advance_near(mo);
      dfc_step(model, s, mo.tool, mo.target);
      allowance += model.params.sigma_r0 * s.z_r.norm() * log_map(delta_rotation(mo.tool.q, q0)).squaredNorm();
      ASSERT_LE(s.energy.work_mJ + s.energy.stored_mJ, allowance + 1e-9) << "seed " << seed << " tick " << k;
    }
    EXPECT_LT(s.energy.work_mJ, 0.0);
  }
}

// A brute-force arg-min over K, by its dual: in the energy coordinates u = √σ z, with the wedge's two
// faces n_i·u ≥ 0, the dual function d(μ1, μ2) = min over the product P of the cones of
// ½‖u − u_c‖² − Σ μ_i n_i·u is concave, and its minimiser there is Π_P(u_c + Σ μ_i n_i). Nested
// golden-section searches over μ1, μ2 ≥ 0 find its maximum, using nothing of project_coupled.
struct BruteForce {
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  const CoupledSet& k;
  double st, sr;
  Vec6 n1, n2, uc;
  BruteForce(const CoupledSet& set, const Vec3& zt_c, const Vec3& zr_c)
      : k(set), st(std::sqrt(set.sigma_t0)), sr(std::sqrt(set.sigma_r0)) {
    const Vec3 pt = set.p_t.normalized(), pr = set.p_r.normalized();
    const double lambda = set.length * st / sr;
    n1 << -set.coupling * pt, lambda * pr;  // λ A_r − κ A_t ≥ 0
    n2 << pt, -set.coupling * lambda * pr;  // A_t − κ λ A_r ≥ 0
    uc << st * zt_c, sr * zr_c;
  }
  Vec6 product(const Vec6& u) const {
    Vec6 o;
    o.head<3>() = st * project_cone(Vec3(u.head<3>() / st), k.p_t, k.cone, k.zt_css).z;
    o.tail<3>() = sr * project_cone(Vec3(u.tail<3>() / sr), k.p_r, k.cone, k.zr_css).z;
    return o;
  }
  double dual(double m1, double m2) const {
    const Vec6 m = m1 * n1 + m2 * n2;
    const Vec6 w = uc + m;
    return 0.5 * (product(w) - w).squaredNorm() - uc.dot(m) - 0.5 * m.squaredNorm();
  }
  template <class F>
  static double golden_max(F f, double lo, double hi) {
    const double r = (std::sqrt(5.0) - 1) / 2;
    double a = hi - r * (hi - lo), b = lo + r * (hi - lo), fa = f(a), fb = f(b);
    for (int i = 0; i < 90; ++i) {
      if (fa < fb) {
        lo = a, a = b, fa = fb, b = lo + r * (hi - lo), fb = f(b);
      } else {
        hi = b, b = a, fb = fa, a = hi - r * (hi - lo), fa = f(a);
      }
    }
    return 0.5 * (lo + hi);
  }
  void solve(Vec3& zt, Vec3& zr) const {
    const double top = 4.0 * (uc.norm() + st * k.zt_css + sr * k.zr_css);
    const auto best_m2 = [&](double m1) { return golden_max([&](double m2) { return dual(m1, m2); }, 0.0, top); };
    const double m1 = golden_max([&](double m) { return dual(m, best_m2(m)); }, 0.0, top);
    const Vec6 u = product(uc + m1 * n1 + best_m2(m1) * n2);
    zt = u.head<3>() / st;
    zr = u.tail<3>() / sr;
  }
};

double metric_distance(const CoupledSet& k, const Vec3& at, const Vec3& ar, const Vec3& bt, const Vec3& br) {
  return std::sqrt(k.sigma_t0 * (at - bt).squaredNorm() + k.sigma_r0 * (ar - br).squaredNorm());
}

TEST(CoupledProjection, EqualsABruteForceArgMinOverItsSetIn6D) {
  test::Random r(17);
  int coupled = 0;
  for (int i = 0; i < 400; ++i) {
    CoupledSet k;
    k.p_t = r.normal3(2.0);
    k.p_r = r.normal3(0.3);
    k.cone = ConeAngle::of(r.uniform(0.05, std::numbers::pi / 2));
    k.sigma_t0 = r.uniform(0.3, 3.0);
    k.sigma_r0 = r.uniform(30.0, 300.0);
    k.zt_css = r.uniform(1.0, 5.0);
    k.zr_css = r.uniform(0.05, 0.3);
    k.coupling = r.uniform(0.01, 0.95);
    k.length = r.uniform(2.0, 30.0);
    const Vec3 zt_c = r.normal3(k.zt_css), zr_c = r.normal3(k.zr_css);
    const CoupledProjection got = project_coupled(zt_c, zr_c, k);
    coupled += got.coupled;
    ASSERT_TRUE(in_coupled_set(got.z_t, got.z_r, k, 1e-12)) << "case " << i;
    Vec3 bt, br;
    BruteForce(k, zt_c, zr_c).solve(bt, br);
    const double scale = metric_distance(k, zt_c, zr_c, Vec3::Zero(), Vec3::Zero());
    ASSERT_LE(metric_distance(k, got.z_t, got.z_r, bt, br), 1e-6 * scale)
        << "case " << i << ": " << bt.transpose() << " " << br.transpose() << " got " << got.z_t.transpose() << " "
        << got.z_r.transpose();
    // And no point of K near it is closer to the candidate: random feasible neighbours.
    const double best = metric_distance(k, zt_c, zr_c, got.z_t, got.z_r);
    for (int j = 0; j < 200; ++j) {
      const double h = std::pow(10.0, r.uniform(-6.0, -1.0));
      const Vec3 wt = got.z_t + r.normal3(h * k.zt_css), wr = got.z_r + r.normal3(h * k.zr_css);
      if (!in_coupled_set(wt, wr, k, 0.0)) continue;
      ASSERT_GE(metric_distance(k, zt_c, zr_c, wt, wr), best * (1 - 1e-12)) << "case " << i << " probe " << j;
    }
  }
  EXPECT_GT(coupled, 100) << "most cases exercise the wedge";
}

// Tool 2 mm from the target along z; orientation tilted 0.1 rad about x.
struct TiltedStart {
  Pose target, tool;
  TiltedStart() {
    tool.p = Vec3(0, 0, 2.0);
    tool.q = exp_map(Vec3(0.1, 0, 0));
  }
};

TEST(CoupledDfc, TranslationWithTheRingTiltedBuildsATorqueTowardsTheTargetOrientation) {
  for (Method m : {Method::DFC6, Method::DFC6C}) {
    const DfcModel model = DfcModel::make(m);
    TiltedStart x;
    DfcState s;
    dfc_step(model, s, x.tool, x.target);
    Wrench w;
    for (int k = 0; k < 50; ++k) {
      x.tool.p.z() += 0.02;  // 1 mm straight into the translational constraint, orientation held
      w = dfc_step(model, s, x.tool, x.target).wrench;
    }
    const Vec3 pr_hat(1, 0, 0);  // p_r: from the target orientation to the tool's
    if (m == Method::DFC6C) {
      EXPECT_GT(s.z_r.dot(pr_hat), 0.01) << "a rotational elastic displacement along p_r";
      EXPECT_LT(w.torque.dot(pr_hat), -1.0) << "a torque of over 1 N·mm towards the target orientation";
      // On the wedge's face: ℓ a_r = κ a_t, the least share the coupling gives the rotation.
      EXPECT_NEAR(model.params.coupling_length * s.z_r.dot(pr_hat), model.params.coupling * s.z_t.z(), 1e-9);
    } else {
      EXPECT_LT(s.z_r.norm(), 1e-12) << "DFC6 keeps the blocks apart";
    }
  }
}

TEST(CoupledDfc, RotationWithTheRingAwayFromTheTargetBuildsAForceTowardsTheTargetPosition) {
  const DfcModel model = DfcModel::make(Method::DFC6C);
  TiltedStart x;
  DfcState s;
  dfc_step(model, s, x.tool, x.target);
  Wrench w;
  for (int k = 0; k < 50; ++k) {
    x.tool.q = exp_map(Vec3(0.002, 0, 0)) * x.tool.q;  // further from the target orientation, position held
    w = dfc_step(model, s, x.tool, x.target).wrench;
  }
  EXPECT_GT(s.z_t.z(), 0.01);
  EXPECT_LT(w.force.z(), -0.01) << "a force towards the target position";
}

// Work delivered to the tool, and the small-rotation allowance, summed over a stretch of ticks.
struct Ledger {
  double work = 0.0, allowance = 0.0;
  void add(const DfcModel& m, const DfcState& s, const Quat& q0, const Quat& q1, double work_tick) {
    work += work_tick;
    allowance += m.params.sigma_r0 * s.z_r.norm() * log_map(delta_rotation(q1, q0)).squaredNorm();
  }
};

TEST(CoupledDfc, ClosedCyclesAbsorbEnergyAndALaterRotationGetsBackAtMostWhatWasStored) {
  test::Random r(3);
  for (double kappa : {0.2, 0.6, 0.95}) {
    const DfcModel model = DfcModel::make(Method::DFC6C, with_coupling(kappa));
    for (int trial = 0; trial < 50; ++trial) {
      // A random closed loop of poses: out along random steps, then back along the same steps.
      TiltedStart x;
      DfcState s;
      dfc_step(model, s, x.tool, x.target);
      const int n = 200;
      std::vector<Vec3> dp(n), dr(n);
      for (int k = 0; k < n; ++k) dp[k] = r.normal3(0.03), dr[k] = r.normal3(0.002);
      Ledger cycle;
      for (int pass = 0; pass < 2; ++pass) {
        for (int k = 0; k < n; ++k) {
          const int i = pass ? n - 1 - k : k;
          const double sign = pass ? -1.0 : 1.0;
          const Quat q0 = x.tool.q;
          x.tool.p += sign * dp[i];
          x.tool.q = (exp_map(sign * dr[i]) * x.tool.q).normalized();
          const double before = s.energy.work_mJ;
          dfc_step(model, s, x.tool, x.target);
          cycle.add(model, s, q0, x.tool.q, s.energy.work_mJ - before);
        }
      }
      EXPECT_LE(cycle.work, cycle.allowance + 1e-12) << "κ " << kappa << " trial " << trial;

      // Store energy by translating with the ring tilted, then rotate: what comes back is at most
      // what was stored.
      for (int k = 0; k < 30; ++k) x.tool.p.z() += 0.05, dfc_step(model, s, x.tool, x.target);
      const double stored = s.energy.stored_mJ;
      ASSERT_GT(s.z_r.norm(), 0.0);
      Ledger back;
      const Vec3 w = -s.z_r.normalized() * 0.002 + r.normal3(0.001);
      for (int k = 0; k < 300; ++k) {
        const Quat q0 = x.tool.q;
        x.tool.q = (exp_map(w) * x.tool.q).normalized();
        const double before = s.energy.work_mJ;
        dfc_step(model, s, x.tool, x.target);
        back.add(model, s, q0, x.tool.q, s.energy.work_mJ - before);
        ASSERT_LE(back.work, stored + back.allowance + 1e-12) << "κ " << kappa << " trial " << trial << " tick " << k;
      }
    }
  }
}

TEST(CoupledDfc, ElasticDisplacementStaysWithinTheCouplingSet) {
  const DfcModel model = DfcModel::make(Method::DFC6C, with_coupling(0.5));
  RandomMotion mo(77);
  DfcState s;
  for (int k = 0; k < 20000; ++k) {
    advance_near(mo);
    const DfcOutput o = dfc_step(model, s, mo.tool, mo.target);
    CoupledSet set;
    set.p_t = o.p_t;
    set.p_r = o.p_r;
    set.cone = model.cone;
    set.coupling = model.params.coupling;
    set.length = model.params.coupling_length;
    ASSERT_TRUE(in_coupled_set(s.z_t, s.z_r, set, 1e-12)) << "tick " << k;
  }
}

}  // namespace
}  // namespace sh
