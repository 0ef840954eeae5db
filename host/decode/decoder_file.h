// Decoder weights files (HDF5), as tools/export_model.py writes them:
//   /decoder                 group
//     <canonical name>       float32 dataset per tensor (any number type is read)
//     attributes: d_model, nhead, num_layers, dim_feedforward, output_dim
//     (integers), activation ("gelu" | "relu"), norm_first (0 | 1),
//     layer_norm_eps, optional architecture ("actor", the default, or "mld")
//     and output ("kp" | "humanml3d" | "raw", the default).
// Every problem is an InputError naming the file and the item.
#pragma once

#include <string>

#include "engine/decode/decoder_weights.h"

namespace kpe {

// Reads and checks (decode::check_weights) a weights file.
// `part`: the group (a joint-space model holds /motion_decoder and /kp_decoder).
decode::DecoderWeights read_decoder_weights(const std::string& path, const char* part = "decoder");

// Writes `weights` (tensors and config) as a weights file at `path`,
// replacing it (tests and benchmarks build decoders with it).
void write_decoder_weights(const std::string& path, const decode::DecoderWeights& weights);

}  // namespace kpe
