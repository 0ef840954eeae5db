#include "engine/model/builders/decoder_layer.h"

#include "engine/model/builders/encoder_layer.h"

namespace kpe::model::builders {
namespace {

bool one_memory_token(const Graph& graph) { return graph.memory_tokens == 1; }

// The memory side of the layer's multihead_attn, at the start of the layer:
// the one token's out_proj(W_v m + b_v), or k | v of every token.
void project_memory(Graph& graph, const TransformerShape& shape, const CrossScratch& cross,
                    const std::string& attention) {
  const int64_t d = shape.d_model;
  const std::string w = attention + "in_proj_weight", b = attention + "in_proj_bias";
  if (one_memory_token(graph)) {
    add_linear(graph, cross.projected, cross.memory, rows_of(w, 2 * d, d), cols_of(b, 2 * d, d));
    add_linear(graph, cross.attended, cross.projected, whole(attention + "out_proj.weight"),
               whole(attention + "out_proj.bias"));
  } else {
    add_linear(graph, cross.projected, cross.memory, rows_of(w, d, 2 * d), cols_of(b, d, 2 * d));
  }
}

// x += mha(query, m), query being x (post-norm) or norm2(x) (pre-norm).
void add_cross_attention(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                         const CrossScratch& cross, const std::string& attention, ValueId query, ValueId x) {
  if (one_memory_token(graph)) {
    Op& op = graph.add(OpKind::add_sequence_rows, x);
    op.x = x;
    op.b = cross.attended;
    return;
  }
  const int64_t d = shape.d_model;
  add_linear(graph, cross.attended, query, rows_of(attention + "in_proj_weight", 0, d),
             cols_of(attention + "in_proj_bias", 0, d));
  Op& op = graph.add(OpKind::cross_attention, scratch.attended);
  op.x = cross.attended;
  op.b = cross.projected;
  op.heads = shape.nhead;
  add_linear(graph, x, scratch.attended, whole(attention + "out_proj.weight"), whole(attention + "out_proj.bias"),
             Activation::none, x);
}

}  // namespace

CrossScratch add_cross_scratch(Graph& graph, const TransformerShape& shape, ValueId memory, Layout rows) {
  const int64_t d = shape.d_model;
  if (graph.memory_tokens == 1)
    return {memory, graph.add_value("memory_value", Layout::memory, d),
            graph.add_value("memory_attended", Layout::memory, d)};
  return {memory, graph.add_value("memory_kv", Layout::memory, 2 * d), graph.add_value("cross_query", rows, d)};
}

void add_decoder_layer(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                       const CrossScratch& cross, const std::string& prefix, ValueId in, ValueId out) {
  const std::string memory_attention = prefix + "multihead_attn.";
  project_memory(graph, shape, cross, memory_attention);
  add_layer_with_middle_block(graph, shape, scratch, prefix, in, out, [&](ValueId x) {
    if (shape.norm_first) {
      // One memory token: the query does not matter, so norm2 is not computed.
      if (!one_memory_token(graph)) add_layer_norm(graph, scratch.normed, x, prefix + "norm2.", shape.eps);
      add_cross_attention(graph, shape, scratch, cross, memory_attention, scratch.normed, x);
    } else {
      add_cross_attention(graph, shape, scratch, cross, memory_attention, x, x);
      add_layer_norm(graph, x, x, prefix + "norm2.", shape.eps);
    }
  });
}

}  // namespace kpe::model::builders
