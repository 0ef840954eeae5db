// kpe.Decoder: a weights file loaded once, its weights kept on the device
// between decode calls.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "engine/base/error.h"
#include "engine/decode/latents.h"
#include "host/decode/decoder_factory.h"
#include "host/decode/decoder_file.h"
#include "host/python/bindings.h"

namespace kpe::python {
namespace {

constexpr const char* kContext = "kpe.Decoder.decode";
// The engine's extraction threshold, as `kpe decode` classifies KP outputs.
constexpr double kDefaultThreshold = 1e-4;
constexpr int64_t kBatch = 256;

class PyDecoder {
 public:
  PyDecoder(const std::filesystem::path& weights_path, const std::string& device, std::optional<int> threads)
      : path_(weights_path.string()), weights_(read_decoder_weights(path_)) {
    pool_ = &pool_for(threads, own_pool_, "kpe.Decoder");
    decoder_ = make_decoder(device, weights_, *pool_);
  }

  std::string device() const { return decoder_->device_name(); }
  std::string output() const { return decode::output_kind_name(weights_.config.output); }

  py::dict decode(const py::object& z_object, const py::object& lengths_object, const py::object& y_object,
                  std::optional<double> threshold) {
    const decode::DecoderConfig& config = weights_.config;
    const bool kp = config.output == decode::OutputKind::kp;
    if (threshold && (!(*threshold >= 0.0) || !std::isfinite(*threshold)))
      throw Error(std::string(kContext) + ": threshold " + std::to_string(*threshold) + " is not a non-negative number");
    if (threshold && !kp)
      throw Error(path_ + ": threshold applies to KP decoders; this decoder's output is " + output());
    decode::Latents latents;
    const auto z = as_array<float>(z_object, kContext, "z");
    const auto lengths = as_index_array(lengths_object, kContext, "lengths");
    if (z.ndim() != 2 || lengths.ndim() != 1)
      throw InputError(std::string(kContext) + ": z must be [count, d_model] and lengths [count]");
    latents.width = static_cast<int>(z.shape(1));
    latents.z.assign(z.data(), z.data() + z.size());
    latents.lengths.assign(lengths.data(), lengths.data() + lengths.size());
    for (int64_t n = 0; n < latents.count(); ++n) latents.names.push_back(std::to_string(n));
    if (!y_object.is_none()) {
      const auto y = as_index_array(y_object, kContext, "y");
      latents.labels.assign(y.data(), y.data() + y.size());
    }
    decode::check_latents(latents, config, kContext);

    py::array_t<int64_t> offsets(latents.count() + 1);
    int64_t* o = offsets.mutable_data();
    o[0] = 0;
    for (int64_t n = 0; n < latents.count(); ++n) o[n + 1] = o[n] + latents.lengths[n];
    py::array_t<float> out({o[latents.count()], int64_t{config.output_dim}});
    py::array_t<int8_t> classes;
    if (kp) classes = py::array_t<int8_t>({o[latents.count()], int64_t{config.output_dim}});
    float* out_data = out.mutable_data();
    int8_t* classes_data = kp ? classes.mutable_data() : nullptr;
    {
      py::gil_scoped_release release;
      std::lock_guard lock(busy_);
      // In batches of `kpe decode`'s default size, which bounds the
      // decoder's working memory.
      const int d = config.d_model;
      for (int64_t first = 0; first < latents.count(); first += kBatch) {
        const int64_t count = std::min(kBatch, latents.count() - first);
        const std::span<const int64_t> labels = latents.labels;
        decoder_->decode({std::span<const float>(latents.z).subspan(first * d, count * d),
                          std::span<const int64_t>(latents.lengths).subspan(first, count),
                          labels.empty() ? labels : labels.subspan(first, count)},
                         out_data + o[first] * config.output_dim);
      }
      if (kp)
        decode::classify_outputs({out_data, static_cast<size_t>(out.size())}, threshold.value_or(kDefaultThreshold),
                                 classes_data);
    }
    py::dict result;
    result["out"] = out;
    result["offsets"] = offsets;
    if (kp) result["kp"] = classes;
    return result;
  }

 private:
  std::string path_;
  decode::DecoderWeights weights_;  // before the decoder, which reads it
  std::optional<ThreadPool> own_pool_;
  ThreadPool* pool_ = nullptr;
  std::unique_ptr<decode::Decoder> decoder_;
  std::mutex busy_;  // one decode at a time per decoder
};

}  // namespace

void bind_decoder(py::module_& m) {
  using namespace py::literals;
  py::class_<PyDecoder>(m, "Decoder", R"doc(A transformer motion/KP decoder loaded from a weights file (as
tools/export_model.py writes it), kept loaded (and on the device) between
calls. device: "cpu", "vulkan", "vulkan:N" or "auto" (default); threads:
CPU threads (None: the module's pool of every core).)doc")
      .def(py::init<const std::filesystem::path&, const std::string&, std::optional<int>>(), "weights_path"_a,
           py::kw_only(), "device"_a = "auto", "threads"_a = py::none())
      .def_property_readonly("device", &PyDecoder::device, "The device decoding: cpu or the Vulkan device's name.")
      .def_property_readonly("output", &PyDecoder::output, "What the output rows are: kp, humanml3d or raw.")
      .def("decode", &PyDecoder::decode, "z"_a, "lengths"_a, "y"_a = py::none(), py::kw_only(), "threshold"_a = py::none(),
           R"doc(Decode latents z float32 [N, d_model] to lengths[n] frames each (y:
class labels [N] for a class-conditional decoder). Returns {"out": float32
[sum of lengths, output_dim], "offsets": int64 [N + 1]} and, for a KP
decoder, "kp": int8 classes (|v| < threshold: 0, else the sign; threshold
default 1e-4), as `kpe decode` writes /out, /offsets and /kp. The GIL is
released while decoding.)doc");
}

}  // namespace kpe::python
