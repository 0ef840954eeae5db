// kpe._kpe: the engine in-process for Python (the package kpe re-exports it).
#include <string>
#include <system_error>

#include "engine/base/error.h"
#include "host/python/bindings.h"

namespace kpe::python {

ThreadPool& shared_pool() {
  // Leaked on purpose: joining threads while the interpreter shuts down can
  // hang, and the process is ending anyway.
  static ThreadPool* pool = new ThreadPool(0);
  return *pool;
}

ThreadPool& pool_for(std::optional<int> threads, std::optional<ThreadPool>& own, const std::string& context) {
  if (threads && *threads < 0)
    throw Error(context + ": threads " + std::to_string(*threads) + " is not a number of threads (None or 0: all cores)");
  try {
    if (!threads || *threads == 0) return shared_pool();
    own.emplace(*threads);
    return *own;
  } catch (const std::system_error& e) {
    // The system refused a worker below ThreadPool::kMaxThreads: each
    // reserves a stack (ulimit -s, 8 MiB by default) of address space, so a
    // memory limit (ulimit -v) or the process limit (ulimit -u) stops it.
    throw DeviceError(context + ": threads: " + e.what());
  } catch (const Error& e) {  // more than kMaxThreads
    throw Error(context + ": threads: " + e.what(), e.category());
  }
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
  bind_find(m);
  py::module_ kpg = m.def_submodule("kpg", "KPG prompts and evaluation");
  bind_kpg(kpg);
  bind_decoder(m);
  bind_encoder(m);
  bind_corpus(m);
  bind_devices(m);
  bind_joint_space(m);
  bind_joint_space_model(m);
  bind_view(m);
}
