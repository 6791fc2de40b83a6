// steadyhand.dfc_trace: the constraint alone over a pose trajectory, as `steadyhand trace`.
#include "bindings.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/dfc_trace.hpp"
#include "steadyhand/engine/params_file.hpp"
#include "steadyhand/engine/session_options.hpp"

#include <array>
#include <vector>

namespace sh::python {

namespace {

using Poses = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;

inline constexpr std::array<const char*, 12> kTraceColumns = {"fx",  "fy",  "fz",  "mx",  "my",  "mz",
                                                              "ztx", "zty", "ztz", "zrx", "zry", "zrz"};

// Rows of (N, 7) poses (x y z qw qx qy qz), the quaternions checked and normalised as trace does.
std::vector<Pose> poses_of(const Poses& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 7)
    throw pybind11::value_error(std::string(what) +
                                ": expected an array of shape (N, 7) (x, y, z in mm, qw, qx, qy, qz)");
  std::vector<Pose> out(static_cast<std::size_t>(a.shape(0)));
  const double* v = a.data();
  for (std::size_t k = 0; k < out.size(); ++k, v += 7) {
    double n = 0.0;
    const std::optional<Quat> q = trace_quat(v[3], v[4], v[5], v[6], &n);
    if (!q)
      throw pybind11::value_error(std::string(what) + ": row " + std::to_string(k) + ": quaternion norm " +
                                  std::to_string(n) + " is off from 1 by more than 1e-6");
    out[k].p = Vec3(v[0], v[1], v[2]);
    out[k].q = *q;
  }
  return out;
}

pybind11::dict dfc_trace(const std::string& method, const Poses& tool_poses, const Poses& target_poses,
                         const std::string& params, std::optional<double> theta) {
  const Method m = method_option(method);
  const DfcModel model = trace_model(m, params.empty() ? DfcParams{} : load_dfc_params(params), theta);
  const std::vector<Pose> tool = poses_of(tool_poses, "tool_poses");
  const std::vector<Pose> target = poses_of(target_poses, "target_poses");
  if (tool.size() != target.size())
    throw pybind11::value_error("target_poses: " + std::to_string(target.size()) + " rows, tool_poses has " +
                                std::to_string(tool.size()));
  const auto n = static_cast<pybind11::ssize_t>(tool.size());
  pybind11::array_t<double> v({n, pybind11::ssize_t{12}});
  double* out = v.mutable_data();
  {
    pybind11::gil_scoped_release release;
    dfc_trace_run(
        model, tool.data(), target.data(), tool.size(), [&](std::size_t k, const DfcOutput& o, const DfcState& s) {
          double* row = out + 12 * k;
          for (int i = 0; i < 3; ++i)
            row[i] = o.wrench.force[i], row[3 + i] = o.wrench.torque[i], row[6 + i] = s.z_t[i], row[9 + i] = s.z_r[i];
        });
  }
  pybind11::dict d;
  pybind11::array_t<std::int64_t> tick(n);
  for (pybind11::ssize_t k = 0; k < n; ++k) tick.mutable_at(k) = k;
  d["tick"] = tick;
  for (std::size_t c = 0; c < kTraceColumns.size(); ++c)
    d[kTraceColumns[c]] = v[pybind11::make_tuple(pybind11::slice(pybind11::none(), pybind11::none(), pybind11::none()),
                                                 static_cast<int>(c))]
                              .attr("copy")();
  d["theta"] = model.theta;
  return d;
}

}  // namespace

void bind_trace(pybind11::module_& m) {
  using namespace pybind11::literals;
  m.def(
      "dfc_trace", &dfc_trace, "method"_a, "tool_poses"_a, "target_poses"_a, "params"_a = "",
      "theta"_a = pybind11::none(),
      "Runs the constraint `method` (UC, DFC3T, DFC3R, FC6, DFC6, DFC6C) alone over tool and target poses (two (N, 7) "
      "arrays: x, y, z in mm, qw, qx, qy, qz; quaternions within 1e-6 of unit norm, normalised), as "
      "`steadyhand trace`. params: a TOML parameters file ('' = Table I); theta: the apex angle, rad. Returns "
      "tick (0..N-1), fx fy fz (N), mx my mz (N*mm), ztx zty ztz (mm), zrx zry zrz (rad) as arrays, and theta.");
}

}  // namespace sh::python
