#pragma once
/// The discrete elasto-plastic (EP) Coulomb friction model in one dimension, in every form the
/// paper's appendix derives, so that a test can show they agree. Units: z and Δx in mm (or rad).
///
/// Sign convention at zero velocity: eq (22) picks +z_css for ẋ ≥ 0, but the appendix's induction
/// (30) needs sgn(ẋ) = sgn(z_c) whenever |z_c| ≥ z_css, which fails at ẋ = 0 with z saturated at
/// −z_css. We therefore take the direction of a stationary tick (Δx = 0) from the previous z
/// (+ when z_{k−1} = 0). With that, all forms agree at every step, stationary ticks included.

namespace sh::ep {

/// +1 or −1: the direction of motion Δx, with Δx = 0 taking the sign of z_prev (+ for 0).
double motion_sign(double dx, double z_prev) noexcept;

/// Eq (22): the Coulomb steady-state z for motion direction sign(dx).
double z_ss(double dx, double z_prev, double z_css) noexcept;

/// The fractional inequality z / z_ss(ẋ) < 1 of eq (23), evaluated without a division.
bool below_steady_state(double z, double zss) noexcept;

/// Eq (24): α(z, ẋ), 0 when (|z| < z_css) ∨ (sgn(ẋ) ≠ sgn(z)), else 1.
double alpha(double z, double dx, double z_prev, double z_css) noexcept;

/// Eqs (24)–(25) then the saturation (eq (13) of Hayward et al.): the two-stage update.
double step_two_stage(double z_prev, double dx, double z_css) noexcept;

/// Eq (28): the consolidated form of the two saturations.
double step_consolidated(double z_prev, double dx, double z_css) noexcept;

/// Eq (29).
double step_eq29(double z_prev, double dx, double z_css) noexcept;

/// Eq (31).
double step_eq31(double z_prev, double dx, double z_css) noexcept;

/// Eqs (2)–(4) = eq (32): clamp the candidate z_c = z_{k−1} + Δx to ±z_css.
double step(double z_prev, double dx, double z_css) noexcept;

}  // namespace sh::ep
