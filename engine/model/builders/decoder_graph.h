// The graph of a decoder (decode::DecoderConfig's actor and mld): the
// queries are zeros plus the positional table (sinusoidal for actor, MLD's
// learned query_pos_decoder.pe), the memory is each sequence's
// memory_tokens latents (+ actionBiases[y] when the decoder has them), then
// the layers (actor: num_layers decoder layers; mld: the skip stack, its
// norm), then the final linear. Input: the memory; output: the frames'
// rows [frames, output_dim].
#pragma once

#include <cstdint>

#include "engine/decode/decoder_config.h"
#include "engine/model/graph.h"

namespace kpe::model {

// memory_tokens 1 is today's decoders (z alone): the graph computes what
// they computed before the graph, op for op. 2 or more attend over the
// tokens with a real softmax (the joint space's [z_m, z_p]).
Graph build_decoder_graph(const decode::DecoderConfig& config, int64_t memory_tokens = 1);

}  // namespace kpe::model
