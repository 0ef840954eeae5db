#include "engine/model/builders/graph_steps.h"

namespace kpe::model::builders {

LayerScratch add_layer_scratch(Graph& graph, const TransformerShape& shape, Layout layout) {
  return {graph.add_value("normed", layout, shape.d_model), graph.add_value("qkv", layout, 3 * shape.d_model),
          graph.add_value("attended", layout, shape.d_model),
          graph.add_value("hidden", layout, shape.dim_feedforward)};
}

void add_linear(Graph& graph, ValueId y, ValueId x, WeightRef weight, WeightRef bias, Activation activation,
                ValueId residual) {
  Op& op = graph.add(OpKind::linear, y);
  op.x = x;
  op.weight = std::move(weight);
  op.bias = std::move(bias);
  op.activation = activation;
  op.residual = residual;
}

void add_layer_norm(Graph& graph, ValueId y, ValueId x, const std::string& prefix, float eps) {
  Op& op = graph.add(OpKind::layer_norm, y);
  op.x = x;
  op.weight = whole(prefix + "weight");
  op.bias = whole(prefix + "bias");
  op.eps = eps;
}

void add_self_attention_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                              const std::string& prefix, ValueId input, ValueId residual, ValueId y) {
  add_linear(graph, scratch.qkv, input, whole(prefix + "in_proj_weight"), whole(prefix + "in_proj_bias"));
  Op& attention = graph.add(OpKind::self_attention, scratch.attended);
  attention.x = scratch.qkv;
  attention.heads = shape.nhead;
  add_linear(graph, y, scratch.attended, whole(prefix + "out_proj.weight"), whole(prefix + "out_proj.bias"),
             Activation::none, residual);
}

void add_feed_forward_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                            const std::string& prefix, ValueId input, ValueId residual, ValueId y) {
  add_linear(graph, scratch.hidden, input, whole(prefix + "linear1.weight"), whole(prefix + "linear1.bias"),
             shape.activation);
  add_linear(graph, y, scratch.hidden, whole(prefix + "linear2.weight"), whole(prefix + "linear2.bias"),
             Activation::none, residual);
}

}  // namespace kpe::model::builders
