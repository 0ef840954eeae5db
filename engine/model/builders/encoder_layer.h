// One torch.nn.TransformerEncoderLayer (and MLD's TransformerEncoderLayer,
// the same computation) as graph ops, no dropout:
//   post-norm: x = norm1(x + sa(x)); x = norm2(x + ff(x))
//   pre-norm:  x = x + sa(norm1(x)); x = x + ff(norm2(x))
// reading `in` and writing `out` (which may be `in`).
#pragma once

#include <string>

#include "engine/model/builders/graph_steps.h"

namespace kpe::model::builders {

void add_encoder_layer(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                       const std::string& prefix, ValueId in, ValueId out);

}  // namespace kpe::model::builders
