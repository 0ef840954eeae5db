// What a transformer motion/KP decoder is: its architecture and
// hyperparameters, as the attributes of a weights file's /decoder group
// carry them (tools/export_model.py writes them from PyTorch).
#pragma once

#include <cstdint>
#include <string>

#include "engine/decode/decode_ops.h"

namespace kpe::decode {

// What the output rows mean: Kinematic Phrase indicators (classified to
// {-1, 0, 1} with a threshold), HumanML3D's 263 motion features, or numbers
// kept as they are.
enum class OutputKind { kp, humanml3d, raw };

// actor: ACTOR's decoder (Decoder_TRANSFORMER; TEMOS and TMR's
// ACTORStyleDecoder are the same): zero queries plus the sinusoidal
// positional encoding of the frame index, one memory token z
// (+ actionBiases[y]), num_layers x torch.nn.TransformerDecoderLayer, then
// finallayer.
// mld: MLD's VAE decoder as its released configs build it (MldVae with
// arch encoder_decoder, PE_TYPE mld, position_embedding learned): zero
// queries plus a learned positional table (query_pos_decoder.pe), memory z,
// a SkipTransformerDecoder of num_layers (odd) TransformerDecoderLayers:
// (num_layers - 1) / 2 input blocks whose outputs are kept, a middle block,
// as many output blocks each fed linear_blocks[j](concat(x, the skip of
// input block (num_layers - 1) / 2 - 1 - j)), then the LayerNorm
// decoder.norm, then final_layer.
enum class Architecture { actor, mld };

struct DecoderConfig {
  int d_model = 0;
  int nhead = 0;
  int num_layers = 0;
  int dim_feedforward = 0;
  int output_dim = 0;
  Activation activation = Activation::gelu;
  bool norm_first = false;
  float layer_norm_eps = 1e-5f;
  OutputKind output = OutputKind::raw;
  // Rows of actionBiases; 0 when the decoder is not class-conditional.
  int num_classes = 0;
  // Frames the positional table covers (ACTOR's and TMR's max_len; for mld
  // the rows of query_pos_decoder.pe, which check_weights reads).
  int64_t max_length = 5000;
  Architecture architecture = Architecture::actor;
};

// Throws InputError "CONTEXT: decoder attribute NAME ..." unless every
// hyperparameter is positive, nhead divides d_model, layer_norm_eps is a
// positive number, a humanml3d decoder outputs 263 columns and an mld
// decoder has an odd number of layers.
void check_config(const DecoderConfig& config, const std::string& context);

// "gelu" / "relu" and back; an unknown name is an InputError naming it.
Activation activation_from_name(const std::string& name, const std::string& context);
OutputKind output_kind_from_name(const std::string& name, const std::string& context);
const char* output_kind_name(OutputKind kind);
Architecture architecture_from_name(const std::string& name, const std::string& context);
const char* architecture_name(Architecture architecture);
const char* activation_name(Activation activation);

}  // namespace kpe::decode
