// kpe.read_corpus, kpe.write_corpus: motion corpus files (the layout of
// host/hdf5/corpus_file.h) to and from NumPy.
#include <cstring>
#include <filesystem>

#include "engine/base/error.h"
#include "host/hdf5/corpus_file.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

constexpr const char* kWrite = "kpe.write_corpus";

py::dict read_corpus_file(const std::filesystem::path& path) {
  CorpusData data;
  {
    py::gil_scoped_release release;
    data = read_corpus(path.string());
  }
  const int64_t frames = data.offsets.back();
  py::array_t<float> joints({frames, int64_t{data.num_joints}, int64_t{3}});
  std::memcpy(joints.mutable_data(), data.joints.data(), data.joints.size() * sizeof(float));
  py::dict d;
  d["joints"] = joints;
  d["offsets"] = py::array_t<int64_t>(static_cast<py::ssize_t>(data.offsets.size()), data.offsets.data());
  d["names"] = data.names;
  d["texts"] = data.texts.empty() ? py::object(py::none()) : py::cast(data.texts);
  d["fps"] = data.fps;
  d["sequence_fps"] = data.sequence_fps.empty()
                          ? py::object(py::none())
                          : py::object(py::array_t<double>(static_cast<py::ssize_t>(data.sequence_fps.size()),
                                                           data.sequence_fps.data()));
  // Each sequence's rate, what kpe.extract takes as fps: /fps, else the root fps.
  std::vector<double> rates = data.sequence_fps;
  if (rates.empty()) rates.assign(data.names.size(), data.fps);
  d["rates"] = py::array_t<double>(static_cast<py::ssize_t>(rates.size()), rates.data());
  d["skeleton"] = data.skeleton;
  d["up_axis"] = data.up_axis;
  d["units"] = data.units;
  return d;
}

void write_corpus_file(const std::filesystem::path& path, const py::object& joints_object, const py::object& offsets_object,
           const py::object& names, const std::string& skeleton, double fps, const std::string& up_axis,
           const std::string& units, const py::object& texts, const py::object& sequence_fps, bool force) {
  const auto joints = as_array<float>(joints_object, kWrite, "joints");
  if (joints.ndim() != 3 || joints.shape(2) != 3) throw InputError(std::string(kWrite) + ": joints must have shape [frames, joints, 3]");
  CorpusData data;
  data.skeleton = skeleton;
  data.fps = fps;
  data.up_axis = up_axis;
  data.units = units;
  data.num_joints = static_cast<int>(joints.shape(1));
  data.joints.assign(joints.data(), joints.data() + joints.size());
  if (offsets_object.is_none()) {
    data.offsets = {0, static_cast<int64_t>(joints.shape(0))};
  } else {
    const auto offsets = as_index_array(offsets_object, kWrite, "offsets");
    data.offsets.assign(offsets.data(), offsets.data() + offsets.size());
  }
  if (names.is_none()) {
    for (size_t n = 0; n + 1 < data.offsets.size(); ++n) data.names.push_back(std::to_string(n));
  } else {
    for (const py::handle& name : names) data.names.push_back(py::str(name));
  }
  if (!texts.is_none())
    for (const py::handle& text : texts) data.texts.push_back(py::str(text));
  if (!sequence_fps.is_none()) {
    const auto rates = as_array<double>(sequence_fps, kWrite, "sequence_fps");
    data.sequence_fps.assign(rates.data(), rates.data() + rates.size());
  }
  py::gil_scoped_release release;
  write_corpus(path.string(), data, force);
}

}  // namespace

void bind_corpus(py::module_& m) {
  using namespace py::literals;
  m.def("read_corpus", &read_corpus_file, "path"_a,
        R"doc(A motion corpus file as stored: {"joints": float32 [F, J, 3],
"offsets": int64 [N + 1], "names", "texts" (None without /texts), "fps",
"sequence_fps" (None without /fps), "rates" (float64 [N], each sequence's
rate: /fps, else the root fps; kpe.extract's fps), "skeleton", "up_axis",
"units"}.)doc");
  m.def("write_corpus", &write_corpus_file, "path"_a, "joints"_a, "offsets"_a = py::none(), "names"_a = py::none(), py::kw_only(),
        "skeleton"_a = "kp17", "fps"_a = 30.0, "up_axis"_a = "z", "units"_a = "m", "texts"_a = py::none(),
        "sequence_fps"_a = py::none(), "force"_a = false,
        R"doc(Write a motion corpus file atomically: joints [F, J, 3] (one sequence
without offsets), names (default "0", "1", ...), optional texts and
per-sequence rates. The structure is checked as `kpe extract` would check
it; an existing file is kept unless force=True (kpe.OutputError).)doc");
}

}  // namespace kpe::python
