// One group of a weights file (HDF5) that holds a model part, /decoder or
// /encoder (one file may hold both: a whole VAE): float32 datasets under the
// canonical tensor names and the hyperparameters as attributes. What reading
// and writing one costs is the same for every part: attributes checked
// against the part's list, every tensor's shape read and checked before any
// value (a declared shape costs no memory), then the values, bounded by what
// the file stores (h5_arrays.h). Errors are InputErrors "PATH: PART attribute
// NAME ..." and those of the engine's checks.
#pragma once

#include <hdf5.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "engine/decode/decoder_weights.h"
#include "engine/model/weight_checks.h"
#include "host/hdf5/h5.h"
#include "host/hdf5/hdf5_input.h"

namespace kpe {

// The attributes read_transformer_attributes reads and
// write_transformer_attributes writes.
inline constexpr const char* kTransformerAttributes[] = {"d_model",    "nhead",      "num_layers",    "dim_feedforward",
                                                          "activation", "norm_first", "layer_norm_eps"};

class WeightsGroupReader {
 public:
  // Opens `path` and its group /PART ("decoder" | "encoder"), refusing an
  // attribute that is neither a transformer's (kTransformerAttributes) nor
  // in `attributes`.
  WeightsGroupReader(const std::string& path, const char* part, std::initializer_list<const char*> attributes);

  // Required attributes: an integer, 0 | 1, a number, a string.
  int integer(const char* name) const;
  bool flag(const char* name) const;
  double number(const char* name) const;
  std::string text(const char* name) const;
  std::optional<std::string> optional_text(const char* name) const;
  // What every transformer has (d_model, nhead, num_layers,
  // dim_feedforward, activation, norm_first, layer_norm_eps) into a
  // DecoderConfig or EncoderConfig.
  template <class Config>
  void read_transformer_attributes(Config& c) const {
    c.d_model = integer("d_model");
    c.nhead = integer("nhead");
    c.num_layers = integer("num_layers");
    c.dim_feedforward = integer("dim_feedforward");
    c.activation = model::activation_from_name(text("activation"), part_.c_str(), path_);
    c.norm_first = flag("norm_first");
    c.layer_norm_eps = static_cast<float>(number("layer_norm_eps"));
  }

  // Every tensor of the group into `tensors`: their shapes first, then
  // `check_shapes` (the engine's check_tensor_shapes of the weights that own
  // `tensors`), then their values.
  void read_tensors(std::map<std::string, decode::Tensor>& tensors, const std::function<void()>& check_shapes) const;

 private:
  void require(const char* name) const;
  Hdf5Lock lock_;
  std::string path_, part_;
  // Mutable: the strings the probe read are taken out as they are read.
  mutable Hdf5Input input_;
  H5Handle group_;
};

// The weights (DecoderWeights, EncoderWeights) of group /PART of `path`:
// `read_config(group)` gives their config from the attributes, then the
// tensors are read and checked by the check_tensor_shapes and check_weights
// of the weights' own namespace.
template <class Weights, class ReadConfig>
Weights read_weights_group(const std::string& path, const char* part, std::initializer_list<const char*> attributes,
                           const ReadConfig& read_config) {
  const WeightsGroupReader group(path, part, attributes);
  Weights weights;
  weights.config = read_config(group);
  group.read_tensors(weights.tensors, [&] { check_tensor_shapes(weights, path); });
  check_weights(weights, path);
  return weights;
}

class WeightsGroupWriter {
 public:
  // Creates `path` (replacing it) with a group /PART, or, with `append`,
  // adds the group to an existing file (a VAE's /encoder beside its /decoder).
  WeightsGroupWriter(const std::string& path, const char* part, bool append = false);
  ~WeightsGroupWriter();

  void tensors(const std::map<std::string, decode::Tensor>& tensors);
  // The tensors, `architecture` and the transformer attributes of
  // DecoderWeights or EncoderWeights; the caller adds the part's own.
  template <class Weights>
  void write_transformer(const Weights& w, const char* architecture) {
    tensors(w.tensors);
    text("architecture", architecture);
    write_transformer_attributes(w.config);
  }
  void number(const char* name, double value);
  void text(const char* name, const std::string& value);
  template <class Config>
  void write_transformer_attributes(const Config& c) {
    for (const auto& [name, value] : {std::pair<const char*, int>{"d_model", c.d_model}, {"nhead", c.nhead},
                                      {"num_layers", c.num_layers}, {"dim_feedforward", c.dim_feedforward},
                                      {"norm_first", c.norm_first ? 1 : 0}})
      number(name, value);
    number("layer_norm_eps", c.layer_norm_eps);
    text("activation", decode::activation_name(c.activation));
  }

 private:
  Hdf5Lock lock_;
  std::string path_;
  H5Handle file_, group_;
};

}  // namespace kpe
