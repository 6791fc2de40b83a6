#pragma once
/// A simulated haptic handle: what a mouse, gamepad, 3-D mouse or scripted participant drives
/// when there is no force-feedback device. A rigid tool (mass, inertia, damping) is coupled to the
/// user's hand target by a spring–damper in position and orientation, and the constraint wrench
/// acts on the tool, so the constraint visibly resists, redirects and helps.
/// Units: mm, N, N·mm, rad, s; mass kg, inertia kg·mm².
#include "steadyhand/constraints/types.hpp"

namespace sh {

/// Settings of the handle and its coupling. Passive (energy never grows with the hand at rest)
/// for the documented ranges; validate() rejects anything outside them.
struct HandleSettings {
  double mass_kg = 0.15;                  ///< tool mass, (0.01, 10]
  double inertia_kgmm2 = 50.0;            ///< tool rotational inertia about any axis, (1, 1e5]
  double damping_Ns_mm = 0.002;           ///< viscous damping of the tool to the world, N·s/mm, ≥ 0
  double rot_damping_Nmm_s = 0.5;         ///< rotational damping to the world, N·mm·s/rad, ≥ 0
  double coupling_N_mm = 0.4;             ///< hand–tool spring, N/mm, (0, 5]
  double coupling_damping_Ns_mm = 0.008;  ///< hand–tool damper, N·s/mm, ≥ 0
  double rot_coupling_Nmm_rad = 150.0;    ///< hand–tool rotational spring, N·mm/rad, (0, 5000]
  double rot_coupling_damping = 2.5;      ///< hand–tool rotational damper, N·mm·s/rad, ≥ 0
};

/// Throws InputError naming the first setting out of range, or whose combination with
/// dt = 1 ms would make the explicit integration unstable (ω_n·dt ≥ 0.5 or damping·dt/mass ≥ 0.5).
void validate(const HandleSettings& s, double dt = 0.001);

/// The mutable state of the handle.
struct HandleState {
  Pose tool;              ///< tool pose (the ring)
  Vec3 v = Vec3::Zero();  ///< linear velocity, mm/s
  Vec3 w = Vec3::Zero();  ///< angular velocity (world), rad/s
  Pose hand_prev;         ///< last hand target, for the coupling's damper
  bool started = false;
};

/// One tick of semi-implicit Euler: the coupling to `hand` plus `external` (the constraint's
/// wrench from the previous tick) accelerate the tool. The first call places the tool on the hand.
/// Returns the new tool pose. noexcept; no allocation.
const Pose& handle_step(const HandleSettings& s, HandleState& st, const Pose& hand, const Wrench& external,
                        double dt) noexcept;

/// Kinetic energy of the tool plus potential energy of the coupling springs, mJ (N·mm).
double handle_energy(const HandleSettings& s, const HandleState& st, const Pose& hand) noexcept;

}  // namespace sh
