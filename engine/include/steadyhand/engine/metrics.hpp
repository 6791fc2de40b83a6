#pragma once
/// The measures of the paper's section IV, accumulated over the ticks of a traversal.
#include <cstdint>

namespace sh {

/// Running totals over the ticks of the traversal (phase Running). Units in the names.
///
/// Separation is the minimum ring–wire surface distance (Bullet), capped at the measured range.
/// A ring that is off the wire — the centreline outside its hole, which a real ring can only reach
/// by the wire passing through it — counts as in contact with separation 0, as the paper's
/// "completely pushed through the pathway" runs did (UC: 0.14 mm mean separation at 82 % contact).
struct Metrics {
  std::uint64_t traversal_ticks = 0;  ///< ticks while running
  std::uint64_t contact_ticks = 0;    ///< of those, ticks with the ring touching the wire
  std::uint64_t fault_ticks = 0;      ///< ticks whose input was not finite (wrench zeroed)
  double separation_sum_mm = 0.0;     ///< Σ separation (each capped at the measured range)
  double power_sum_mW = 0.0;          ///< Σ P_k, power delivered to the tool
  double energy_absorbed_mJ = 0.0;    ///< −Σ P_k Δt: energy the constraint took from the user
  double path_length_mm = 0.0;        ///< Σ ‖Δx‖ of the tool
  double peak_force_N = 0.0;
  double peak_torque_Nmm = 0.0;
  double completion_s = -1.0;  ///< time from the start of the run to completion; −1 if not

  /// Mean ring–pathway separation over the traversal, mm (0 with no traversal).
  double mean_separation_mm() const noexcept {
    return traversal_ticks ? separation_sum_mm / static_cast<double>(traversal_ticks) : 0.0;
  }
  /// Percentage of traversal ticks in contact.
  double contact_percent() const noexcept {
    return traversal_ticks ? 100.0 * static_cast<double>(contact_ticks) / static_cast<double>(traversal_ticks) : 0.0;
  }
  /// Mean power delivered to the tool over the traversal, mW (negative: absorbed).
  double mean_power_mW() const noexcept {
    return traversal_ticks ? power_sum_mW / static_cast<double>(traversal_ticks) : 0.0;
  }
};

}  // namespace sh
