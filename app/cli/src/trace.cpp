#include "steadyhand/cli/trace.hpp"

#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/engine/dfc_trace.hpp"
#include "steadyhand/engine/params_file.hpp"
#include "steadyhand/engine/workspace.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

namespace sh {

namespace {

constexpr std::array<const char*, 15> kColumns = {"tick", "x",  "y",  "z",   "qw",  "qx",  "qy", "qz",
                                                  "tx",   "ty", "tz", "tqw", "tqx", "tqy", "tqz"};

std::string at(const std::string& name, std::size_t line) { return name + ":" + std::to_string(line) + ": "; }

std::string col(std::size_t c) { return "column " + std::to_string(c + 1) + " (" + kColumns[c] + ")"; }

std::string quote(std::string_view s) {
  constexpr std::size_t kMax = 40;
  return "'" + std::string(s.substr(0, kMax)) + (s.size() > kMax ? "...'" : "'");
}

Quat checked_quat(const std::array<double, 15>& v, std::size_t c0, const std::string& where) {
  double n = 0.0;
  const std::optional<Quat> q = trace_quat(v[c0], v[c0 + 1], v[c0 + 2], v[c0 + 3], &n);
  if (!q) {
    std::ostringstream s;
    s.precision(17);
    s << where << "columns " << c0 + 1 << "-" << c0 + 4 << " (" << kColumns[c0] << ".." << kColumns[c0 + 3]
      << "): quaternion norm " << n << " is off from 1 by more than 1e-6";
    throw InputError(s.str());
  }
  return *q;
}

// A position far outside any workspace gives absurd forces (1e300 mm: an infinite peak force).
Vec3 checked_position(const std::array<double, 15>& v, std::size_t c0, const std::string& where) {
  const Vec3 p(v[c0], v[c0 + 1], v[c0 + 2]);
  if (!position_in_workspace(p))
    throw InputError(where + "columns " + std::to_string(c0 + 1) + "-" + std::to_string(c0 + 3) + " (" + kColumns[c0] +
                     ".." + kColumns[c0 + 2] + "): the position (" + format_double(p.x()) + ", " +
                     format_double(p.y()) + ", " + format_double(p.z()) + ") mm is outside the workspace (at most " +
                     format_double(kWorkspaceRadiusMm) + " mm from the origin)");
  return p;
}

}  // namespace

std::vector<TraceRow> parse_trace_csv(const std::string& text, const std::string& name) {
  std::vector<TraceRow> rows;
  std::size_t pos = 0;
  std::size_t line_no = 0;
  bool header_seen = false;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    const bool has_lf = end != std::string::npos;
    if (!has_lf) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = has_lf ? end + 1 : end;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    if (!header_seen) {
      if (line != kTraceInputHeader)
        throw InputError(at(name, line_no) + "the header must be exactly '" + kTraceInputHeader + "', found " +
                         quote(line));
      header_seen = true;
      continue;
    }
    if (line.empty()) throw InputError(at(name, line_no) + "empty line (expected 15 columns)");

    std::array<std::string_view, 15> fields;
    std::size_t n = 0;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      const std::string_view f = line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
      if (n < fields.size()) fields[n] = f;
      ++n;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (n != fields.size())
      throw InputError(at(name, line_no) + std::to_string(n) + " columns, expected 15 (" +
                       (n < fields.size() ? "missing " + col(n) : "extra column " + std::to_string(16)) + ")");

    std::array<double, 15> v{};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::optional<double> d = parse_double(fields[c]);
      if (!d) throw InputError(at(name, line_no) + col(c) + ": " + quote(fields[c]) + " is not a number");
      if (!std::isfinite(*d)) throw InputError(at(name, line_no) + col(c) + ": " + quote(fields[c]) + " is not finite");
      v[c] = *d;
    }
    TraceRow r;
    if (v[0] != std::floor(v[0]) || std::fabs(v[0]) > 9.0e15)
      throw InputError(at(name, line_no) + col(0) + ": " + quote(fields[0]) + " is not an integer tick");
    r.tick = static_cast<std::int64_t>(v[0]);
    if (!rows.empty() && r.tick != rows.back().tick + 1)
      throw InputError(at(name, line_no) + col(0) + ": tick " + std::to_string(r.tick) + " does not follow tick " +
                       std::to_string(rows.back().tick) + " (ticks must be consecutive)");
    r.tool.p = checked_position(v, 1, at(name, line_no));
    r.tool.q = checked_quat(v, 4, at(name, line_no));
    r.target.p = checked_position(v, 8, at(name, line_no));
    r.target.q = checked_quat(v, 11, at(name, line_no));
    rows.push_back(r);
  }
  if (!header_seen) throw InputError(name + ": empty file (expected the header '" + kTraceInputHeader + "')");
  return rows;
}

TraceSummary run_trace(const TraceOptions& opt) {
  const DfcParams params = opt.params_file.empty() ? DfcParams{} : load_dfc_params(opt.params_file);
  const DfcModel model = trace_model(opt.method, params, opt.theta);

  const std::vector<TraceRow> rows =
      parse_trace_csv(read_text_file(opt.input, kMaxDataFileBytes, "the input file"), opt.input);

  TraceSummary sum;
  sum.theta = model.theta;
  std::string out;
  out.reserve(64 + rows.size() * 200);
  out += kTraceOutputHeader;
  out += '\n';
  std::vector<Pose> tool(rows.size()), target(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) tool[k] = rows[k].tool, target[k] = rows[k].target;
  DfcState last;
  dfc_trace_run(
      model, tool.data(), target.data(), rows.size(), [&](std::size_t k, const DfcOutput& o, const DfcState& state) {
        out += std::to_string(rows[k].tick);
        for (const Vec3* v : std::array<const Vec3*, 4>{&o.wrench.force, &o.wrench.torque, &state.z_t, &state.z_r})
          for (int i = 0; i < 3; ++i) {
            out += ',';
            append_double(out, (*v)[i]);
          }
        out += '\n';
        sum.peak_force_N = std::max(sum.peak_force_N, o.wrench.force.norm());
        sum.peak_torque_Nmm = std::max(sum.peak_torque_Nmm, o.wrench.torque.norm());
        sum.max_stored_mJ = std::max(sum.max_stored_mJ, state.energy.stored_mJ);
        last = state;
      });
  sum.ticks = rows.size();
  sum.work_mJ = last.energy.work_mJ;
  sum.dissipated_mJ = last.energy.dissipated_mJ;

  AtomicFile file(opt.output);
  file.write(out);
  file.commit();
  return sum;
}

}  // namespace sh
