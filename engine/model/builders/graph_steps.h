// The steps every transformer builder emits (engine/model/builders/): weight
// references by state_dict name, linear and layer-norm ops, the
// self-attention and feed-forward blocks of torch.nn.Transformer*Layer, and
// the scratch values a stack of layers shares.
#pragma once

#include <cstdint>
#include <string>

#include "engine/model/graph.h"

namespace kpe::model::builders {

// A tensor whole, or rows / columns [first, first + count) of it (a vector
// is one row: its slices are columns).
inline WeightRef whole(std::string name) { return WeightRef{std::move(name), {}, {}}; }
inline WeightRef rows_of(std::string name, int64_t first, int64_t count) {
  return WeightRef{std::move(name), std::pair{first, count}, {}};
}
inline WeightRef cols_of(std::string name, int64_t first, int64_t count) {
  return WeightRef{std::move(name), {}, std::pair{first, count}};
}

// What the layers of a stack share: torch's d_model, nhead,
// dim_feedforward, activation, norm_first and layer_norm_eps.
struct TransformerShape {
  int64_t d_model = 0;
  int nhead = 0;
  int64_t dim_feedforward = 0;
  Activation activation = Activation::gelu;
  bool norm_first = false;
  float eps = 1e-5f;
};

// Working values of the layers, in the layout of their rows, reused by each
// layer: the normalised input (pre-norm), q | k | v, the attention output and
// the feed-forward hidden rows.
struct LayerScratch {
  ValueId normed, qkv, attended, hidden;
};
LayerScratch add_layer_scratch(Graph& graph, const TransformerShape& shape, Layout layout);

// y = act(x W^T + bias) (+ residual). No bias when bias is empty.
void add_linear(Graph& graph, ValueId y, ValueId x, WeightRef weight, WeightRef bias,
                Activation activation = Activation::none, ValueId residual = kNoValue);
// y = LayerNorm(x) with PREFIX weight and PREFIX bias.
void add_layer_norm(Graph& graph, ValueId y, ValueId x, const std::string& prefix, float eps);

// y = residual + out_proj(self_attention(in_proj(input))), torch's
// MultiheadAttention of `prefix` ("...self_attn.") within each sequence.
void add_self_attention_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                              const std::string& prefix, ValueId input, ValueId residual, ValueId y);
// y = residual + linear2(act(linear1(input))), the layer's `prefix` ("...layers.i.").
void add_feed_forward_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                            const std::string& prefix, ValueId input, ValueId residual, ValueId y);

}  // namespace kpe::model::builders
