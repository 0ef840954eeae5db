#include "engine/decode/cpu_decoder.h"

#include <algorithm>
#include <cstring>

#include "engine/decode/positional_encoding.h"

namespace kpe::decode {

CpuDecoder::CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames)
    : weights_(weights), pool_(pool), chunk_frames_(std::max<int64_t>(chunk_frames, 1)) {
  for (int i = 0; i < weights.config.num_layers; ++i) layers_.push_back(weights.layer(i));
}

void CpuDecoder::decode(const DecodeBatch& batch, float* out) {
  const int64_t n = batch.count(), width = config().d_model, out_dim = config().output_dim;
  int64_t begin = 0;
  while (begin < n) {
    int64_t end = begin, frames = 0;
    while (end < n && (end == begin || frames + batch.lengths[end] <= chunk_frames_)) frames += batch.lengths[end++];
    DecodeBatch chunk{batch.z.subspan(begin * width, (end - begin) * width),
                      batch.lengths.subspan(begin, end - begin),
                      batch.labels.empty() ? batch.labels : batch.labels.subspan(begin, end - begin)};
    decode_chunk(chunk, out);
    out += frames * out_dim;
    begin = end;
  }
}

void CpuDecoder::set_queries(const DecodeBatch& chunk) {
  const int d = config().d_model;
  const int64_t longest = *std::max_element(chunk.lengths.begin(), chunk.lengths.end());
  if (static_cast<int64_t>(positions_.size()) < longest * d) positions_ = sinusoidal_encoding(longest, d);
  offsets_.assign(1, 0);
  for (int64_t length : chunk.lengths) offsets_.push_back(offsets_.back() + length);
  x_.resize(offsets_.back() * d);
  // The queries are zeros plus the encoding of each frame's index.
  for (int64_t s = 0; s < chunk.count(); ++s)
    std::memcpy(x_.data() + offsets_[s] * d, positions_.data(), sizeof(float) * chunk.lengths[s] * d);
}

void CpuDecoder::set_memory(const DecodeBatch& chunk) {
  const int d = config().d_model;
  memory_.assign(chunk.z.begin(), chunk.z.end());
  const float* biases = weights_.action_biases();
  if (biases == nullptr || chunk.labels.empty()) return;
  for (int64_t s = 0; s < chunk.count(); ++s)
    for (int k = 0; k < d; ++k) memory_[s * d + k] += biases[chunk.labels[s] * d + k];
}

void CpuDecoder::cross_attention_rows(const ActorLayerWeights& layer, int64_t sequences) {
  const int d = config().d_model;
  value_.resize(sequences * d);
  cross_.resize(sequences * d);
  // W_v and b_v are the last third of the packed in-projection.
  linear(memory_.data(), sequences, d, layer.cross_in_w + 2 * d * d, layer.cross_in_b + 2 * d, d, Activation::none,
         nullptr, value_.data(), pool_);
  linear(value_.data(), sequences, d, layer.cross_out_w, layer.cross_out_b, d, Activation::none, nullptr,
         cross_.data(), pool_);
}

// x += out_proj(self_attention(in_proj(input))).
void CpuDecoder::self_attention_block(const ActorLayerWeights& layer, const float* input) {
  const int d = config().d_model;
  const int64_t rows = offsets_.back();
  qkv_.resize(rows * 3 * d);
  attended_.resize(rows * d);
  linear(input, rows, d, layer.self_in_w, layer.self_in_b, 3 * d, Activation::none, nullptr, qkv_.data(), pool_);
  self_attention(qkv_.data(), offsets_, d, config().nhead, attended_.data(), pool_);
  linear(attended_.data(), rows, d, layer.self_out_w, layer.self_out_b, d, Activation::none, x_.data(), x_.data(),
         pool_);
}

// x += linear2(act(linear1(input))).
void CpuDecoder::feed_forward_block(const ActorLayerWeights& layer, const float* input) {
  const int d = config().d_model, ff = config().dim_feedforward;
  const int64_t rows = offsets_.back();
  hidden_.resize(rows * ff);
  linear(input, rows, d, layer.linear1_w, layer.linear1_b, ff, config().activation, nullptr, hidden_.data(), pool_);
  linear(hidden_.data(), rows, ff, layer.linear2_w, layer.linear2_b, d, Activation::none, x_.data(), x_.data(), pool_);
}

void CpuDecoder::decode_chunk(const DecodeBatch& chunk, float* out) {
  const DecoderConfig& c = config();
  const int d = c.d_model;
  set_queries(chunk);
  set_memory(chunk);
  const int64_t rows = offsets_.back();
  if (c.norm_first) normed_.resize(rows * d);
  float* x = x_.data();
  for (const ActorLayerWeights& layer : layers_) {
    cross_attention_rows(layer, chunk.count());
    if (c.norm_first) {
      // x + sa(norm1(x)); x + mha(norm2(x), m), where mha does not depend
      // on its query; x + ff(norm3(x)).
      layer_norm(x, rows, d, layer.norm1_w, layer.norm1_b, c.layer_norm_eps, normed_.data(), pool_);
      self_attention_block(layer, normed_.data());
      add_sequence_rows(x, offsets_, d, cross_.data(), x);
      layer_norm(x, rows, d, layer.norm3_w, layer.norm3_b, c.layer_norm_eps, normed_.data(), pool_);
      feed_forward_block(layer, normed_.data());
    } else {
      // norm1(x + sa(x)); norm2(x + mha(x, m)); norm3(x + ff(x)). Each block
      // projects all of x before it writes x + block(x).
      self_attention_block(layer, x);
      layer_norm(x, rows, d, layer.norm1_w, layer.norm1_b, c.layer_norm_eps, x, pool_);
      add_sequence_rows(x, offsets_, d, cross_.data(), x);
      layer_norm(x, rows, d, layer.norm2_w, layer.norm2_b, c.layer_norm_eps, x, pool_);
      feed_forward_block(layer, x);
      layer_norm(x, rows, d, layer.norm3_w, layer.norm3_b, c.layer_norm_eps, x, pool_);
    }
  }
  linear(x, rows, d, weights_.final_weight(), weights_.final_bias(), c.output_dim, Activation::none, nullptr, out,
         pool_);
}

}  // namespace kpe::decode
