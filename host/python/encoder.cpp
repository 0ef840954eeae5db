// kpe.Encoder: a weights file's /encoder loaded once, its weights kept on
// the device between encode calls.
#include <algorithm>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "engine/base/error.h"
#include "engine/encode/encoder.h"
#include "host/encode/encoder_factory.h"
#include "host/encode/encoder_file.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

constexpr const char* kContext = "kpe.Encoder.encode";
// `kpe encode`'s default batch, which bounds the encoder's working memory.
constexpr int64_t kBatch = 256;

class PyEncoder {
 public:
  PyEncoder(const std::filesystem::path& weights_path, const std::string& device, std::optional<int> threads)
      : path_(weights_path.string()), weights_(read_encoder_weights(path_)) {
    pool_ = &pool_for(threads, own_pool_, "kpe.Encoder");
    encoder_ = make_encoder(device, weights_, *pool_);
  }

  std::string device() const { return encoder_->device_name(); }
  std::string architecture() const { return encode::architecture_name(weights_.config.architecture); }

  py::dict encode(const py::object& x_object, const py::object& offsets_object, const py::object& labels_object) {
    const encode::EncoderConfig& config = weights_.config;
    const auto x = as_array<float>(x_object, kContext, "x");
    const auto offsets = as_index_array(offsets_object, kContext, "offsets");
    if (x.ndim() != 2 || offsets.ndim() != 1)
      throw InputError(std::string(kContext) + ": x must be [frames, input_dim] and offsets [count + 1]");
    if (x.shape(1) != config.input_dim)
      throw InputError(std::string(kContext) + ": x has " + std::to_string(x.shape(1)) +
                       " columns, but the encoder's input_dim is " + std::to_string(config.input_dim));
    std::optional<py::array_t<int64_t, py::array::c_style>> labels;
    if (!labels_object.is_none()) labels = as_index_array(labels_object, kContext, "labels");
    const std::span<const int64_t> o(offsets.data(), static_cast<size_t>(offsets.size()));
    const std::span<const int64_t> y =
        labels ? std::span<const int64_t>(labels->data(), static_cast<size_t>(labels->size())) : std::span<const int64_t>();
    encode::check_inputs({{x.data(), static_cast<size_t>(x.size())}, o, y}, config, kContext);

    const int64_t count = static_cast<int64_t>(o.size()) - 1, d = config.d_model;
    py::array_t<float> mu({count, d});
    py::array_t<float> logvar;
    if (config.has_logvar) logvar = py::array_t<float>({count, d});
    float* mu_data = mu.mutable_data();
    float* logvar_data = config.has_logvar ? logvar.mutable_data() : nullptr;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(busy_);
      std::vector<int64_t> batch_offsets;
      for (int64_t first = 0; first < count; first += kBatch) {
        const int64_t n = std::min(kBatch, count - first);
        encode::batch_offsets(o, first, n, batch_offsets);
        const float* rows = x.data() + o[first] * config.input_dim;
        encoder_->encode({{rows, static_cast<size_t>(batch_offsets.back() * config.input_dim)},
                          batch_offsets,
                          y.empty() ? y : y.subspan(first, n)},
                         mu_data + first * d, logvar_data ? logvar_data + first * d : nullptr);
      }
    }
    py::dict result;
    result["mu"] = mu;
    if (config.has_logvar) result["logvar"] = logvar;
    return result;
  }

 private:
  std::string path_;
  encode::EncoderWeights weights_;  // before the encoder, which reads it
  std::optional<ThreadPool> own_pool_;
  ThreadPool* pool_ = nullptr;
  std::unique_ptr<encode::Encoder> encoder_;
  std::mutex busy_;  // one encode at a time per encoder
};

}  // namespace

void bind_encoder(py::module_& m) {
  using namespace py::literals;
  py::class_<PyEncoder>(m, "Encoder", R"doc(A transformer motion/KP encoder loaded from a weights file's /encoder
group (as tools/export_model.py writes it), kept loaded (and on the device)
between calls. device: "cpu", "vulkan", "vulkan:N" or "auto" (default);
threads: CPU threads (None: the module's pool of every core).)doc")
      .def(py::init<const std::filesystem::path&, const std::string&, std::optional<int>>(), "weights_path"_a,
           py::kw_only(), "device"_a = "auto", "threads"_a = py::none())
      .def_property_readonly("device", &PyEncoder::device, "The device encoding: cpu or the Vulkan device's name.")
      .def_property_readonly("architecture", &PyEncoder::architecture, "temos, tmr, actor or mld.")
      .def("encode", &PyEncoder::encode, "x"_a, "offsets"_a, "labels"_a = py::none(),
           R"doc(Encode packed sequences: x float32 [frames, input_dim], sequence n its
rows offsets[n] .. offsets[n+1]-1 (offsets int64 [N + 1] from 0, 1 to the
positional table's frames each); labels: int64 [N] classes, needed by (and
only by) a class-conditional (actor) encoder. Returns {"mu": float32 [N,
d_model], "logvar": float32 [N, d_model]} ("mu" alone for an encoder
without logvar), as `kpe encode` writes /mu and /logvar. The GIL is
released while encoding.)doc");
}

}  // namespace kpe::python
