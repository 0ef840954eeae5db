// What a transformer motion/KP encoder is: its architecture and
// hyperparameters, as the attributes of a weights file's /encoder group
// carry them (tools/export_model.py writes them from PyTorch).
#pragma once

#include <cstdint>
#include <string>

#include "engine/decode/decode_ops.h"
#include "engine/decode/decoder_config.h"

namespace kpe::encode {

// temos: TEMOS's ActorAgnosticEncoder: skel_embedding Linear(input_dim -> d);
// the distribution tokens mu_token and logvar_token [d] before the frames;
// the sinusoidal positional encoding over the whole sequence (tokens at
// positions 0 and 1, frames from 2); num_layers x
// torch.nn.TransformerEncoderLayer (no final norm) with no padding between
// sequences; mu and logvar are the outputs at the two tokens.
// tmr: TMR's ACTORStyleEncoder, the same computation (the exporter maps
// projection -> skel_embedding and tokens [2, d] -> mu_token, logvar_token;
// a TMR that is not a VAE has tokens [1, d]: mu_token only, no logvar).
// actor: ACTOR's Encoder_TRANSFORMER, the same computation with
// class-conditional tokens: mu_token and logvar_token are [num_classes, d]
// (muQuery, sigmaQuery), the row of each sequence's label.
// mld: the encoder half of MLD's MldVae as its released configs build it
// (arch encoder_decoder, PE_TYPE mld, position_embedding learned):
// skel_embedding, global_motion_token [2, d] (latent_size 1) before the
// frames, the learned table query_pos_encoder.pe added over the whole
// sequence, a SkipTransformerEncoder of num_layers (odd)
// TransformerEncoderLayers (input blocks whose outputs are kept, a middle
// block, output blocks each fed linear_blocks[j](concat(x, skip))), the
// LayerNorm encoder.norm; mu and logvar are the outputs at the two tokens.
enum class Architecture { temos, tmr, actor, mld };

// What the input rows are: KP indicators (a KP file's int8 classes read as
// float), HumanML3D's 263 motion features, or numbers kept as they are.
using InputKind = decode::OutputKind;

struct EncoderConfig {
  Architecture architecture = Architecture::temos;
  int d_model = 0;
  int nhead = 0;
  int num_layers = 0;
  int dim_feedforward = 0;
  int input_dim = 0;
  decode::Activation activation = decode::Activation::gelu;
  bool norm_first = false;
  float layer_norm_eps = 1e-5f;
  InputKind input = InputKind::raw;
  // actor: rows of mu_token and logvar_token; 0 otherwise.
  int num_classes = 0;
  // false for a TMR that is not a VAE (no logvar_token): the encoder gives mu only.
  bool has_logvar = true;
  // Tokens (distribution tokens plus frames) the positional table covers:
  // TEMOS's, TMR's and ACTOR's max_len (5000); for mld the rows of
  // query_pos_encoder.pe, which check_weights reads.
  int64_t max_length = 5000;
};

// Distribution tokens before the frames: 2 (mu, logvar), 1 without logvar.
inline int distribution_tokens(const EncoderConfig& c) { return c.has_logvar ? 2 : 1; }
// The longest input a config encodes: max_length less its distribution tokens.
inline int64_t max_frames(const EncoderConfig& c) { return c.max_length - distribution_tokens(c); }

// Throws InputError "CONTEXT: encoder attribute NAME ..." unless every
// hyperparameter is positive, nhead divides d_model, layer_norm_eps is a
// positive number, activation is gelu or relu, a humanml3d encoder reads 263
// columns and an mld encoder has an odd number of layers.
void check_config(const EncoderConfig& config, const std::string& context);

// "temos" | "tmr" | "actor" | "mld" and back; an unknown name is an
// InputError naming it and the known ones.
Architecture architecture_from_name(const std::string& name, const std::string& context);
const char* architecture_name(Architecture architecture);

}  // namespace kpe::encode
