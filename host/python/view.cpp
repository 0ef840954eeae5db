// kpe.view: the page of `kpe view` for corpus files (the package writes
// arrays to a temporary corpus first), returned and optionally written.
#include <filesystem>
#include <optional>

#include "host/python/bindings.h"
#include "host/view/view_page.h"

namespace kpe::python {
namespace {

std::string view_file(const std::filesystem::path& path, const std::vector<std::string>& names,
                      const std::optional<std::filesystem::path>& compare,
                      const std::optional<std::filesystem::path>& output, bool force, int64_t max_sequences,
                      int64_t max_frames, int min_run, const std::string& profile, std::optional<int> threads) {
  ViewRequest r;
  r.input = path.string();
  r.names = names;
  if (compare) r.compare = compare->string();
  r.max_sequences = max_sequences;
  r.max_frames = max_frames;
  r.min_run = min_run;
  r.profile = profile_from_id(profile);
  r.threads = threads.value_or(0);
  py::gil_scoped_release release;
  return (output ? write_view_page(r, output->string(), force) : view_page(r)).html;
}

}  // namespace

void bind_view(py::module_& m) {
  using namespace py::literals;
  m.def("_view", &view_file, "path"_a, "names"_a, "compare"_a, "output"_a, "force"_a, "max_sequences"_a, "max_frames"_a,
        "min_run"_a, "profile"_a, "threads"_a,
        "The HTML page of `kpe view` for a corpus file, also written to output when given (kpe.view wraps it).");
}

}  // namespace kpe::python
