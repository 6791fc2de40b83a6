#include "steadyhand/constraints/dfc.hpp"

#include "steadyhand/constraints/coupled.hpp"
#include "steadyhand/constraints/so3.hpp"

namespace sh {

DfcModel DfcModel::make(Method method, const DfcParams& params) {
  validate(params);
  DfcModel m;
  m.params = params;
  m.method = method;
  m.translate = method_translates(method);
  m.rotate = method_rotates(method);
  m.theta = method_redirects(method) ? params.theta : 0.0;
  m.cone = ConeAngle::of(m.theta);
  m.zt_css = params.f_c / params.sigma_t0;
  m.zr_css = params.tau_c / params.sigma_r0;
  m.coupled = method_couples(method) && params.coupling > 0.0;
  return m;
}

namespace {
// DFC6C's tick: both blocks projected together in the energy metric (coupled.hpp).
CoupledProjection project_both(const DfcModel& m, const Vec3& zt_c, const Vec3& zr_c, const DfcOutput& out) noexcept {
  CoupledSet k;
  k.p_t = out.p_t;
  k.p_r = out.p_r;
  k.cone = m.cone;
  k.zt_css = m.zt_css;
  k.zr_css = m.zr_css;
  k.sigma_t0 = m.params.sigma_t0;
  k.sigma_r0 = m.params.sigma_r0;
  k.coupling = m.params.coupling;
  k.length = m.params.coupling_length;
  return project_coupled(zt_c, zr_c, k);
}
}  // namespace

DfcOutput dfc_step(const DfcModel& m, DfcState& s, const Pose& tool, const Pose& target) noexcept {
  DfcOutput out;
  if (!all_finite(tool) || !all_finite(target)) {
    out.fault = true;
    return out;
  }
  const DfcParams& g = m.params;
  const double inv_dt = 1.0 / g.dt;
  const bool first = s.ticks == 0;
  // First tick: x_{-1} = x_0, q_{-1} = q_0, z_{-1} = 0.
  const Vec3 dx = first ? Vec3::Zero() : Vec3(tool.p - s.x_prev);
  const Quat dq = first ? Quat::Identity() : delta_rotation(tool.q, s.q_prev);
  const Vec3 omega_dt = log_map(dq);  // ω_k Δt, rad

  out.p_t = tool.p - target.p;
  out.p_r = rotation_penetration(tool.q, target.q);

  Vec3 zt = Vec3::Zero();
  Vec3 zr = Vec3::Zero();
  if (m.coupled) {
    const CoupledProjection pr = project_both(m, s.z_t + dx, rotation_candidate(dq, s.z_r), out);
    zt = pr.z_t;
    zr = pr.z_r;
    out.case_t = pr.case_t;
    out.case_r = pr.case_r;
    out.coupled = pr.coupled;
  } else {
    if (m.translate) {
      const ConeProjection pr = project_cone(s.z_t + dx, out.p_t, m.cone, m.zt_css);
      zt = pr.z;
      out.case_t = pr.branch;
    }
    if (m.rotate) {
      const ConeProjection pr = project_cone(rotation_candidate(dq, s.z_r), out.p_r, m.cone, m.zr_css);
      zr = pr.z;
      out.case_r = pr.branch;
    }
  }
  if (m.translate)
    out.wrench.force = -(g.sigma_t0 * zt + g.sigma_t1 * (zt - s.z_t) * inv_dt + g.sigma_t2 * dx * inv_dt);
  if (m.rotate)
    out.wrench.torque = -(g.sigma_r0 * zr + g.sigma_r1 * (zr - s.z_r) * inv_dt + g.sigma_r2 * omega_dt * inv_dt);

  // Energy: P_k Δt = f·Δx + τ·ωΔt.
  const double work_tick = out.wrench.force.dot(dx) + out.wrench.torque.dot(omega_dt);
  s.energy.power_mW = work_tick * inv_dt;
  s.energy.work_mJ += work_tick;
  s.energy.stored_mJ = 0.5 * g.sigma_t0 * zt.squaredNorm() + 0.5 * g.sigma_r0 * zr.squaredNorm();
  s.energy.dissipated_mJ = -s.energy.work_mJ - s.energy.stored_mJ;

  s.x_prev = tool.p;
  s.q_prev = tool.q;
  s.z_t = zt;
  s.z_r = zr;
  ++s.ticks;
  return out;
}

}  // namespace sh
