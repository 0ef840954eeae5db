// One torch.nn.TransformerEncoderLayer (and MLD's TransformerEncoderLayer,
// the same computation) as graph ops, no dropout:
//   post-norm: x = norm1(x + sa(x)); x = norm2(x + ff(x))
//   pre-norm:  x = x + sa(norm1(x)); x = x + ff(norm2(x))
// reading `in` and writing `out` (which may be `in`). A decoder layer is the
// same with its cross-attention block between the two (decoder_layer.h).
#pragma once

#include <functional>
#include <string>

#include "engine/model/builders/graph_steps.h"

namespace kpe::model::builders {

void add_encoder_layer(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                       const std::string& prefix, ValueId in, ValueId out);

// The layer with `middle` emitted between self-attention and feed-forward on
// x (`out`), its feed-forward then normalised by norm3 instead of norm2
// (torch.nn.TransformerDecoderLayer's names).
void add_layer_with_middle_block(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                                 const std::string& prefix, ValueId in, ValueId out,
                                 const std::function<void(ValueId x)>& middle);

}  // namespace kpe::model::builders
