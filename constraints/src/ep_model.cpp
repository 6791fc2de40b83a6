#include "steadyhand/constraints/ep_model.hpp"

#include <cmath>

namespace sh::ep {

double motion_sign(double dx, double z_prev) noexcept {
  if (dx > 0.0) return 1.0;
  if (dx < 0.0) return -1.0;
  return z_prev < 0.0 ? -1.0 : 1.0;
}

double z_ss(double dx, double z_prev, double z_css) noexcept { return motion_sign(dx, z_prev) * z_css; }

// z / z_ss < 1 with z_ss = ±z_css is z · sign(z_ss) < z_css: exact, no rounding of a quotient.
bool below_steady_state(double z, double zss) noexcept { return (zss < 0.0 ? -z : z) < std::fabs(zss); }

static double sgn(double v) noexcept { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

double alpha(double z, double dx, double z_prev, double z_css) noexcept {
  const bool free = std::fabs(z) < z_css || motion_sign(dx, z_prev) != sgn(z);
  return free ? 0.0 : 1.0;
}

double step_two_stage(double z_prev, double dx, double z_css) noexcept {
  const double zss = z_ss(dx, z_prev, z_css);
  // Stage 1, eqs (24)-(25): the elastic increment y_k is Δx unless z is already at steady state.
  const double y = (1.0 - alpha(z_prev, dx, z_prev, z_css)) * dx;
  // Stage 2: saturate at the steady-state value.
  const double w = z_prev + y;
  return below_steady_state(w, zss) ? w : zss;
}

double step_consolidated(double z_prev, double dx, double z_css) noexcept {
  const double zss = z_ss(dx, z_prev, z_css);
  const double zc = z_prev + dx;
  return (below_steady_state(z_prev, zss) && below_steady_state(zc, zss)) ? zc : zss;
}

double step_eq29(double z_prev, double dx, double z_css) noexcept {
  const double zc = z_prev + dx;
  const bool elastic = std::fabs(zc) < z_css || motion_sign(dx, z_prev) != sgn(zc);
  return elastic ? zc : z_ss(dx, z_prev, z_css);
}

double step_eq31(double z_prev, double dx, double z_css) noexcept {
  const double zc = z_prev + dx;
  return std::fabs(zc) < z_css ? zc : z_ss(dx, z_prev, z_css);
}

double step(double z_prev, double dx, double z_css) noexcept {
  const double zc = z_prev + dx;
  if (zc >= z_css) return z_css;
  if (zc <= -z_css) return -z_css;
  return zc;
}

}  // namespace sh::ep
