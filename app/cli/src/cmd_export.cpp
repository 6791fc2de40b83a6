// `steadyhand export`: a recording re-simulated into per-tick columns for other tools, as CSV
// and/or HDF5 (the columns of replays/export_columns.hpp, those of Python's Recording.replay()).
#include "steadyhand/cli/cmd_export.hpp"
#include "hdf5_export.hpp"
#include "steadyhand/base/atomic_file.hpp"
#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/option_groups.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/export_columns.hpp"

#include <cstdio>
#include <memory>
#include <utility>

namespace sh {

void ExportArgs::add_options(CLI::App& c) {
  c.add_option("file", file, "The replay file")->required();
  c.add_option("--csv", csv, "The CSV file to write (one row a tick)")->check(output_file());
  c.add_option("--hdf5", hdf5,
               "The HDF5 file to write: one dataset a column, units and the header and summary as attributes")
      ->check(output_file());
}

int run(const ExportArgs& a) {
  if (a.csv.empty() && a.hdf5.empty()) throw InputError("export: give --csv FILE, --hdf5 FILE or both");
  if (!a.csv.empty() && !a.hdf5.empty() && folder_holds(a.csv, a.hdf5))
    throw InputError("--hdf5: '" + a.hdf5 + "' is also the --csv file: give each its own name");
  for (const auto& [option, out] : {std::pair{"--csv", a.csv}, std::pair{"--hdf5", a.hdf5}}) {
    if (out.empty()) continue;
    refuse_writing_over_inputs(option, out, {a.file});
    refuse_replacing_recording(option, out);
    // The temporaries an export killed outright (kill -9) left beside this file: those whose
    // process is gone (never a live export's).
    remove_stale_temps(out);
  }
  // The columns come from the recorded configuration: read the header first.
  ReplayHeader header;
  ReplaySource source = ReplaySource::open(a.file);
  read_replay_header(source, a.file, header);
  const std::size_t columns = export_column_count(header.config);
  std::unique_ptr<AtomicFile> csv;
  std::unique_ptr<Hdf5Export> hdf5;
  if (!a.csv.empty()) csv = std::make_unique<AtomicFile>(a.csv);
  if (!a.hdf5.empty()) hdf5 = std::make_unique<Hdf5Export>(a.hdf5, header);
  std::string buf = export_csv_header(columns) + "\n";
  ReplayOptions opt;
  const TickInput* last_in = nullptr;
  opt.on_tick = [&last_in](const TickInput& in, const TickOutput&) { last_in = &in; };
  opt.on_step = [&](const Session& s, const TickOutput& out) {
    const ExportRow row = export_row(s, *last_in, out);
    if (hdf5) hdf5->append(row);
    if (!csv) return;
    append_export_row(buf, row, columns);
    if (buf.size() > (1U << 20)) {
      csv->write(buf);
      buf.clear();
    }
  };
  const ReplayOutcome r = replay_session(std::move(source), a.file, opt);
  // Columns that are not what was recorded are not exported: a keyframe whose state hash the
  // re-simulation does not give, or a summary record the run does not give (what `replay` checks;
  // the same re-simulation, no extra cost). The temporaries go with the exception: nothing written.
  if (r.divergence) {
    const ReplayDivergence& d = *r.divergence;
    throw InputError(a.file, "corrupt at offset " + std::to_string(d.chunk_offset) + " (chunk " +
                                 std::to_string(d.chunk_index) + "): the state hash recorded at tick " +
                                 std::to_string(d.tick) + " is not the re-simulation's (recorded " +
                                 hex64(d.recorded_hash) + ", replayed " + hex64(d.replayed_hash) + "; " +
                                 std::to_string(r.mismatches) + " of " + std::to_string(r.hash_checks) +
                                 " keyframes differ): " + d.what + "; nothing exported");
  }
  if (!r.summary_difference.empty())
    throw InputError(a.file, "corrupt at offset " + std::to_string(r.tail.chunks_end) +
                                 ": the summary record differs from the re-simulation: " + r.summary_difference +
                                 "; nothing exported");
  // The HDF5 file first: its commit can fail (a full disk at the close), and then no output is in
  // place; the CSV's is a rename.
  if (hdf5) hdf5->commit(r.summary, r.run.ticks, r.complete);
  if (csv) {
    csv->write(buf);
    csv->commit();
  }
  const std::string to = a.csv + (!a.csv.empty() && !a.hdf5.empty() ? " and " : "") + a.hdf5;
  std::printf("export: %llu ticks, %zu columns -> %s\n", static_cast<unsigned long long>(r.run.ticks), columns,
              to.c_str());
  if (!r.complete) {
    std::fflush(stdout);
    std::fprintf(stderr, "steadyhand: error: %s; exported the %llu ticks before it\n", r.tail_message.c_str(),
                 static_cast<unsigned long long>(r.run.ticks));
    return 2;
  }
  return 0;
}

}  // namespace sh
