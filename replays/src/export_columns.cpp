#include "steadyhand/replays/export_columns.hpp"

#include "steadyhand/base/number_format.hpp"

namespace sh {

std::array<double, kExportColumnCount> export_values(const TickOutput& t, double dt) noexcept {
  std::array<double, kExportColumnCount> v{};
  std::size_t k = 0;
  v[k++] = static_cast<double>(t.tick);
  v[k++] = static_cast<double>(t.tick) * dt;
  for (const Pose* p : {&t.tool, &t.target}) {
    v[k++] = p->p.x(), v[k++] = p->p.y(), v[k++] = p->p.z();
    v[k++] = p->q.w(), v[k++] = p->q.x(), v[k++] = p->q.y(), v[k++] = p->q.z();
  }
  for (int i = 0; i < 3; ++i) v[k++] = t.wrench.force[i];
  for (int i = 0; i < 3; ++i) v[k++] = t.wrench.torque[i];
  v[k++] = t.contact.separation;
  v[k++] = t.contact.contact ? 1.0 : 0.0;
  v[k++] = t.power_mW;
  return v;
}

std::string export_csv_header() {
  std::string h;
  for (const ExportColumn& c : kExportColumns) {
    if (!h.empty()) h += ',';
    h += c.name;
  }
  return h;
}

void append_export_row(std::string& out, const TickOutput& t, double dt) {
  const std::array<double, kExportColumnCount> v = export_values(t, dt);
  for (std::size_t k = 0; k < kExportColumnCount; ++k) {
    if (k > 0) out += ',';
    switch (kExportColumns[k].kind) {
      case ExportKind::Tick:
        out += std::to_string(t.tick);
        break;
      case ExportKind::Flag:
        out += v[k] != 0.0 ? '1' : '0';
        break;
      case ExportKind::Real:
        append_double(out, v[k]);
        break;
    }
  }
  out += '\n';
}

}  // namespace sh
