// Latents files (HDF5): /z float [N, d_model], /lengths integer [N] (frames
// to decode, 1 .. the positional table), optional /names strings [N] and /y
// integer [N] (class labels for a class-conditional decoder). Other members
// are ignored (a fixture keeps its weights and reference beside them).
#pragma once

#include <string>

#include "engine/decode/decoder_config.h"
#include "engine/decode/latents.h"

namespace kpe {

// Reads and checks (decode::check_latents) against `config`; sequences
// without /names are named by their index.
decode::Latents read_latents(const std::string& path, const decode::DecoderConfig& config);

// Writes /z, /lengths, /names and /y (when labelled), replacing `path`.
void write_latents(const std::string& path, const decode::Latents& latents);

}  // namespace kpe
