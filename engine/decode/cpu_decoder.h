// The CPU decoder: the decoder's graph (model::build_decoder_graph: actor
// and mld) run by the CPU executor over the packed frames of a chunk of
// sequences (no padding), chunk after chunk, on the engine's thread pool.
#pragma once

#include <cstdint>

#include "engine/base/thread_pool.h"
#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"
#include "engine/model/cpu_executor.h"

namespace kpe::decode {

class CpuDecoder final : public Decoder {
 public:
  // Frames per chunk: whole sequences are grouped up to this many frames
  // (one longer sequence makes a chunk of its own), which bounds the working
  // memory (about chunk_frames * (5 d_model + dim_feedforward) floats) and
  // keeps it in cache; mld adds (num_layers + 1) / 2 frames x d_model arrays
  // (the kept skips and the skip projection's output).
  // `weights` (checked) and `pool` must outlive the decoder.
  // `memory_tokens`: latents per sequence in DecodeBatch::z (1: z alone;
  // 2: the joint space's [z_m, z_p], model::build_decoder_graph).
  static constexpr int64_t kDefaultChunkFrames = 1024;
  CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames = kDefaultChunkFrames,
             int64_t memory_tokens = 1);

  std::string device_name() const override { return "cpu"; }
  const DecoderConfig& config() const override { return weights_.config; }
  void decode(const DecodeBatch& batch, float* out) override;

 private:
  const DecoderWeights& weights_;
  model::CpuExecutor executor_;
};

}  // namespace kpe::decode
