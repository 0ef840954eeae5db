// Decoding: a batch of latents -> the output rows of every frame of every
// sequence, packed (sequence s owns rows offsets[s] .. offsets[s+1]-1 of
// [sum of lengths, output_dim]). One interface for every device, as
// Extractor is for extraction.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "engine/decode/decoder_config.h"

namespace kpe::decode {

// A checked batch (see check_latents): z [count, d_model] (a decoder built
// for M memory tokens: [count * M, d_model], sequence s owning rows s M ..
// s M + M - 1), lengths [count], labels [count] or empty.
struct DecodeBatch {
  std::span<const float> z;
  std::span<const int64_t> lengths;
  std::span<const int64_t> labels;

  int64_t count() const { return static_cast<int64_t>(lengths.size()); }
  int64_t frames() const;
};

class Decoder {
 public:
  virtual ~Decoder() = default;
  virtual std::string device_name() const = 0;
  virtual const DecoderConfig& config() const = 0;
  // out: [batch.frames(), output_dim], row-major.
  virtual void decode(const DecodeBatch& batch, float* out) = 0;
};

// The engine's extraction rule on decoded KP indicators: 0 when
// |v| < threshold, else the sign of v.
void classify_outputs(std::span<const float> values, double threshold, int8_t* classes);

}  // namespace kpe::decode
