#include "engine/model/builders/encoder_layer.h"

namespace kpe::model::builders {

void add_layer_with_middle_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                                 const std::string& prefix, ValueId in, ValueId out,
                                 const std::function<void(ValueId x)>& middle) {
  const std::string attention = prefix + "self_attn.", last_norm = prefix + (middle ? "norm3." : "norm2.");
  if (shape.norm_first) {
    add_layer_norm(graph, scratch.normed, in, prefix + "norm1.", shape.eps);
    add_self_attention_block(graph, shape, scratch, attention, scratch.normed, in, out);
    if (middle) middle(out);
    add_layer_norm(graph, scratch.normed, out, last_norm, shape.eps);
    add_feed_forward_block(graph, shape, scratch, prefix, scratch.normed, out, out);
  } else {
    add_self_attention_block(graph, shape, scratch, attention, in, in, out);
    add_layer_norm(graph, out, out, prefix + "norm1.", shape.eps);
    if (middle) middle(out);
    add_feed_forward_block(graph, shape, scratch, prefix, out, out, out);
    add_layer_norm(graph, out, out, last_norm, shape.eps);
  }
}

void add_encoder_layer(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                       const std::string& prefix, ValueId in, ValueId out) {
  add_layer_with_middle_block(graph, shape, scratch, prefix, in, out, {});
}

}  // namespace kpe::model::builders
