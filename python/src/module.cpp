// The compiled part of the `steadyhand` Python package (steadyhand._steadyhand).
#include "bindings.hpp"

#include "steadyhand/base/errors.hpp"

namespace sh::python {

namespace {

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
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace

}  // namespace sh::python

PYBIND11_MODULE(_steadyhand, m) {
  m.doc() = "steadyhand: read, re-simulate and step steadyhand sessions from Python (numpy arrays).";
  sh::python::bind_errors(m);
  sh::python::bind_recording(m);
  sh::python::bind_session(m);
  sh::python::bind_trace(m);
}
