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
#include "host/python/array_input.h"

namespace kpe::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_extract(py::module_& m);
void bind_catalog(py::module_& m);
void bind_describe(py::module_& m);
void bind_find(py::module_& m);
void bind_kpg(py::module_& kpg);
void bind_decoder(py::module_& m);
void bind_encoder(py::module_& m);
void bind_corpus(py::module_& m);
void bind_devices(py::module_& m);
void bind_joint_space(py::module_& m);
void bind_joint_space_model(py::module_& m);
void bind_view(py::module_& m);

// The module's CPU workers (every hardware thread), started on first use
// and shared by all calls: a call from a loader's thread starts none of its
// own. parallel_for may be called from several threads at once.
ThreadPool& shared_pool();

// The pool a call with `threads` uses: the shared one for None (or 0), else
// one of its own, held in `own`. UsageError "CONTEXT: threads ..." for a
// negative count or one above ThreadPool::kMaxThreads; DeviceError
// "CONTEXT: threads: cannot start thread N of M ..." when the system
// refuses a worker (address space or process limits).
ThreadPool& pool_for(std::optional<int> threads, std::optional<ThreadPool>& own, const std::string& context);

}  // namespace kpe::python
