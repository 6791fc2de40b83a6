// The compiled part of the `steadyhand` Python package (steadyhand._steadyhand).
#include "bindings.hpp"

#include "steadyhand/base/errors.hpp"

#include <regex>
#include <string>

namespace sh::python {

namespace {

// A message the C++ words for the command line ("--method 'DFC7': unknown method …", "--pathway
// 9: …", "--theta: …") in the words of the Python argument it came from ("method='DFC7': …").
// Only the flags that are the same-named arguments of the module's functions are rewritten.
std::string worded_for_python(const std::string& what) {
  static const std::regex quoted("^--(method|pathway|tangent|params|theta) '([^']*)'");
  static const std::regex bare("^--(method|pathway|tangent|params|theta) ([^ ':]+):");
  static const std::regex plain("^--(method|pathway|tangent|params|theta):");
  if (what.rfind("--", 0) != 0) return what;
  std::string s = std::regex_replace(what, quoted, "$1='$2'", std::regex_constants::format_first_only);
  s = std::regex_replace(s, bare, "$1='$2':", std::regex_constants::format_first_only);
  return std::regex_replace(s, plain, "$1:", std::regex_constants::format_first_only);
}

void bind_errors(pybind11::module_& m) {
  static pybind11::exception<RecordingError> recording_error(m, "RecordingError", PyExc_ValueError);
  recording_error.doc() =
      "A damaged or cut-off recording: the message is the line `steadyhand` prints, `offset` the byte offset "
      "where the valid data ends (or of the problem in the header).";
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const RecordingError& e) {
      const auto type = pybind11::reinterpret_borrow<pybind11::object>(recording_error);
      pybind11::object err = type(e.what());
      err.attr("offset") = e.offset();
      PyErr_SetObject(recording_error.ptr(), err.ptr());
    } catch (const InputError& e) {
      // A bad argument, file or recording: the caller's input.
      PyErr_SetString(PyExc_ValueError, worded_for_python(e.what()).c_str());
    } catch (const ProgramError& e) {
      // A broken precondition of the program (SH_DEMAND): a bug in steadyhand, never the caller's input.
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal error: ") + e.what()).c_str());
    }
  });
}

}  // namespace

std::string readable_path(const pybind11::object& path) {
  const pybind11::module_ os = pybind11::module_::import("os");
  const std::string name = os.attr("fspath")(path).cast<std::string>();
  const pybind11::object fd =
      os.attr("open")(name, os.attr("O_RDONLY").cast<int>() | os.attr("O_NONBLOCK").cast<int>());
  os.attr("close")(fd);
  return name;
}

ParticipantPopulation population_of(const pybind11::object& path) {
  if (path.is_none()) return ParticipantPopulation{};
  return load_participant_population(readable_path(path));
}

}  // namespace sh::python

PYBIND11_MODULE(_steadyhand, m) {
  m.doc() = "steadyhand: read, re-simulate and step steadyhand sessions from Python (numpy arrays).";
  sh::python::bind_errors(m);
  sh::python::bind_recording(m);
  // Before the session, whose run_participant takes a Participant (so that its signature names it).
  sh::python::bind_participant(m);
  sh::python::bind_session(m);
  sh::python::bind_trace(m);
  sh::python::bind_study(m);
  sh::python::bind_sweep(m);
  sh::python::bind_stats(m);
  sh::python::bind_experiment(m);
}
