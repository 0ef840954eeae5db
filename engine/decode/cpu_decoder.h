// The CPU decoder: the actor architecture in float32, composed of the
// decode_ops.h ops over the packed frames of a chunk of sequences (no
// padding), chunk after chunk, on the engine's thread pool.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/decode/decoder.h"
#include "engine/decode/decoder_weights.h"

namespace kpe::decode {

class CpuDecoder final : public Decoder {
 public:
  // Frames per chunk: whole sequences are grouped up to this many frames
  // (one longer sequence makes a chunk of its own), which bounds the working
  // memory (about chunk_frames * (5 d_model + dim_feedforward) floats) and
  // keeps it in cache. `weights` (checked) and `pool` must outlive the decoder.
  static constexpr int64_t kDefaultChunkFrames = 1024;
  CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames = kDefaultChunkFrames);

  std::string device_name() const override { return "cpu"; }
  const DecoderConfig& config() const override { return weights_.config; }
  void decode(const DecodeBatch& batch, float* out) override;

 private:
  void decode_chunk(const DecodeBatch& chunk, float* out);
  void set_queries(const DecodeBatch& chunk);
  void set_memory(const DecodeBatch& chunk);
  // Cross-attention to the one-token memory of each sequence: softmax over
  // one key is exactly 1, so for every frame it is out_proj(W_v m + b_v).
  void cross_attention_rows(const ActorLayerWeights& layer, int64_t sequences);
  void self_attention_block(const ActorLayerWeights& layer, const float* input);
  void feed_forward_block(const ActorLayerWeights& layer, const float* input);

  const DecoderWeights& weights_;
  ThreadPool& pool_;
  int64_t chunk_frames_;
  std::vector<ActorLayerWeights> layers_;
  std::vector<float> positions_;  // sinusoidal table, grown to the longest sequence seen
  std::vector<int64_t> offsets_;
  // Working arrays of a chunk: frames x (d | 3d | d | ff) and sequences x d.
  std::vector<float> x_, normed_, qkv_, attended_, hidden_, memory_, value_, cross_;
};

}  // namespace kpe::decode
