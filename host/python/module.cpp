// kpe._kpe: the engine in-process for Python (the package kpe re-exports it).
#include "engine/base/error.h"
#include "host/python/bindings.h"

namespace kpe::python {

ThreadPool& shared_pool() {
  // Leaked on purpose: joining threads while the interpreter shuts down can
  // hang, and the process is ending anyway.
  static ThreadPool* pool = new ThreadPool(0);
  return *pool;
}

ThreadPool& pool_for(std::optional<int> threads, std::optional<ThreadPool>& own) {
  if (!threads || *threads == 0) return shared_pool();
  if (*threads < 0) throw Error("threads " + std::to_string(*threads) + " is not a number of threads (None or 0: all cores)");
  own.emplace(*threads);
  return *own;
}

}  // namespace kpe::python

PYBIND11_MODULE(_kpe, m) {
  using namespace kpe::python;
  m.doc() = "Kinematic Phrases engine (compiled part of the package kpe)";
  m.attr("__version__") = KPE_VERSION;
  bind_errors(m);
  bind_extract(m);
  bind_catalog(m);
  bind_describe(m);
  py::module_ kpg = m.def_submodule("kpg", "KPG prompts and evaluation");
  bind_kpg(kpg);
  bind_decoder(m);
  bind_corpus(m);
  bind_devices(m);
}
