#include "engine/encode/cpu_encoder.h"

#include "engine/model/builders/encoder_graph.h"

namespace kpe::encode {

CpuEncoder::CpuEncoder(const EncoderWeights& weights, ThreadPool& pool, int64_t chunk_frames)
    : weights_(weights),
      executor_(model::build_encoder_graph(weights.config), weights.tensors, pool, chunk_frames,
                model::RowBlocks::per_sequence) {}

void CpuEncoder::encode(const EncodeBatch& batch, float* mu, float* logvar) {
  lengths_.clear();
  for (int64_t s = 0; s < batch.count(); ++s) lengths_.push_back(batch.offsets[s + 1] - batch.offsets[s]);
  if (config().has_logvar && logvar == nullptr) {
    unused_logvar_.resize(batch.count() * config().d_model);
    logvar = unused_logvar_.data();
  }
  float* const both[] = {mu, logvar};
  executor_.run({.lengths = lengths_, .labels = batch.labels, .frames = batch.x.data()},
                std::span<float* const>(both, config().has_logvar ? 2 : 1));
}

}  // namespace kpe::encode
