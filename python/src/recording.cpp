// steadyhand.Recording: a replay file's header, inputs and re-simulation.
#include "bindings.hpp"
#include "columns.hpp"

#include "steadyhand/engine/session_options.hpp"
#include "steadyhand/replays/driver.hpp"
#include "steadyhand/replays/reader.hpp"

namespace sh::python {

namespace {

pybind11::dict parse_json(const std::string& text) {
  return pybind11::module_::import("json").attr("loads")(text).cast<pybind11::dict>();
}

// The recorded inputs as arrays: tick, the pose (x y z qw qx qy qz), buttons, the command.
pybind11::dict inputs_dict(const ReplayContents& c) {
  const auto n = static_cast<pybind11::ssize_t>(c.inputs.size());
  pybind11::array_t<std::int64_t> tick(n);
  pybind11::array_t<double> pose({n, pybind11::ssize_t{7}});
  pybind11::array_t<std::uint32_t> buttons(n);
  pybind11::array_t<std::uint8_t> command(n), command_method(n);
  auto p = pose.mutable_unchecked<2>();
  for (pybind11::ssize_t k = 0; k < n; ++k) {
    const TickInput& in = c.inputs[static_cast<std::size_t>(k)];
    tick.mutable_at(k) = k;
    const double v[7] = {in.pose.p.x(), in.pose.p.y(), in.pose.p.z(), in.pose.q.w(),
                         in.pose.q.x(), in.pose.q.y(), in.pose.q.z()};
    for (int i = 0; i < 7; ++i) p(k, i) = v[i];
    buttons.mutable_at(k) = in.buttons;
    command.mutable_at(k) = static_cast<std::uint8_t>(in.command.kind);
    command_method.mutable_at(k) = static_cast<std::uint8_t>(in.command.method);
  }
  pybind11::dict d;
  d["tick"] = tick;
  d["pose"] = pose;
  const char* names[7] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  for (int i = 0; i < 7; ++i)
    d[names[i]] = pose[pybind11::make_tuple(pybind11::slice(pybind11::none(), pybind11::none(), pybind11::none()), i)];
  d["buttons"] = buttons;
  d["command"] = command;
  d["command_method"] = command_method;
  return d;
}

}  // namespace

Recording::Recording(const std::string& path, bool allow_partial) : name_(path) {
  ReplayContents c;
  try {
    c = read_replay(ReplaySource::open(name_), name_);
  } catch (const InputError& e) {
    throw RecordingError(e.what(), e.offset().value_or(0));
  }
  if (!c.complete && !allow_partial)
    throw RecordingError(c.tail_message, c.tail.problem.empty() ? c.tail.valid_end : c.tail.problem_offset);
  complete_ = c.complete;
  tail_message_ = c.tail_message;
  valid_end_ = c.tail.valid_end;
  ticks_ = c.inputs.size();
  header_ = parse_json(replay_header_json(c.header));
  header_["format_version"] = c.header.format_version;
  if (c.summary) summary_ = parse_json(run_summary_json(*c.summary));
  inputs_ = inputs_dict(c);
  hand_ = c.header.config.input == InputKind::HandTarget;
  dt_ = c.header.config.params.dt;
}

pybind11::dict Recording::replay(const std::optional<std::string>& method, std::optional<std::uint64_t> until) const {
  ReplayOptions opt;
  if (method) opt.method = method_option(*method);
  opt.until = until;
  TickColumns cols(dt_, hand_, until ? std::min<std::uint64_t>(*until, ticks_) : ticks_);
  const TickInput* last_in = nullptr;
  opt.on_tick = [&last_in](const TickInput& in, const TickOutput&) { last_in = &in; };
  opt.on_step = [&](const Session& s, const TickOutput& out) { cols.append(s, *last_in, out); };
  opt.progress = [](std::uint64_t, std::uint64_t) { check_signals(); };
  ReplayOutcome r;
  {
    pybind11::gil_scoped_release release;
    r = replay_session(ReplaySource::open(name_), name_, opt);
  }
  pybind11::dict d = cols.to_dict();
  d["ticks"] = r.run.ticks;
  d["final_state_hash"] = r.run.state_hash;
  d["hash_checks"] = r.hash_checks;
  d["mismatches"] = r.mismatches;
  d["diverged"] = r.divergence.has_value();
  d["divergence"] = r.divergence ? pybind11::object(pybind11::str(r.divergence->what)) : pybind11::none();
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
  pybind11::class_<Recording>(m, "Recording", "A steadyhand replay file (.shreplay): header, inputs, re-simulation.")
      .def(pybind11::init(&open_recording), "path"_a, "allow_partial"_a = false,
           "Reads the recording at `path`. A damaged or cut-off file raises RecordingError (a ValueError) "
           "with the message `steadyhand replay` prints and the offset; with allow_partial=True the valid "
           "prefix is read instead (see complete, tail_message). OSError when the file cannot be read.")
      .def_property_readonly("path", &Recording::name, "The file's path.")
      .def_property_readonly("header", &Recording::header,
                             "The configuration JSON as parsed (format, program_version, run (version 2), device, "
                             "session with pathway, params, collision, rules, handle, ...) plus format_version. "
                             "Lengths in mm, angles in rad, times in s.")
      .def_property_readonly("summary", &Recording::summary,
                             "The run summary the file was closed with (a dict; format version 2), or None.")
      .def_property_readonly(
          "inputs", &Recording::inputs,
          "The recorded inputs as arrays, tick (int64), pose ((N, 7) float64 x, y, z in mm, qw, qx, qy, "
          "qz; also one array each as x, y, z, qw, qx, qy, qz), buttons (uint32), command and "
          "command_method (uint8 codes).")
      .def_property_readonly("complete", &Recording::complete, "The file ends with a footer that matches its chunks.")
      .def_property_readonly("tail_message", &Recording::tail_message,
                             "'' for a complete file, else the reader's one line (with the offset).")
      .def_property_readonly("valid_end", &Recording::valid_end, "Byte offset where the valid data ends.")
      .def_property_readonly("ticks", &Recording::ticks, "Ticks the (valid part of the) file holds, 1 ms each.")
      .def("replay", &Recording::replay, "method"_a = pybind11::none(), "until"_a = pybind11::none(),
           "Re-simulates the recording (the GIL released; Ctrl-C raises KeyboardInterrupt), through another "
           "method when `method` is given (a counterfactual: hashes not checked), stopping after `until` ticks. "
           "Returns per-tick arrays keyed by the columns of `steadyhand export --csv` (tick; t_s in s; tool "
           "x y z in mm, qw qx qy qz; target tx ty tz in mm, tqw tqx tqy tqz; fx fy fz in N; mx my mz in N*mm; "
           "separation_mm; contact (bool); power_mW), then ztx zty ztz (mm), zrx zry zrz (rad), work_mJ, "
           "stored_mJ, dissipated_mJ, progress ([0, 1]), phase (uint8 code, see PHASES), state_hash (uint64), "
           "hx..hqz (the hand target, hand-target sessions only); and the scalars ticks, final_state_hash, "
           "hash_checks, mismatches, diverged, divergence, counterfactual, final_phase and metrics (a dict).");
}

}  // namespace sh::python
