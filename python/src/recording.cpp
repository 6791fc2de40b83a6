// steadyhand.Recording: a replay file's header, inputs and re-simulation.
#include "bindings.hpp"
#include "columns.hpp"

#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"

namespace sh::python {

namespace {

namespace py = pybind11;

py::dict parse_json(const std::string& text) {
  return py::module_::import("json").attr("loads")(text).cast<py::dict>();
}

// The ticks [start, until) of a file of `ticks` ticks, clamped to it as a slice is (ValueError for
// a negative tick).
std::pair<std::uint64_t, std::uint64_t> tick_range(std::int64_t start, std::optional<std::int64_t> until,
                                                   std::uint64_t ticks) {
  if (start < 0) throw py::value_error("start: expected a tick >= 0, got " + std::to_string(start));
  if (until && *until < 0) throw py::value_error("until: expected a tick count >= 0, got " + std::to_string(*until));
  const std::uint64_t b = until ? std::min(static_cast<std::uint64_t>(*until), ticks) : ticks;
  return {std::min(static_cast<std::uint64_t>(start), b), b};
}

// The recorded inputs of n ticks as numpy arrays, allocated at once (with the GIL) and filled in
// place (without it): tick, the pose (x y z qw qx qy qz), buttons, the command. Memory: the
// arrays' own, 70 bytes a tick.
class InputArrays {
 public:
  explicit InputArrays(std::uint64_t n)
      : n_(static_cast<py::ssize_t>(n)),
        tick_(n_),
        pose_({n_, py::ssize_t{7}}),
        buttons_(n_),
        command_(n_),
        method_(n_),
        t_(tick_.mutable_data()),
        p_(pose_.mutable_data()),
        b_(buttons_.mutable_data()),
        c_(command_.mutable_data()),
        m_(method_.mutable_data()) {}

  /// Row `k`: tick `tick`'s input (no Python objects touched: the GIL may be released).
  void set(std::uint64_t k, std::uint64_t tick, const TickInput& in) noexcept {
    t_[k] = static_cast<std::int64_t>(tick);
    const double v[7] = {in.pose.p.x(), in.pose.p.y(), in.pose.p.z(), in.pose.q.w(),
                         in.pose.q.x(), in.pose.q.y(), in.pose.q.z()};
    std::copy(v, v + 7, p_ + 7 * k);
    b_[k] = in.buttons;
    c_[k] = static_cast<std::uint8_t>(in.command.kind);
    m_[k] = static_cast<std::uint8_t>(in.command.method);
  }

