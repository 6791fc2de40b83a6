#pragma once
/// DFC6C: the projection that couples translation and rotation (docs/coupled-dfc.md).
///
/// The set of one tick is K = (C_t × C_r) ∩ W, with C_t, C_r the two cones of DFC6 (each within its
/// Coulomb ball) and W the wedge  κ·a_t ≤ ℓ·a_r  and  κ·ℓ·a_r ≤ a_t  on the axial parts
/// a_t = z_t · p̂_t (mm) and a_r = z_r · p̂_r (rad), κ the coupling weight in [0, 1) and ℓ the
/// characteristic length (mm/rad). K is closed, convex and contains 0; at κ = 0 it is C_t × C_r.
/// The projection is taken in the energy metric ‖z‖²_M = σ_t0‖z_t‖² + σ_r0‖z_r‖², so that the
/// stored energy is ½‖z‖²_M.
#include "steadyhand/constraints/cone.hpp"
#include "steadyhand/constraints/types.hpp"

namespace sh {

/// The convex set K of one tick, and the metric it is projected in.
struct CoupledSet {
  Vec3 p_t = Vec3::Zero();  ///< translational penetration (the cone's axis), mm
  Vec3 p_r = Vec3::Zero();  ///< rotational penetration, rad
  ConeAngle cone;           ///< apex angle θ, both cones
  double zt_css = 3.0;      ///< radius of C_t, mm
  double zr_css = 0.2;      ///< radius of C_r, rad
  double sigma_t0 = 1.0;    ///< metric weight of translation, N/mm
  double sigma_r0 = 100.0;  ///< metric weight of rotation, N·mm/rad
  double coupling = 0.0;    ///< κ in [0, 1), dimensionless
  double length = 10.0;     ///< ℓ > 0, mm/rad
};

struct CoupledProjection {
  Vec3 z_t = Vec3::Zero();  ///< mm
  Vec3 z_r = Vec3::Zero();  ///< rad
  ConeCase case_t = ConeCase::Zero;
  ConeCase case_r = ConeCase::Zero;
  bool coupled = false;  ///< the wedge was active: the result differs from the per-block projections
};

/// arg min over w in K of ‖w − z_c‖_M, for the candidate z_c = (zt_c, zr_c).
/// With κ = 0, or a penetration shorter than kMinPenetration, the result is DFC6's, bit for bit.
CoupledProjection project_coupled(const Vec3& zt_c, const Vec3& zr_c, const CoupledSet& set) noexcept;

/// Whether (z_t, z_r) lies in K, each inequality allowed a slack of tol (in mm, or rad).
bool in_coupled_set(const Vec3& z_t, const Vec3& z_r, const CoupledSet& set, double tol) noexcept;

}  // namespace sh
