#include "steadyhand/engine/dfc_trace.hpp"

#include "steadyhand/base/errors.hpp"

#include <cmath>

namespace sh {

DfcModel trace_model(Method method, DfcParams params, std::optional<double> theta) {
  if (theta) {
    if (method == Method::FC6)
      throw InputError(
          "--theta: FC6 is the frictional constraint with theta = 0 by definition; use DFC6 for another angle");
    if (method == Method::UC) throw InputError("--theta: UC renders no constraint, so it has no apex angle");
    params.theta = *theta;
    if (MaybeProblem e = validation_error(params)) throw InputError("--theta: " + e->message);
  }
  return DfcModel::make(method, params);
}

std::optional<Quat> trace_quat(double w, double x, double y, double z, double* norm) noexcept {
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  if (norm) *norm = n;
  if (!(std::fabs(n - 1.0) <= 1e-6)) return std::nullopt;
  return Quat(w / n, x / n, y / n, z / n);
}

}  // namespace sh
