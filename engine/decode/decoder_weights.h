// A decoder's tensors by their canonical PyTorch state_dict names, checked
// against its config: the same names and shapes whatever reads them (the
// HDF5 reader, a test that builds a model).
//   actor: seqTransDecoder.layers.{i}.self_attn.in_proj_weight, ...,
//          finallayer.weight/bias, optional actionBiases.
//   mld:   MldVae's names without the Lightning module's "vae." prefix:
//          decoder.input_blocks.{i}.*, decoder.middle_block.*,
//          decoder.output_blocks.{i}.* (each a TransformerDecoderLayer with
//          the names of torch's), decoder.linear_blocks.{i}.weight/bias,
//          decoder.norm.weight/bias, query_pos_decoder.pe [max_length, 1, d],
//          final_layer.weight/bias.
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

// One torch.nn.TransformerDecoderLayer (or MLD's TransformerDecoderLayer,
// the same computation without positional arguments), pointers into
// DecoderWeights.
struct ActorLayerWeights {
  const float *self_in_w, *self_in_b, *self_out_w, *self_out_b;    // self_attn: [3d, d], [3d], [d, d], [d]
  const float *cross_in_w, *cross_in_b, *cross_out_w, *cross_out_b;  // multihead_attn, same shapes
  const float *linear1_w, *linear1_b, *linear2_w, *linear2_b;      // [ff, d], [ff], [d, ff], [d]
  const float *norm1_w, *norm1_b, *norm2_w, *norm2_b, *norm3_w, *norm3_b;
};

// One of MLD's linear_blocks: nn.Linear(2d, d) over concat(x, skip).
struct SkipProjectionWeights {
  const float* weight;  // [d, 2d]: columns 0..d-1 multiply x, d..2d-1 the skip
  const float* bias;    // [d]
};

struct DecoderWeights {
  DecoderConfig config;
  std::map<std::string, Tensor> tensors;

  // The values of a tensor check() has seen; a missing name is a kpe::Error.
  const float* data(const std::string& name) const;
  // The decoder layers in the order they run: actor's layers 0..n-1; mld's
  // input blocks, middle block, output blocks.
  ActorLayerWeights layer(int i) const;
  const float* final_weight() const;
  const float* final_bias() const;
  // mld only: linear_blocks[j] (feeding output block j), the final
  // LayerNorm and the learned query table [max_length, d_model].
  SkipProjectionWeights skip_projection(int j) const;
  const float* final_norm_weight() const { return data("decoder.norm.weight"); }
  const float* final_norm_bias() const { return data("decoder.norm.bias"); }
  const float* query_positions() const { return data("query_pos_decoder.pe"); }
  // [num_classes, d_model], or null when not class-conditional.
  const float* action_biases() const;
};

// Canonical tensor names and shapes the config requires (actionBiases, which
// is optional, excluded; mld's query_pos_decoder.pe has config.max_length rows).
std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const DecoderConfig& config);

// Checks the config, that every required tensor is present with its shape,
// holds finite values, and that nothing else is there except actionBiases
// [C, d_model] for actor (which sets config.num_classes). For mld the rows of
// query_pos_decoder.pe set config.max_length first. Errors are InputErrors
// "CONTEXT: decoder tensor NAME ...".
void check_weights(DecoderWeights& weights, const std::string& context);
// check_weights without the values: the config, the names and the shapes, so
// that a reader checks what a file declares before reading what it holds.
void check_tensor_shapes(DecoderWeights& weights, const std::string& context);

}  // namespace kpe::decode
