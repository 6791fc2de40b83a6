#include "steadyhand/engine/sim_handle.hpp"
#include "steadyhand/base/errors.hpp"

#include "steadyhand/base/number_format.hpp"
#include "steadyhand/constraints/so3.hpp"

#include <cmath>
#include <string>

namespace sh {

namespace {
void check(const char* key, double v, double lo, bool lo_open, double hi) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok)
    throw InputError(std::string("invalid handle setting ") + key + " = " + format_double(v) + ": must be in " +
                     (lo_open ? "(" : "[") + format_double(lo) + ", " + format_double(hi) + "]");
}
// Mass in kg with lengths in mm: a [mm/s²] = 1000 · F [N] / m [kg]; α = 1000 · τ [N·mm] / I [kg·mm²].
constexpr double kScale = 1000.0;
}  // namespace

void validate(const HandleSettings& s, double dt) {
  check("mass_kg", s.mass_kg, 0.01, true, 10.0);
  check("inertia_kgmm2", s.inertia_kgmm2, 1.0, true, 1e5);
  check("damping_Ns_mm", s.damping_Ns_mm, 0.0, false, 1.0);
  check("rot_damping_Nmm_s", s.rot_damping_Nmm_s, 0.0, false, 100.0);
  check("coupling_N_mm", s.coupling_N_mm, 0.0, true, 5.0);
  check("coupling_damping_Ns_mm", s.coupling_damping_Ns_mm, 0.0, false, 1.0);
  check("rot_coupling_Nmm_rad", s.rot_coupling_Nmm_rad, 0.0, true, 5000.0);
  check("rot_coupling_damping", s.rot_coupling_damping, 0.0, false, 100.0);
  const double wt = std::sqrt(kScale * s.coupling_N_mm / s.mass_kg) * dt;
  const double wr = std::sqrt(kScale * s.rot_coupling_Nmm_rad / s.inertia_kgmm2) * dt;
  const double dtr = kScale * (s.damping_Ns_mm + s.coupling_damping_Ns_mm) * dt / s.mass_kg;
  const double drr = kScale * (s.rot_damping_Nmm_s + s.rot_coupling_damping) * dt / s.inertia_kgmm2;
  if (wt >= 0.5 || wr >= 0.5 || dtr >= 0.5 || drr >= 0.5)
    throw InputError("invalid handle settings: too stiff or too damped for the 1 kHz integration (omega*dt = " +
                     format_double(std::max(wt, wr)) + ", damping*dt/mass = " + format_double(std::max(dtr, drr)) +
                     "; both must be < 0.5)");
}

const Pose& handle_step(const HandleSettings& s, HandleState& st, const Pose& hand, const Wrench& external,
                        double dt) noexcept {
  if (!st.started) {
    st.tool = hand;
    st.hand_prev = hand;
    st.v.setZero();
    st.w.setZero();
    st.started = true;
    return st.tool;
  }
  const Vec3 hand_v = (hand.p - st.hand_prev.p) / dt;
  const Vec3 hand_w = log_map(hand.q * st.hand_prev.q.conjugate()) / dt;
  const Vec3 f = s.coupling_N_mm * (hand.p - st.tool.p) + s.coupling_damping_Ns_mm * (hand_v - st.v) -
                 s.damping_Ns_mm * st.v + external.force;
  const Vec3 t = s.rot_coupling_Nmm_rad * log_map(hand.q * st.tool.q.conjugate()) +
                 s.rot_coupling_damping * (hand_w - st.w) - s.rot_damping_Nmm_s * st.w + external.torque;
  // Semi-implicit Euler: velocities first, then poses from the new velocities.
  st.v += (kScale * dt / s.mass_kg) * f;
  st.w += (kScale * dt / s.inertia_kgmm2) * t;
  st.tool.p += dt * st.v;
  st.tool.q = (exp_map(dt * st.w) * st.tool.q).normalized();
  st.hand_prev = hand;
  return st.tool;
}

double handle_energy(const HandleSettings& s, const HandleState& st, const Pose& hand) noexcept {
  const double kin =
      0.5 * s.mass_kg * st.v.squaredNorm() / kScale + 0.5 * s.inertia_kgmm2 * st.w.squaredNorm() / kScale;
  const double pot = 0.5 * s.coupling_N_mm * (hand.p - st.tool.p).squaredNorm() +
                     0.5 * s.rot_coupling_Nmm_rad * log_map(hand.q * st.tool.q.conjugate()).squaredNorm();
  return kin + pot;
}

}  // namespace sh
