// A decoder's tensors by their canonical PyTorch state_dict names
// (seqTransDecoder.layers.{i}.self_attn.in_proj_weight, ..., finallayer.bias,
// actionBiases), checked against its config: the same names and shapes
// whatever reads them (the HDF5 reader, a test that builds a model).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/decode/decoder_config.h"

namespace kpe::decode {

struct Tensor {
  std::vector<int64_t> shape;
  std::vector<float> values;  // row-major
};

// One torch.nn.TransformerDecoderLayer, pointers into DecoderWeights.
struct ActorLayerWeights {
  const float *self_in_w, *self_in_b, *self_out_w, *self_out_b;    // self_attn: [3d, d], [3d], [d, d], [d]
  const float *cross_in_w, *cross_in_b, *cross_out_w, *cross_out_b;  // multihead_attn, same shapes
  const float *linear1_w, *linear1_b, *linear2_w, *linear2_b;      // [ff, d], [ff], [d, ff], [d]
  const float *norm1_w, *norm1_b, *norm2_w, *norm2_b, *norm3_w, *norm3_b;
};

struct DecoderWeights {
  DecoderConfig config;
  std::map<std::string, Tensor> tensors;

  // The values of a tensor check() has seen; a missing name is a kpe::Error.
  const float* data(const std::string& name) const;
  ActorLayerWeights layer(int i) const;
  const float* final_weight() const { return data("finallayer.weight"); }
  const float* final_bias() const { return data("finallayer.bias"); }
  // [num_classes, d_model], or null when not class-conditional.
  const float* action_biases() const;
};

// Canonical tensor names and shapes the config requires (actionBiases, which
// is optional, excluded).
std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const DecoderConfig& config);

// Checks the config, that every required tensor is present with its shape,
// holds finite values, and that nothing else is there except actionBiases
// [C, d_model] (which sets config.num_classes). Errors are InputErrors
// "CONTEXT: decoder tensor NAME ...".
void check_weights(DecoderWeights& weights, const std::string& context);

}  // namespace kpe::decode
