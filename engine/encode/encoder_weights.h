// An encoder's tensors by their canonical PyTorch state_dict names (TEMOS's),
// checked against its config: the same names and shapes whatever reads them.
//   temos, tmr, actor: skel_embedding.weight [d, input_dim], .bias [d];
//          mu_token [d] (actor: [num_classes, d]); logvar_token likewise
//          (absent for a TMR that is not a VAE);
//          seqTransEncoder.layers.{i}.self_attn.in_proj_weight [3d, d],
//          .in_proj_bias, .out_proj.weight/bias, linear1/linear2.weight/bias,
//          norm1/norm2.weight/bias (torch.nn.TransformerEncoderLayer's names).
//   mld:   MldVae's names without the Lightning module's "vae." prefix:
//          skel_embedding.weight/bias, global_motion_token [2, d],
//          query_pos_encoder.pe [max_length, 1, d],
//          encoder.input_blocks.{i}.*, encoder.middle_block.*,
//          encoder.output_blocks.{i}.* (each with the layer names above),
//          encoder.linear_blocks.{i}.weight [d, 2d] / .bias [d],
//          encoder.norm.weight/bias.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "engine/decode/decoder_weights.h"
#include "engine/encode/encoder_config.h"

namespace kpe::encode {

using decode::Tensor;

struct EncoderWeights {
  EncoderConfig config;
  std::map<std::string, Tensor> tensors;

  // The values of a tensor check_weights has seen; a missing name is a kpe::Error.
  const float* data(const std::string& name) const;
};

// The state_dict prefix of the encoder layer that runs i-th: temos, tmr and
// actor's seqTransEncoder.layers.i.; mld's input blocks, middle block,
// output blocks.
std::string layer_prefix(const EncoderConfig& config, int i);

// Canonical tensor names and shapes the config requires (for actor with
// config.num_classes rows; for mld with config.max_length table rows).
std::vector<std::pair<std::string, std::vector<int64_t>>> required_tensors(const EncoderConfig& config);

// Checks the config, that every required tensor is present with its shape,
// holds finite values, and that nothing else is there. Before the names are
// compared, actor's num_classes is read from the rows of mu_token, a tmr
// without logvar_token sets has_logvar false, and mld's max_length is read
// from the rows of query_pos_encoder.pe. Errors are InputErrors
// "CONTEXT: encoder tensor NAME ...".
void check_weights(EncoderWeights& weights, const std::string& context);
// check_weights without the values: the config, the names and the shapes, so
// that a reader checks what a file declares before reading what it holds.
void check_tensor_shapes(EncoderWeights& weights, const std::string& context);

}  // namespace kpe::encode
