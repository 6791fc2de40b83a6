#pragma once
/// The 6-DOF dynamic frictional constraint: one haptic tick of eqs (7)–(21), with an energy ledger.
/// Constant model (DfcModel) apart from mutable state (DfcState); the step allocates nothing and
/// cannot throw.
#include "steadyhand/constraints/cone.hpp"
#include "steadyhand/constraints/method.hpp"
#include "steadyhand/constraints/params.hpp"
#include "steadyhand/constraints/types.hpp"

#include <cstdint>

namespace sh {

/// The validated, derived constants of one constraint: built once, read every tick.
struct DfcModel {
  DfcParams params;
  Method method = Method::DFC6;
  bool translate = true;  ///< render the translational part
  bool rotate = true;     ///< render the rotational part
  double theta = 0.4;     ///< effective apex angle, rad (0 for FC6)
  ConeAngle cone;         ///< θ with its cosine and sine
  double zt_css = 3.0;    ///< f_C / σ_t0, mm: radius of the translational cone
  double zr_css = 0.2;    ///< τ_C / σ_r0, rad: radius of the rotational cone
  bool coupled = false;   ///< DFC6C with κ > 0: the two blocks are projected together (coupled.hpp)

  /// Validates params (throws InputError naming the key) and derives the constants.
  /// FC6 uses θ = 0 whatever params.theta says; only DFC6C reads the coupling parameters.
  static DfcModel make(Method method, const DfcParams& params = {});
};

/// Energy bookkeeping of the constraint, in mJ (= N·mm) and mW (= N·mm/s).
struct EnergyLedger {
  double power_mW = 0.0;       ///< P_k = f·ẋ + τ·ω delivered to the tool this tick (< 0: absorbed)
  double stored_mJ = 0.0;      ///< ½σ_t0‖z_t‖² + ½σ_r0‖z_r‖² after this tick
  double work_mJ = 0.0;        ///< Σ P_k Δt: cumulative work delivered to the tool
  double dissipated_mJ = 0.0;  ///< −work − stored: energy the constraint has turned into heat (≥ 0)
};

/// The mutable state of one constraint between ticks.
struct DfcState {
  Vec3 x_prev = Vec3::Zero();
  Quat q_prev = Quat::Identity();
  Vec3 z_t = Vec3::Zero();  ///< translational elastic displacement, mm
  Vec3 z_r = Vec3::Zero();  ///< rotational elastic displacement (rotation vector), rad
  std::uint64_t ticks = 0;  ///< ticks stepped (0: the next tick is the first)
  EnergyLedger energy;
};

/// What one tick produced.
struct DfcOutput {
  Wrench wrench;            ///< on the tool, world frame
  Vec3 p_t = Vec3::Zero();  ///< translational penetration x − target, mm
  Vec3 p_r = Vec3::Zero();  ///< rotational penetration log(q ⊗ t⁻¹), rad
  ConeCase case_t = ConeCase::Zero;
  ConeCase case_r = ConeCase::Zero;
  bool fault = false;    ///< a non-finite input: the wrench is zero and the state untouched
  bool coupled = false;  ///< DFC6C: the coupling wedge was active this tick
};

/// One tick k: tool pose x_k (unit quaternion), target pose; updates state, returns the wrench.
DfcOutput dfc_step(const DfcModel& model, DfcState& state, const Pose& tool, const Pose& target) noexcept;

}  // namespace sh
