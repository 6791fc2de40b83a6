#include "steadyhand/constraints/params.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace sh {

namespace {
constexpr DfcParamField kFields[] = {
    {"f_c", &DfcParams::f_c, "N"},
    {"sigma_t0", &DfcParams::sigma_t0, "N/mm"},
    {"sigma_t1", &DfcParams::sigma_t1, "N*s/mm"},
    {"sigma_t2", &DfcParams::sigma_t2, "N*s/mm"},
    {"tau_c", &DfcParams::tau_c, "N*mm"},
    {"sigma_r0", &DfcParams::sigma_r0, "N*mm/rad"},
    {"sigma_r1", &DfcParams::sigma_r1, "N*mm*s/rad"},
    {"sigma_r2", &DfcParams::sigma_r2, "N*mm*s/rad"},
    {"theta", &DfcParams::theta, "rad"},
    {"dt", &DfcParams::dt, "s"},
};
constexpr DfcParamField kCouplingFields[] = {
    {"coupling", &DfcParams::coupling, "dimensionless"},
    {"coupling_length", &DfcParams::coupling_length, "mm/rad"},
};
// The characteristic length's range, mm/rad: the ring's size is tens of mm; beyond 1 m per radian the
// wedge is a translation-only rule.
constexpr double kMaxCouplingLength = 1000.0;

// The time step's documented range, s: from 10 kHz … 100 kHz rates down to 100 Hz. Below it a run
// of any length is billions of ticks (dt = 1e-300 never ends); above it the explicit friction
// update is no longer the paper's 1 kHz model.
constexpr double kMinDt = 1e-5;
constexpr double kMaxDt = 0.01;

Problem bad(std::string_view key, double v, std::string_view why) {
  std::ostringstream s;
  s.precision(17);
  s << "invalid parameter " << key << " = " << v << ": " << why;
  return {s.str(), std::nullopt};
}
}  // namespace

const DfcParamField* dfc_param_fields(std::size_t* count) noexcept {
  *count = sizeof(kFields) / sizeof(kFields[0]);
  return kFields;
}

const DfcParamField* dfc_coupling_fields(std::size_t* count) noexcept {
  *count = sizeof(kCouplingFields) / sizeof(kCouplingFields[0]);
  return kCouplingFields;
}

namespace {
MaybeProblem coupling_error(const DfcParams& p) {
  // At κ = 1 the wedge is a line, beyond it only the origin: the set would stop mixing and start locking.
  if (p.coupling < 0.0 || p.coupling >= 1.0) return bad("coupling", p.coupling, "must lie in [0, 1)");
  if (p.coupling_length <= 0.0 || p.coupling_length > kMaxCouplingLength)
    return bad("coupling_length", p.coupling_length, "the characteristic length must be in (0, 1000] mm/rad");
  return std::nullopt;
}
}  // namespace

MaybeProblem validation_error(const DfcParams& p) {
  for (const auto& f : kFields) {
    const double v = p.*f.member;
    if (!std::isfinite(v)) return bad(f.key, v, "must be a finite number");
  }
  for (const auto& f : kCouplingFields) {
    const double v = p.*f.member;
    if (!std::isfinite(v)) return bad(f.key, v, "must be a finite number");
  }
  const auto nonneg = [&](std::string_view key, double v) -> MaybeProblem {
    if (v < 0.0) return bad(key, v, "must be >= 0");
    return std::nullopt;
  };
  const auto positive = [&](std::string_view key, double v, std::string_view what) -> MaybeProblem {
    if (v <= 0.0) return bad(key, v, std::string(what) + " must be > 0");
    return std::nullopt;
  };
  for (const MaybeProblem& e :
       {nonneg("f_c", p.f_c), positive("sigma_t0", p.sigma_t0, "the stiffness"), nonneg("sigma_t1", p.sigma_t1),
        nonneg("sigma_t2", p.sigma_t2), nonneg("tau_c", p.tau_c), positive("sigma_r0", p.sigma_r0, "the stiffness"),
        nonneg("sigma_r1", p.sigma_r1), nonneg("sigma_r2", p.sigma_r2), positive("dt", p.dt, "the time step")}) {
    if (e) return e;
  }
  if (p.dt < kMinDt || p.dt > kMaxDt) return bad("dt", p.dt, "the time step must be in [1e-05, 0.01] s");
  if (p.theta < 0.0 || p.theta > std::numbers::pi / 2)
    return bad("theta", p.theta, "must lie in [0, pi/2] rad so that the cone stays convex");
  return coupling_error(p);
}

void validate(const DfcParams& p) {
  if (MaybeProblem e = validation_error(p)) throw InputError(e->message);
}

}  // namespace sh
