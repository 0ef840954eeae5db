// kpe.find: where a query holds in a KP file or a motion corpus, as
// `kpe find --json` lists it (the package parses the JSON into dicts).
#include "engine/base/error.h"
#include "host/find/find_run.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

std::string find(const std::string& path, const std::string& query, const std::string& criterion,
                 const std::vector<std::string>& min_amplitude, int min_run, int64_t limit, const std::string& device,
                 const std::string& profile, const py::object& threshold, bool index) {
  FindRequest r;
  r.input.input = path;
  r.input.device = device;
  r.input.profile = profile_from_id(profile);
  if (!threshold.is_none()) r.input.threshold = threshold.cast<double>();
  r.query = query;
  r.settings.criterion = criterion_from_id(criterion);
  r.settings.min_run = min_run;
  for (const std::string& text : min_amplitude) parse_min_amplitude(text, r.settings);
  // -1: None, every match.
  if (limit != -1 && limit < 1) throw Error("kpe.find: limit " + std::to_string(limit) + " must be at least 1 (or None)");
  if (limit != -1) r.limit = limit;
  r.use_index = index;
  py::gil_scoped_release release;
  return find_json(run_find(r));
}

}  // namespace

void bind_find(py::module_& m) {
  using namespace py::literals;
  m.def("_find", &find, "path"_a, "query"_a, "criterion"_a, "min_amplitude"_a, "min_run"_a, "limit"_a, "device"_a,
        "profile"_a, "threshold"_a, "index"_a);
}

}  // namespace kpe::python
