#pragma once
// `steadyhand export --hdf5`: the per-tick columns of replays/export_columns.hpp as one HDF5
// dataset each (chunked, shuffle + deflate), with units and the recording's header and summary as
// attributes, for h5py and MATLAB's h5read. Written to a temporary beside the target and renamed
// into place on commit(); nothing is left behind otherwise.
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/replays/export_columns.hpp"
#include "steadyhand/replays/header.hpp"
#include "steadyhand/replays/summary.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace sh {

class Hdf5Export {
 public:
  /// Rows buffered per column before they are appended, and the datasets' chunk length.
  static constexpr std::size_t kChunkRows = 8192;

  /// Creates the temporary file and one empty dataset per column of `header`'s session. Throws
  /// InputError (the path and the problem) when the file cannot be created.
  Hdf5Export(const std::string& path, const ReplayHeader& header);
  ~Hdf5Export();
  Hdf5Export(const Hdf5Export&) = delete;
  Hdf5Export& operator=(const Hdf5Export&) = delete;

  /// Appends one tick's row. Throws InputError on a write error.
  void append(const ExportRow& row);
  /// Writes the buffered rows and the file's attributes (the header, `summary` when there is one,
  /// the tick count and whether the recording was complete), closes the file and renames it into
  /// place. Throws InputError on failure (the temporary is removed).
  void commit(const std::optional<RunSummary>& summary, std::uint64_t ticks, bool complete);

 private:
  void flush();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sh
