// The Python module msp: NumPy arrays in, NumPy arrays and dicts out (docs/python.md).
// msp's exceptions become msp.Error and its subclasses, with the library's messages:
// msp.InvalidInput (also a ValueError), msp.IOError (also an OSError), msp.SolverError.
#include <pybind11/pybind11.h>

#include "msp/core/errors.h"
#include "py_bindings.h"

namespace {

PyObject* new_exception(pybind11::module_& m, const char* name, PyObject* bases, const char* doc) {
  PyObject* type = PyErr_NewExceptionWithDoc((std::string("msp.") + name).c_str(), doc, bases, nullptr);
  if (!type) throw pybind11::error_already_set();
  m.add_object(name, pybind11::handle(type));
  return type;
}

}  // namespace

PYBIND11_MODULE(msp, m) {
  m.doc() = "msp: manifold splines on computed atlases (discrete Ricci flow, affine and projective atlases, spline fitting)";
  m.attr("__version__") = MSP_VERSION;
  static PyObject* error = new_exception(m, "Error", PyExc_RuntimeError, "Base class of every error msp raises on purpose.");
  static PyObject* invalid = new_exception(m, "InvalidInput", pybind11::make_tuple(pybind11::handle(error),
                                           pybind11::handle(PyExc_ValueError)).release().ptr(),
                                           "Readable input msp cannot use: mesh defects, bad options or arrays.");
  static PyObject* io = new_exception(m, "IOError", pybind11::make_tuple(pybind11::handle(error),
                                      pybind11::handle(PyExc_OSError)).release().ptr(),
                                      "A file cannot be read or written (missing, empty, truncated, garbage).");
  static PyObject* solver = new_exception(m, "SolverError", error, "A numerical method failed outright.");
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const msp::InvalidInput& e) {
      PyErr_SetString(invalid, e.what());
    } catch (const msp::IOError& e) {
      PyErr_SetString(io, e.what());
    } catch (const msp::SolverError& e) {
      PyErr_SetString(solver, e.what());
    } catch (const msp::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
  msp::py::bind_mesh(m);
  msp::py::bind_atlas(m);
  msp::py::bind_fit(m);
}
