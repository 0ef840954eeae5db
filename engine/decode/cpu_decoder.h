// The CPU decoder: the actor and mld architectures in float32, composed of
// the decode_ops.h ops over the packed frames of a chunk of sequences (no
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
  // keeps it in cache; mld adds (num_layers + 1) / 2 frames x d_model arrays
  // (the kept skips and the skip projection's output).
  // `weights` (checked) and `pool` must outlive the decoder.
  static constexpr int64_t kDefaultChunkFrames = 1024;
  CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames = kDefaultChunkFrames);

  std::string device_name() const override { return "cpu"; }
  const DecoderConfig& config() const override { return weights_.config; }
  void decode(const DecodeBatch& batch, float* out) override;

 private:
  void decode_chunk(const DecodeBatch& chunk, float* out);
  void set_queries(const DecodeBatch& chunk);
  // The positional table's rows 0 .. longest-1, [longest, d_model].
  const float* query_positions(int64_t longest);
  void set_memory(const DecodeBatch& chunk);
  // Cross-attention to the one-token memory of each sequence: softmax over
  // one key is exactly 1, so for every frame it is out_proj(W_v m + b_v).
  void cross_attention_rows(const ActorLayerWeights& layer, int64_t sequences);
  void self_attention_block(const ActorLayerWeights& layer, const float* input);
  void feed_forward_block(const ActorLayerWeights& layer, const float* input);
  void decoder_layer(const ActorLayerWeights& layer, int64_t sequences);
  // mld: x = linear_blocks[j](concat(x, skip of input block blocks - 1 - j)).
  void project_skip(int j);

  // One of mld's linear_blocks split into its two [d, d] halves, so that the
  // projection of concat(x, skip) is W_x x + W_skip skip + b without the
  // concatenation.
  struct SkipProjection {
    std::vector<float> x_weight, skip_weight;
    const float* bias;
  };

  const DecoderWeights& weights_;
  ThreadPool& pool_;
  int64_t chunk_frames_;
  std::vector<ActorLayerWeights> layers_;
  int skip_blocks_ = 0;  // mld's input (and output) blocks; 0 for actor
  std::vector<SkipProjection> skip_projections_;
  std::vector<float> positions_;  // sinusoidal table, grown to the longest sequence seen
  std::vector<int64_t> offsets_;
  // Working arrays of a chunk: frames x (d | 3d | d | ff) and sequences x d.
  std::vector<float> x_, normed_, qkv_, attended_, hidden_, memory_, value_, cross_, joined_;
  std::vector<std::vector<float>> skips_;  // mld: the output of each input block
};

}  // namespace kpe::decode
