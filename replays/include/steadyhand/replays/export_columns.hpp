#pragma once
/// The per-tick columns of `steadyhand export --csv`, shared by the CSV writer and the Python
/// module's Recording.replay(), so that both compute every value through the same code.
#include "steadyhand/engine/session.hpp"

#include <array>
#include <cstddef>
#include <string>

namespace sh {

/// How a column is written: the tick index, a real number (format_double) or a 0/1 flag.
enum class ExportKind : unsigned char { Tick, Real, Flag };

struct ExportColumn {
  const char* name;
  ExportKind kind;
};

inline constexpr std::size_t kExportColumnCount = 25;

/// The columns in file order: tick, t_s (s), tool pose x y z (mm) qw qx qy qz, target pose tx ty tz
/// (mm) tqw tqx tqy tqz, force fx fy fz (N), torque mx my mz (N·mm), separation_mm, contact (0/1),
/// power_mW.
inline constexpr std::array<ExportColumn, kExportColumnCount> kExportColumns = {{
    {"tick", ExportKind::Tick},
    {"t_s", ExportKind::Real},
    {"x", ExportKind::Real},
    {"y", ExportKind::Real},
    {"z", ExportKind::Real},
    {"qw", ExportKind::Real},
    {"qx", ExportKind::Real},
    {"qy", ExportKind::Real},
    {"qz", ExportKind::Real},
    {"tx", ExportKind::Real},
    {"ty", ExportKind::Real},
    {"tz", ExportKind::Real},
    {"tqw", ExportKind::Real},
    {"tqx", ExportKind::Real},
    {"tqy", ExportKind::Real},
    {"tqz", ExportKind::Real},
    {"fx", ExportKind::Real},
    {"fy", ExportKind::Real},
    {"fz", ExportKind::Real},
    {"mx", ExportKind::Real},
    {"my", ExportKind::Real},
    {"mz", ExportKind::Real},
    {"separation_mm", ExportKind::Real},
    {"contact", ExportKind::Flag},
    {"power_mW", ExportKind::Real},
}};

/// One tick's values in kExportColumns order; `dt` is the configuration's tick length, s. The
/// Tick column holds t.tick as a double (exact below 2^53), a Flag column 0 or 1.
std::array<double, kExportColumnCount> export_values(const TickOutput& t, double dt) noexcept;

/// The CSV header line (the column names joined by commas, no newline).
std::string export_csv_header();

/// Appends one tick's CSV row (the values of export_values, each as its kind is written, and a
/// newline) to `out`.
void append_export_row(std::string& out, const TickOutput& t, double dt);

}  // namespace sh
