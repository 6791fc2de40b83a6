#include "steadyhand/replays/export_columns.hpp"

#include "steadyhand/base/number_format.hpp"

namespace sh {

std::size_t export_column_count(const SessionConfig& config) noexcept {
  return config.input == InputKind::HandTarget ? kExportColumnCount : kExportColumnCount - kExportHandColumnCount;
}

ExportRow export_row(const Session& s, const TickInput& in, const TickOutput& t) noexcept {
  ExportRow row;
  std::size_t k = 0;
  const auto real = [&row, &k](double v) { row.real[k++] = v; };
  const auto integer = [&row, &k](std::uint64_t v) { row.integer[k++] = v; };
  const auto pose = [&real](const Pose& p) {
    real(p.p.x()), real(p.p.y()), real(p.p.z());
    real(p.q.w()), real(p.q.x()), real(p.q.y()), real(p.q.z());
  };
  integer(t.tick);
  real(static_cast<double>(t.tick) * s.config().params.dt);
  pose(t.tool);
  pose(t.target);
  for (int i = 0; i < 3; ++i) real(t.wrench.force[i]);
  for (int i = 0; i < 3; ++i) real(t.wrench.torque[i]);
  real(t.contact.separation);
  integer(t.contact.contact ? 1 : 0);
  real(t.power_mW);
  const DfcState& d = s.constraint_state();
  for (int i = 0; i < 3; ++i) real(d.z_t[i]);
  for (int i = 0; i < 3; ++i) real(d.z_r[i]);
  real(d.energy.work_mJ), real(d.energy.stored_mJ), real(d.energy.dissipated_mJ);
  real(s.progress());
  integer(static_cast<std::uint64_t>(t.phase));
  integer(t.state_hash);
  if (s.config().input == InputKind::HandTarget) pose(in.pose);
  return row;
}

std::string export_csv_header(std::size_t columns) {
  std::string h;
  for (std::size_t k = 0; k < columns && k < kExportColumnCount; ++k) {
    if (k > 0) h += ',';
    h += kExportColumns[k].name;
  }
  return h;
}

void append_export_row(std::string& out, const ExportRow& row, std::size_t columns) {
  for (std::size_t k = 0; k < columns && k < kExportColumnCount; ++k) {
    if (k > 0) out += ',';
    if (kExportColumns[k].kind == ExportKind::Real)
      append_double(out, row.real[k]);
    else
      out += std::to_string(row.integer[k]);
  }
  out += '\n';
}

}  // namespace sh
