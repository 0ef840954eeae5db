// Engine errors as Python exceptions, one class per category of
// engine/base/error.h, all under kpe.Error and each also under the built-in
// exception a Python caller expects:
//   kpe.UsageError(kpe.Error, ValueError)    bad arguments
//   kpe.InputError(kpe.Error, ValueError)    bad input data or files
//   kpe.OutputError(kpe.Error, OSError)      an output cannot be written
//   kpe.DeviceError(kpe.Error, RuntimeError) the compute device failed
// The message is the engine's one line, unchanged.
#include <Python.h>

#include "engine/base/error.h"
#include "engine/base/shown_text.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

PyObject* new_class(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("kpe.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  const py::handle value_error(PyExc_ValueError), os_error(PyExc_OSError), runtime_error(PyExc_RuntimeError);
  PyObject* error = new_class(m, "Error", "An error of the kpe engine: its one-line message names the item and the problem.",
                              py::make_tuple(py::handle(PyExc_Exception)));
  const py::handle base(error);
  static PyObject* usage = new_class(m, "UsageError", "Bad arguments (engine usage error).", py::make_tuple(base, value_error));
  static PyObject* input = new_class(m, "InputError", "Bad input: an array or file the engine cannot use.",
                                     py::make_tuple(base, value_error));
  static PyObject* output = new_class(m, "OutputError", "An output cannot be written.", py::make_tuple(base, os_error));
  static PyObject* device = new_class(m, "DeviceError", "The compute device failed.", py::make_tuple(base, runtime_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyObject* type = usage;
      switch (e.category()) {
        case ErrorCategory::usage: type = usage; break;
        case ErrorCategory::input: type = input; break;
        case ErrorCategory::output: type = output; break;
        case ErrorCategory::device: type = device; break;
      }
      // As the CLI prints it: Python decodes the message as UTF-8, which a
      // path or a file's content in it need not be.
      PyErr_SetString(type, one_line(e.what()).c_str());
    }
  });
}

}  // namespace kpe::python
