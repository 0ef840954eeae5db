#include "engine/decode/cpu_decoder.h"

#include <algorithm>
#include <cstring>

#include "engine/decode/positional_encoding.h"

namespace kpe::decode {

CpuDecoder::CpuDecoder(const DecoderWeights& weights, ThreadPool& pool, int64_t chunk_frames)
    : weights_(weights), pool_(pool), chunk_frames_(std::max<int64_t>(chunk_frames, 1)) {
  const DecoderConfig& c = weights.config;
  for (int i = 0; i < c.num_layers; ++i) layers_.push_back(weights.layer(i));
  if (c.architecture != Architecture::mld) return;
  skip_blocks_ = c.num_layers / 2;
  skips_.resize(skip_blocks_);
  const int64_t d = c.d_model;
  for (int j = 0; j < skip_blocks_; ++j) {
    const SkipProjectionWeights w = weights.skip_projection(j);
    SkipProjection& p = skip_projections_.emplace_back(
        SkipProjection{std::vector<float>(d * d), std::vector<float>(d * d), w.bias});
    for (int64_t n = 0; n < d; ++n) {
      std::memcpy(p.x_weight.data() + n * d, w.weight + n * 2 * d, sizeof(float) * d);
      std::memcpy(p.skip_weight.data() + n * d, w.weight + n * 2 * d + d, sizeof(float) * d);
    }
  }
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

const float* CpuDecoder::query_positions(int64_t longest) {
  if (config().architecture == Architecture::mld) return weights_.query_positions();
  const int d = config().d_model;
  if (static_cast<int64_t>(positions_.size()) < longest * d) positions_ = sinusoidal_encoding(longest, d);
  return positions_.data();
}

void CpuDecoder::set_queries(const DecodeBatch& chunk) {
  const int d = config().d_model;
  const float* positions = query_positions(*std::max_element(chunk.lengths.begin(), chunk.lengths.end()));
  offsets_.assign(1, 0);
  for (int64_t length : chunk.lengths) offsets_.push_back(offsets_.back() + length);
  x_.resize(offsets_.back() * d);
  // The queries are zeros plus the encoding of each frame's index.
  for (int64_t s = 0; s < chunk.count(); ++s)
    std::memcpy(x_.data() + offsets_[s] * d, positions, sizeof(float) * chunk.lengths[s] * d);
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

void CpuDecoder::decoder_layer(const ActorLayerWeights& layer, int64_t sequences) {
  const DecoderConfig& c = config();
  const int d = c.d_model;
  const int64_t rows = offsets_.back();
  float* x = x_.data();
  cross_attention_rows(layer, sequences);
  if (c.norm_first) {
    // x + sa(norm1(x)); x + mha(norm2(x), m), where mha does not depend
    // on its query; x + ff(norm3(x)).
    normed_.resize(rows * d);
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

void CpuDecoder::project_skip(int j) {
  const int d = config().d_model;
  const int64_t rows = offsets_.back();
  const SkipProjection& p = skip_projections_[j];
  joined_.resize(rows * d);
  // Output block j is paired with input block blocks - 1 - j (the skips are popped).
  linear(skips_[skip_blocks_ - 1 - j].data(), rows, d, p.skip_weight.data(), nullptr, d, Activation::none, nullptr,
         joined_.data(), pool_);
  linear(x_.data(), rows, d, p.x_weight.data(), p.bias, d, Activation::none, joined_.data(), joined_.data(), pool_);
  std::swap(x_, joined_);
}

void CpuDecoder::decode_chunk(const DecodeBatch& chunk, float* out) {
  const DecoderConfig& c = config();
  const int d = c.d_model;
  set_queries(chunk);
  set_memory(chunk);
  const int64_t rows = offsets_.back();
  const bool skip_connected = c.architecture == Architecture::mld;
  for (int i = 0; i < c.num_layers; ++i) {
    if (skip_connected && i > skip_blocks_) project_skip(i - skip_blocks_ - 1);
    decoder_layer(layers_[i], chunk.count());
    if (i < skip_blocks_) skips_[i].assign(x_.begin(), x_.begin() + rows * d);
  }
  if (skip_connected)
    layer_norm(x_.data(), rows, d, weights_.final_norm_weight(), weights_.final_norm_bias(), c.layer_norm_eps,
               x_.data(), pool_);
  linear(x_.data(), rows, d, weights_.final_weight(), weights_.final_bias(), c.output_dim, Activation::none, nullptr,
         out, pool_);
}

}  // namespace kpe::decode
