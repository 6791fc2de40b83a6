#pragma once
/// The constraint alone over a pose trajectory (`steadyhand trace`, the Python dfc_trace): the
/// model with an optional theta override, the quaternion check, and the loop over the ticks.
#include "steadyhand/constraints/dfc.hpp"

#include <cstddef>
#include <optional>

namespace sh {

/// The model of `method` with `params`, its theta replaced by `theta` when given (rad). Throws
/// InputError "--theta: …" when FC6 or UC is given a theta or the angle is out of range.
DfcModel trace_model(Method method, DfcParams params, std::optional<double> theta);

/// The quaternion (w, x, y, z) divided by its norm, or nullopt when the norm is off from 1 by more
/// than 1e-6 (or not finite). `norm` receives the norm.
std::optional<Quat> trace_quat(double w, double x, double y, double z, double* norm = nullptr) noexcept;

/// Steps a fresh constraint state over tool[k], target[k] for k in [0, n), calling
/// on_tick(k, output, state) after each tick.
template <class OnTick>
void dfc_trace_run(const DfcModel& model, const Pose* tool, const Pose* target, std::size_t n, OnTick&& on_tick) {
  DfcState state;
  for (std::size_t k = 0; k < n; ++k) {
    const DfcOutput o = dfc_step(model, state, tool[k], target[k]);
    on_tick(k, o, static_cast<const DfcState&>(state));
  }
}

}  // namespace sh
