#pragma once
// The classes behind the Python module (python/steadyhand/__init__.py re-exports them).
#include "steadyhand/devices/participant/population.hpp"
#include "steadyhand/engine/session.hpp"
#include "steadyhand/replays/reader.hpp"
#include "steadyhand/study/report.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace sh::python {

/// A damaged recording: the reader's one-line message and the byte offset where the valid data
/// ends (raised in Python as steadyhand.RecordingError, a ValueError with an `offset`).
class RecordingError : public std::runtime_error {
 public:
  RecordingError(const std::string& what, std::uint64_t offset) : std::runtime_error(what), offset_(offset) {}
  std::uint64_t offset() const noexcept { return offset_; }

 private:
  std::uint64_t offset_;
};

/// A recording, read one chunk at a time: opening it reads the header, checks every chunk and
/// keeps only what they say about themselves (memory: one chunk, whatever the file's length); the
/// inputs and the re-simulation read the file again, for the tick range asked.
class Recording {
 public:
  /// Reads the file at `path` one chunk at a time (inputs(), read_inputs() and replay() read it again).
  Recording(const std::string& path, bool allow_partial);
  /// Per-tick arrays of ticks [start, until) of the re-simulation through `method` (the recorded one
  /// when unset), stopping after `until` ticks.
  pybind11::dict replay(const std::optional<std::string>& method, std::optional<std::int64_t> until,
                        std::int64_t start) const;
  /// The recorded inputs of ticks [start, until) (clamped to the ticks the file holds) as arrays.
  pybind11::dict read_inputs(std::int64_t start, std::optional<std::int64_t> until) const;
  /// All the recorded inputs (read_inputs over the whole file), read on first use and kept.
  pybind11::dict inputs();

  const std::string& name() const noexcept { return name_; }
  pybind11::dict header() const { return header_; }
  pybind11::object summary() const { return summary_; }
  bool complete() const noexcept { return complete_; }
  const std::string& tail_message() const noexcept { return tail_message_; }
  std::uint64_t valid_end() const noexcept { return valid_end_; }
  std::uint64_t ticks() const noexcept { return ticks_; }

 private:
  /// The file opened again, checked to be the one this object read (its size and header).
  ReplaySource reopen() const;

  std::string name_;
  pybind11::dict header_;
  pybind11::object summary_ = pybind11::none();
  pybind11::object inputs_ = pybind11::none();
  bool complete_ = false;
  std::string tail_message_;
  std::uint64_t valid_end_ = 0;
  std::uint64_t ticks_ = 0;
  std::uint64_t file_size_ = 0;
  std::string header_json_;
  bool hand_ = false;
  double dt_ = 0.001;
};

/// A member of the simulated-participant population (steadyhand.Participant).
struct Participant {
  std::uint64_t index = 0;
  std::uint64_t seed = 1;
  std::optional<std::string> population;  ///< the population file, or the built-in population
  ParticipantParams params;
};

/// The path `path` (str or os.PathLike) names, opened once through Python's os.open() so that a
/// missing or unreadable file raises the OSError Python users expect (FileNotFoundError,
/// PermissionError); non-blocking, so that a FIFO is not waited on.
std::string readable_path(const pybind11::object& path);

/// The population file `path` names (None: the built-in population). OSError, ValueError.
ParticipantPopulation population_of(const pybind11::object& path);

/// The runs by runs.csv's column names, in its order, as numpy arrays (study(), sweep_table()).
pybind11::dict runs_dict(const std::vector<ReportRun>& runs);

void bind_recording(pybind11::module_& m);
void bind_participant(pybind11::module_& m);
void bind_study(pybind11::module_& m);
void bind_session(pybind11::module_& m);
void bind_trace(pybind11::module_& m);
void bind_sweep(pybind11::module_& m);
void bind_stats(pybind11::module_& m);
void bind_experiment(pybind11::module_& m);

}  // namespace sh::python
