// MLD's SkipTransformerEncoder and SkipTransformerDecoder (the same stack
// around either layer): num_layers (odd) layers, the first (num_layers - 1)
// / 2 input blocks keep their outputs, then a middle block, then as many
// output blocks, block j fed linear_blocks[j](concat(x, the output of input
// block (num_layers - 1) / 2 - 1 - j)), then the LayerNorm ROOT.norm.
#pragma once

#include <functional>
#include <string>

#include "engine/model/builders/graph_steps.h"

namespace kpe::model::builders {

// Emits one layer: the layer of state_dict `prefix` reading `in`, writing `out`.
using LayerEmitter = std::function<void(const std::string& prefix, ValueId in, ValueId out)>;

// The stack under ROOT ("encoder", "decoder") over x, written back to x.
// Each input block writes a value of its own (the kept skip, read by the
// next block: no copy); linear_blocks[j] is two products, W[:, d:2d] skip
// then W[:, 0:d] x + bias + that, so that concat(x, skip) is never built.
void add_skip_stack(Graph& graph, const TransformerShape& shape, const std::string& root, int num_layers,
                    ValueId x, const LayerEmitter& layer);

}  // namespace kpe::model::builders