  py::dict to_dict() const {
    py::dict d;
    d["tick"] = tick_;
    d["pose"] = pose_;
    // One view of the pose's column each (no copy).
    const char* names[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
    for (int i = 0; i < 7; ++i) d[names[i]] = pose_[py::make_tuple(py::slice(py::none(), py::none(), py::none()), i)];
    d["buttons"] = buttons_;
    d["command"] = command_;
    d["command_method"] = method_;
    return d;
  }

 private:
  py::ssize_t n_;
  py::array_t<std::int64_t> tick_;
  py::array_t<double> pose_;
  py::array_t<std::uint32_t> buttons_;
  py::array_t<std::uint8_t> command_, method_;
  std::int64_t* t_;
  double* p_;
  std::uint32_t* b_;
  std::uint8_t *c_, *m_;
};

// What a file that changed under an open Recording raises.
RecordingError changed(const std::string& name, const std::string& how) {
  return RecordingError(name + ": the file changed since it was opened (" + how + "); open it again", 0);
}

}  // namespace

Recording::Recording(const std::string& path, bool allow_partial) : name_(path) {
  ReplayHeader h;
  std::optional<RunSummary> summary;
  {
    // Every chunk checked, none kept: the memory of one chunk whatever the file's length.
    py::gil_scoped_release release;
    try {
      ReplayReader r(ReplaySource::open(name_), name_);
      file_size_ = r.size();
      DecodedChunk d;
      for (std::uint32_t k = 1; r.next(d); ++k)
        if ((k & 63U) == 0) check_signals();
      if (!r.complete() && !allow_partial)
        throw RecordingError(r.tail_message(), r.tail().problem.empty() ? r.tail().valid_end : r.tail().problem_offset);
      h = r.header(), summary = r.summary();
      complete_ = r.complete(), tail_message_ = r.tail_message();
      valid_end_ = r.tail().valid_end, ticks_ = r.tail().ticks;
    } catch (const InputError& e) {
      throw RecordingError(e.what(), e.offset().value_or(0));
    }
  }
  header_json_ = replay_header_json(h);
  header_ = parse_json(header_json_);
  header_["format_version"] = h.format_version;
  if (summary) summary_ = parse_json(run_summary_json(*summary));
  hand_ = h.config.input == InputKind::HandTarget;
  dt_ = h.config.params.dt;
}

ReplaySource Recording::reopen() const {
  ReplaySource source = ReplaySource::open(name_);
  if (source.size() != file_size_)
    throw changed(name_, std::to_string(file_size_) + " bytes, now " + std::to_string(source.size()));
  return source;
}

py::dict Recording::read_inputs(std::int64_t start, std::optional<std::int64_t> until) const {
  const auto [a, b] = tick_range(start, until, ticks_);
  InputArrays out(b - a);
  {
    py::gil_scoped_release release;
    ReplayReader r(reopen(), name_);
    if (replay_header_json(r.header()) != header_json_) throw changed(name_, "another configuration");
    DecodedChunk d;
    ReplayChunkInfo c;
    // Chunk by chunk up to tick b; the ticks before a are read and dropped.
    std::uint64_t next = a;
    for (std::uint32_t k = 1; next < b && r.next(d, &c); ++k) {
      if ((k & 63U) == 0) check_signals();
      const std::uint64_t end = std::min<std::uint64_t>(b, c.first_tick + c.tick_count);
      for (; next < end; ++next) out.set(next - a, next, d.inputs[next - c.first_tick]);
    }
    if (next < b) throw changed(name_, "its valid data ends at tick " + std::to_string(next));
  }
  return out.to_dict();
}

py::dict Recording::inputs() {
  if (inputs_.is_none()) inputs_ = read_inputs(0, std::nullopt);
  return inputs_.cast<py::dict>();
}

py::dict Recording::replay(const std::optional<std::string>& method, std::optional<std::int64_t> until,
                           std::int64_t start) const {
  const auto [a, b] = tick_range(start, until, ticks_);
  ReplayOptions opt;
  if (method) opt.method = method_option(*method);
  opt.until = b;
  TickColumns cols(hand_, b - a);
  const TickInput* last_in = nullptr;
  opt.on_tick = [&last_in](const TickInput& in, const TickOutput&) { last_in = &in; };
  opt.on_step = [&, a = a](const Session& s, const TickOutput& out) {
    if (out.tick >= a) cols.append(s, *last_in, out);
  };
  opt.progress = [](std::uint64_t, std::uint64_t) { check_signals(); };
  ReplayOutcome r;
  {
    py::gil_scoped_release release;
    r = replay_session(reopen(), name_, opt);
  }
  // A file cut short while it was read (its size was checked only when it was opened): the
  // ticks asked for are not all there, and a short result must not pass for the whole.
  if (r.recorded_ticks < b) throw changed(name_, "its valid data now ends at tick " + std::to_string(r.recorded_ticks));
  py::dict d = cols.take_dict();
  d["ticks"] = r.run.ticks;
  d["final_state_hash"] = r.run.state_hash;
  d["hash_checks"] = r.hash_checks;
  d["mismatches"] = r.mismatches;
  d["diverged"] = r.divergence.has_value();
  d["divergence"] = r.divergence ? py::object(py::str(r.divergence->what)) : py::none();
  d["counterfactual"] = r.counterfactual;
  d["final_phase"] = phase_name(r.run.phase);
  d["metrics"] = metrics_dict(r.run.metrics);
  return d;
}

}  // namespace sh::python

namespace sh::python {

namespace {

// A missing or unreadable file raises OSError; a FIFO is refused (RecordingError) instead of waited
// on. The reader then streams the file.
std::unique_ptr<Recording> open_recording(const pybind11::object& path, bool allow_partial) {
  const std::string name = readable_path(path);
  return std::make_unique<Recording>(name, allow_partial);
}

}  // namespace

void bind_recording(pybind11::module_& m) {
  using namespace pybind11::literals;
  pybind11::class_<Recording>(m, "Recording",
                              "A steadyhand replay file (.shreplay): header, inputs, re-simulation. Read one chunk at "
                              "a time: opening one of any length takes a few MB; the arrays take their own size.")
      .def(pybind11::init(&open_recording), "path"_a, "allow_partial"_a = false,
           "Reads the recording at `path`, checking every chunk but keeping none (the GIL released; Ctrl-C "
           "raises KeyboardInterrupt): memory for the header and summary only, whatever the file's length. A "
           "damaged or cut-off file raises RecordingError (a ValueError) with the message `steadyhand replay` "
           "prints and the offset; with allow_partial=True the valid prefix is read instead (see complete, "
           "tail_message). OSError when the file cannot be read. inputs, read_inputs() and replay() read the "
           "file again: RecordingError if it has changed since.")
      .def_property_readonly("path", &Recording::name, "The file's path.")
      .def_property_readonly("header", &Recording::header,
                             "The configuration JSON as parsed (format, program_version, run (version 2), device, "
                             "session with pathway, params, collision, rules, handle, ...) plus format_version. "
                             "Lengths in mm, angles in rad, times in s.")
      .def_property_readonly("summary", &Recording::summary,
                             "The run summary the file was closed with (a dict; format version 2), or None.")
      .def_property_readonly(
          "inputs", &Recording::inputs,
          "The recorded inputs of every tick as arrays, tick (int64), pose ((N, 7) float64 x, y, z in mm, qw, "
          "qx, qy, qz; also one view of it each as x, y, z, qw, qx, qy, qz), buttons (uint32), command and "
          "command_method (uint8 codes): 70 bytes a tick, read on first use and kept (read_inputs() reads "
          "part of a long file).")
      .def("read_inputs", &Recording::read_inputs, "start"_a = 0, "until"_a = pybind11::none(),
           "The recorded inputs of ticks [start, until) (until None: to the end; both clamped to the ticks the "
           "file holds, as a slice is) as the arrays of `inputs`, read from the file chunk by chunk (the GIL "
           "released): memory for these arrays only. ValueError for a negative tick.")
      .def_property_readonly("complete", &Recording::complete, "The file ends with a footer that matches its chunks.")
      .def_property_readonly("tail_message", &Recording::tail_message,
                             "'' for a complete file, else the reader's one line (with the offset).")
      .def_property_readonly("valid_end", &Recording::valid_end, "Byte offset where the valid data ends.")
      .def_property_readonly("ticks", &Recording::ticks, "Ticks the (valid part of the) file holds, 1 ms each.")
      .def("replay", &Recording::replay, "method"_a = pybind11::none(), "until"_a = pybind11::none(), "start"_a = 0,
           "Re-simulates the recording (the GIL released; Ctrl-C raises KeyboardInterrupt), through another "
           "method when `method` is given (a counterfactual: hashes not checked), stopping after `until` ticks. "
           "The session steps from tick 0, but the arrays hold only ticks [start, until) (ticks - start rows), "
           "so that part of a long run takes memory for that part only. ValueError for a negative tick. "
           "Returns per-tick arrays keyed by the columns of `steadyhand export --csv` (tick; t_s in s; tool "
           "x y z in mm, qw qx qy qz; target tx ty tz in mm, tqw tqx tqy tqz; fx fy fz in N; mx my mz in N*mm; "
           "separation_mm; contact (bool); power_mW), then ztx zty ztz (mm), zrx zry zrz (rad), work_mJ, "
           "stored_mJ, dissipated_mJ, progress ([0, 1]), phase (uint8 code, see PHASES), state_hash (uint64), "
           "hx..hqz (the hand target, hand-target sessions only); and the scalars ticks, final_state_hash, "
           "hash_checks, mismatches, diverged, divergence, counterfactual, final_phase and metrics (a dict).");
}

}  // namespace sh::python
