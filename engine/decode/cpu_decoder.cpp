#include "engine/decode/cpu_decoder.h"

#include "engine/model/builders/decoder_graph.h"

namespace kpe::decode {

CpuDecoder::CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames, int64_t memory_tokens)
    : weights_(weights),
      executor_(model::build_decoder_graph(weights.config, memory_tokens), weights.tensors, pool, chunk_frames) {}

void CpuDecoder::decode(const DecodeBatch& batch, float* out) {
  float* const outputs[] = {out};
  executor_.run({.lengths = batch.lengths, .labels = batch.labels, .memory = batch.z.data()}, outputs);
}

}  // namespace kpe::decode
