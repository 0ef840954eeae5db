// Latents to decode: one row of z per sequence, the frames to decode for it,
// optional names and class labels (for class-conditional decoders).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/decode/decoder_config.h"

namespace kpe::decode {

struct Latents {
  int width = 0;                  // columns of z
  std::vector<float> z;           // [count, width]
  std::vector<int64_t> lengths;   // [count]
  std::vector<std::string> names; // [count]
  std::vector<int64_t> labels;    // [count], or empty

  int64_t count() const { return static_cast<int64_t>(lengths.size()); }
};

// Throws InputError "CONTEXT: ..." unless z is [count, d_model] of finite
// values, every length is 1..max_length, names (when given) and labels match
// the count, and labels are 0..num_classes-1 (labels for a decoder without
// actionBiases are an error too: they would be ignored silently).
void check_latents(const Latents& latents, const DecoderConfig& config, const std::string& context);
// The first of those checks, on /z's columns alone (readers make it before
// reading /z).
void check_latent_width(int64_t width, const DecoderConfig& config, const std::string& context);

}  // namespace kpe::decode
