#pragma once
/// Parameters of the frictional constraints (Table I of the paper) and their validation.
#include "steadyhand/base/errors.hpp"

#include <string>
#include <string_view>

namespace sh {

/// Settings of a 6-DOF (dynamic) frictional constraint. Defaults are the paper's Table I.
struct DfcParams {
  double f_c = 3.0;          ///< Coulomb force, N (the largest static constraint force).
  double sigma_t0 = 1.0;     ///< Translational friction stiffness, N/mm.
  double sigma_t1 = 0.0;     ///< Translational tangential-compliance damping, N·s/mm.
  double sigma_t2 = 0.0025;  ///< Translational viscous friction, N·s/mm.
  double tau_c = 20.0;       ///< Coulomb torque, N·mm.
  double sigma_r0 = 100.0;   ///< Rotational friction stiffness, N·mm/rad.
  double sigma_r1 = 0.0;     ///< Rotational tangential-compliance damping, N·mm·s/rad.
  double sigma_r2 = 0.002;   ///< Rotational viscous friction, N·mm·s/rad.
  double theta = 0.4;        ///< Apex angle of the redirection cone, rad, in [0, π/2].
  double dt = 0.001;         ///< Haptic time step, s.
  // DFC6C only (docs/coupled-dfc.md); not part of the paper's Table I, nor of dfc_param_fields().
  double coupling = 0.2;          ///< Coupling weight κ in [0, 1): the least ratio of the two blocks' loads.
  double coupling_length = 10.0;  ///< Characteristic length ℓ, mm/rad: compares z_t (mm) with z_r (rad).
};

/// One named field of DfcParams, for loaders and messages.
struct DfcParamField {
  std::string_view key;
  double DfcParams::*member;
  std::string_view unit;
};

/// Every field of DfcParams with its key (as in the parameters file) and unit, in a fixed order.
const DfcParamField* dfc_param_fields(std::size_t* count) noexcept;

/// The coupling fields of DfcParams (coupling, coupling_length), which only DFC6C reads. They are
/// kept apart from dfc_param_fields() so that what lists those (recordings' headers) is unchanged.
const DfcParamField* dfc_coupling_fields(std::size_t* count) noexcept;

/// Throws InputError naming the key and value of the first out-of-range parameter:
/// a negative or non-finite gain, zero stiffness, θ outside [0, π/2], a non-positive Δt, a coupling
/// weight outside [0, 1), a characteristic length outside (0, 1000] mm/rad.
void validate(const DfcParams& p);

/// Like validate, but returns the problem instead (nullopt when valid).
MaybeProblem validation_error(const DfcParams& p);

}  // namespace sh
