// The Python module `kpe` (compiled part kpe._kpe): one bind_* function per
// area, each in its own file, all called from module.cpp.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <string>

#include "engine/base/thread_pool.h"

namespace kpe::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_extract(py::module_& m);
void bind_catalog(py::module_& m);
void bind_describe(py::module_& m);
void bind_kpg(py::module_& kpg);
void bind_decoder(py::module_& m);
void bind_corpus(py::module_& m);
void bind_devices(py::module_& m);

// The module's CPU workers (every hardware thread), started on first use
// and shared by all calls: a call from a loader's thread starts none of its
// own. parallel_for may be called from several threads at once.
ThreadPool& shared_pool();

// The pool a call with `threads` uses: the shared one for None (or 0), else
// one of its own, held in `own`.
ThreadPool& pool_for(std::optional<int> threads, std::optional<ThreadPool>& own);

// InputError "CONTEXT: NAME must be an array of DTYPE or convertible to one".
[[noreturn]] void throw_not_an_array(const std::string& context, const std::string& name, const py::dtype& dtype);

// A C-contiguous array of T viewing `object` when its dtype and layout
// allow, else a converted copy; InputError "CONTEXT: NAME must be ..." when
// it cannot be converted.
template <typename T>
py::array_t<T, py::array::c_style> as_array(const py::handle& object, const std::string& context,
                                            const std::string& name) {
  auto a = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!a) {
    PyErr_Clear();
    throw_not_an_array(context, name, py::dtype::of<T>());
  }
  return py::reinterpret_borrow<py::array_t<T, py::array::c_style>>(a);
}

}  // namespace kpe::python
