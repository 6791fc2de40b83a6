#pragma once
/// The per-tick columns of a re-simulated recording: one table shared by `steadyhand export`
/// (--csv and --hdf5) and the Python module's Recording.replay(), so that every consumer names,
/// orders and computes every value through the same code and none can drift from the others.
#include "steadyhand/engine/session.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace sh {

/// How a column is held: the tick index (int64), a real number (float64), a 0/1 flag (bool in
/// Python, uint8 in HDF5), the Phase code (uint8) or the state hash (uint64).
enum class ExportKind : unsigned char { Tick, Real, Flag, Phase, Hash };

struct ExportColumn {
  const char* name;
  ExportKind kind;
  const char* unit;         ///< ASCII: "mm", "rad", "N", "N*mm", "mW", "mJ", "s", "1" (none), …
  const char* description;  ///< one line
  bool hand = false;        ///< present only for a hand-target session (the simulated handle's input)
};

inline constexpr std::size_t kExportColumnCount = 44;
/// The hand-target columns, the table's last ones.
inline constexpr std::size_t kExportHandColumnCount = 7;

/// The columns in their order: tick, t_s; the tool pose x y z (mm) qw qx qy qz; the target pose
/// tx ty tz (mm) tqw tqx tqy tqz; the force fx fy fz (N) and torque mx my mz (N*mm) rendered;
/// separation_mm, contact, power_mW; the elastic displacements ztx zty ztz (mm) zrx zry zrz (rad);
/// the energy ledger work_mJ stored_mJ dissipated_mJ; progress; phase; state_hash; and, for a
/// hand-target session only, the hand target hx hy hz (mm) hqw hqx hqy hqz.
inline constexpr std::array<ExportColumn, kExportColumnCount> kExportColumns = {{
    {"tick", ExportKind::Tick, "tick", "index of the tick, 0-based (1 ms each)"},
    {"t_s", ExportKind::Real, "s", "time of the tick, tick * dt"},
    {"x", ExportKind::Real, "mm", "tool (ring) position x"},
    {"y", ExportKind::Real, "mm", "tool (ring) position y"},
    {"z", ExportKind::Real, "mm", "tool (ring) position z"},
    {"qw", ExportKind::Real, "1", "tool orientation quaternion w"},
    {"qx", ExportKind::Real, "1", "tool orientation quaternion x"},
    {"qy", ExportKind::Real, "1", "tool orientation quaternion y"},
    {"qz", ExportKind::Real, "1", "tool orientation quaternion z"},
    {"tx", ExportKind::Real, "mm", "constraint target position x"},
    {"ty", ExportKind::Real, "mm", "constraint target position y"},
    {"tz", ExportKind::Real, "mm", "constraint target position z"},
    {"tqw", ExportKind::Real, "1", "constraint target quaternion w"},
    {"tqx", ExportKind::Real, "1", "constraint target quaternion x"},
    {"tqy", ExportKind::Real, "1", "constraint target quaternion y"},
    {"tqz", ExportKind::Real, "1", "constraint target quaternion z"},
    {"fx", ExportKind::Real, "N", "force rendered on the tool x (world frame)"},
    {"fy", ExportKind::Real, "N", "force rendered on the tool y (world frame)"},
    {"fz", ExportKind::Real, "N", "force rendered on the tool z (world frame)"},
    {"mx", ExportKind::Real, "N*mm", "torque rendered on the tool x (world frame)"},
    {"my", ExportKind::Real, "N*mm", "torque rendered on the tool y (world frame)"},
    {"mz", ExportKind::Real, "N*mm", "torque rendered on the tool z (world frame)"},
    {"separation_mm", ExportKind::Real, "mm", "ring-wire closest approach"},
    {"contact", ExportKind::Flag, "1", "1 while the ring touches the wire, else 0"},
    {"power_mW", ExportKind::Real, "mW", "power delivered to the tool this tick (< 0: absorbed)"},
    {"ztx", ExportKind::Real, "mm", "translational elastic displacement z_t x"},
    {"zty", ExportKind::Real, "mm", "translational elastic displacement z_t y"},
    {"ztz", ExportKind::Real, "mm", "translational elastic displacement z_t z"},
    {"zrx", ExportKind::Real, "rad", "rotational elastic displacement z_r x (rotation vector)"},
    {"zry", ExportKind::Real, "rad", "rotational elastic displacement z_r y (rotation vector)"},
    {"zrz", ExportKind::Real, "rad", "rotational elastic displacement z_r z (rotation vector)"},
    {"work_mJ", ExportKind::Real, "mJ", "energy ledger: cumulative work delivered to the tool"},
    {"stored_mJ", ExportKind::Real, "mJ", "energy ledger: energy stored in z after this tick"},
    {"dissipated_mJ", ExportKind::Real, "mJ", "energy ledger: -work - stored, turned into heat (>= 0)"},
    {"progress", ExportKind::Real, "1", "arc length of the closest point over the pathway's length, [0, 1]"},
    {"phase", ExportKind::Phase, "code", "0 waiting, 1 running, 2 completed, 3 timed-out"},
    {"state_hash", ExportKind::Hash, "hash", "digest of the simulation state after the tick"},
    {"hx", ExportKind::Real, "mm", "hand target position x (the simulated handle's input)", true},
    {"hy", ExportKind::Real, "mm", "hand target position y (the simulated handle's input)", true},
    {"hz", ExportKind::Real, "mm", "hand target position z (the simulated handle's input)", true},
    {"hqw", ExportKind::Real, "1", "hand target quaternion w", true},
    {"hqx", ExportKind::Real, "1", "hand target quaternion x", true},
    {"hqy", ExportKind::Real, "1", "hand target quaternion y", true},
    {"hqz", ExportKind::Real, "1", "hand target quaternion z", true},
}};

/// The columns a session of `config` has: every one, or all but the hand-target ones.
std::size_t export_column_count(const SessionConfig& config) noexcept;

/// One tick's values in kExportColumns order: `real` holds a Real column's value, `integer` that
/// of a Tick, Flag (0/1), Phase (the code) or Hash column; the other array's entry is 0.
struct ExportRow {
  std::array<double, kExportColumnCount> real{};
  std::array<std::uint64_t, kExportColumnCount> integer{};
};

/// The row of the tick `out` that `session` just stepped from `in`: the tick's output, the
/// constraint's state and progress after it, and the input (the hand target). Hand columns are 0
/// for a session that is not hand-target. Reads the whole centreline (progress): off the 1 kHz path.
ExportRow export_row(const Session& session, const TickInput& in, const TickOutput& out) noexcept;

/// The CSV header line of the first `columns` columns (names joined by commas, no newline).
std::string export_csv_header(std::size_t columns);

/// Appends the first `columns` values of `row` as a CSV line (a Real in the shortest exact form,
/// format_double; an integer in decimal) and a newline to `out`.
void append_export_row(std::string& out, const ExportRow& row, std::size_t columns);

}  // namespace sh
