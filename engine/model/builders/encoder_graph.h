// The graph of an encoder (encode::EncoderConfig's temos, tmr, actor and
// mld; encoder_config.h describes each): the frames embedded by
// skel_embedding, the distribution tokens put before them (temos and tmr:
// mu_token, logvar_token; actor: their rows of each sequence's label; mld:
// global_motion_token's two rows), the positional table over the whole
// sequence (sinusoidal; mld's learned query_pos_encoder.pe), the layers
// (num_layers encoder layers; mld: the skip stack and its norm), then the
// outputs at the tokens. Input: the frames [frames, input_dim]; outputs: mu
// [sequences, d_model], then logvar when the config has one.
#pragma once

#include "engine/encode/encoder_config.h"
#include "engine/model/graph.h"

namespace kpe::model {

Graph build_encoder_graph(const encode::EncoderConfig& config);

}  // namespace kpe::model
