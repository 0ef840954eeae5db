// The CPU encoder: the encoder's graph (model::build_encoder_graph: temos,
// tmr, actor, mld) run by the CPU executor over the packed frames of a chunk
// of sequences (no padding), chunk after chunk, on the engine's thread pool.
// Each sequence's products are blocked from its own first row
// (model::RowBlocks::per_sequence): its mu and logvar are bit-identical
// alone or in any batch, with any chunk size and threads.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/encode/encoder.h"
#include "engine/encode/encoder_weights.h"
#include "engine/model/cpu_executor.h"

namespace kpe::encode {

class CpuEncoder final : public Encoder {
 public:
  // Token rows per chunk (distribution tokens plus frames): whole sequences
  // are grouped up to this many (one longer sequence makes a chunk of its
  // own), which bounds the working memory (about chunk_frames * (6 d_model +
  // dim_feedforward) floats; mld adds (num_layers + 1) / 2 x d_model).
  // `weights` (checked) and `pool` must outlive the encoder.
  static constexpr int64_t kDefaultChunkFrames = 1024;
  CpuEncoder(const EncoderWeights& weights, ThreadPool& pool, int64_t chunk_frames = kDefaultChunkFrames);

  std::string device_name() const override { return "cpu"; }
  const EncoderConfig& config() const override { return weights_.config; }
  void encode(const EncodeBatch& batch, float* mu, float* logvar) override;

 private:
  const EncoderWeights& weights_;
  model::CpuExecutor executor_;
  std::vector<int64_t> lengths_;
  std::vector<float> unused_logvar_;  // where logvar goes when the caller passes none
};

}  // namespace kpe::encode
