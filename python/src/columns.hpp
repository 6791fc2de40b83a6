#pragma once
// Per-tick arrays of a re-simulated run, filled in C++ (no Python objects, so the GIL can be
// released) and handed to Python as numpy arrays at the end. Replay and Session.run share it.
#include "steadyhand/engine/session.hpp"
#include "steadyhand/replays/export_columns.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <vector>

namespace sh::python {

class TickColumns {
 public:
  /// The columns of kExportColumns (replays/export_columns.hpp), the hand target's only when `hand`.
  TickColumns(bool hand, std::size_t reserve);
  /// Appends the tick `out` the session just stepped from `in`.
  void append(const Session& s, const TickInput& in, const TickOutput& out);
  std::size_t size() const noexcept { return tick_.size(); }
  /// The arrays by name, in kExportColumns order (needs the GIL): tick int64, contact bool, phase
  /// uint8 (the Phase code), state_hash uint64, the rest float64. Each array takes over its
  /// column's memory (no copy), and the columns are left empty.
  pybind11::dict take_dict();

 private:
  std::size_t columns_;
  std::vector<std::int64_t> tick_;
  std::vector<std::uint8_t> contact_, phase_;
  std::vector<std::uint64_t> hash_;
  std::vector<std::vector<double>> real_;  // the Real columns, in their order
};

/// One tick's values by name, as Python numbers (Session.step).
pybind11::dict tick_dict(const Session& s, const TickInput& in, const TickOutput& out);

/// The session's metrics (section IV) as a dict.
pybind11::dict metrics_dict(const Metrics& m);

/// Raises KeyboardInterrupt (through pybind11::error_already_set) when a signal is pending;
/// acquires the GIL for the check. For the long loops that run with the GIL released.
void check_signals();

}  // namespace sh::python
