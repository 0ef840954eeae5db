#include "engine/model/builders/skip_stack.h"

#include <vector>

#include "engine/model/weight_checks.h"

namespace kpe::model::builders {

void add_skip_stack(Graph& graph, const TransformerShape& shape, const std::string& root, int num_layers,
                    ValueId x, const LayerEmitter& layer) {
  const int blocks = num_layers / 2;
  const int64_t d = shape.d_model;
  const Layout layout = graph.values[x].layout;
  auto prefix = [&](int i) { return layer_prefix(root, /*skip_connected=*/true, num_layers, i); };
  std::vector<ValueId> skips;
  ValueId current = x;
  for (int i = 0; i < blocks; ++i) {
    skips.push_back(graph.add_value(root + ".skip." + std::to_string(i), layout, d));
    layer(prefix(i), current, skips.back());
    current = skips.back();
  }
  layer(prefix(blocks), current, x);
  const ValueId joined = blocks > 0 ? graph.add_value(root + ".joined", layout, d) : kNoValue;
  for (int j = 0; j < blocks; ++j) {
    const std::string linear = root + ".linear_blocks." + std::to_string(j) + ".";
    add_linear(graph, joined, skips[blocks - 1 - j], cols_of(linear + "weight", d, d), {});
    add_linear(graph, joined, x, cols_of(linear + "weight", 0, d), whole(linear + "bias"), Activation::none, joined);
    layer(prefix(blocks + 1 + j), joined, x);
  }
  add_layer_norm(graph, x, x, root + ".norm.", shape.eps);
}

}  // namespace kpe::model::builders
