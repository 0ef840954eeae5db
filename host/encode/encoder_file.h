// Encoder weights in a weights file (HDF5), as tools/export_model.py writes
// them (one file may also hold /decoder: a whole VAE):
//   /encoder                 group
//     <canonical name>       float32 dataset per tensor (encoder_weights.h; any number type is read)
//     attributes: d_model, nhead, num_layers, dim_feedforward, input_dim
//     (integers), activation ("gelu" | "relu"), norm_first (0 | 1),
//     layer_norm_eps, optional architecture ("temos", the default, "tmr",
//     "actor" or "mld") and input_kind ("kp" | "humanml3d" | "raw", the default).
// Every problem is an InputError naming the file and the item.
#pragma once

#include <string>

#include "engine/encode/encoder_weights.h"

namespace kpe {

// Reads and checks (encode::check_weights) the encoder of a weights file.
// `part`: the group (a joint-space model holds /motion_encoder and /kp_encoder).
encode::EncoderWeights read_encoder_weights(const std::string& path, const char* part = "encoder");

// Writes `weights` (tensors and config) as /encoder at `path`, replacing the
// file, or adding the group to it with `append` (tests and benchmarks build
// encoders and whole VAEs with it).
void write_encoder_weights(const std::string& path, const encode::EncoderWeights& weights, bool append = false);

}  // namespace kpe
