// One torch.nn.TransformerDecoderLayer (and MLD's TransformerDecoderLayer,
// the same computation) as graph ops, no dropout:
//   post-norm: x = norm1(x + sa(x)); x = norm2(x + mha(x, m)); x = norm3(x + ff(x))
//   pre-norm:  x = x + sa(norm1(x)); x = x + mha(norm2(x), m); x = x + ff(norm3(x))
// reading `in` and writing `out` (which may be `in`), m the memory value.
//
// With one memory token the softmax over one key is exactly 1, so mha(., m)
// is out_proj(W_v m + b_v) whatever the query: it is computed once per
// sequence (memory rows) and added to every row of the sequence, as the
// decoders before the graph did (their outputs stay byte-identical). With
// two or more, q comes from the rows, k | v from the memory, and
// cross_attention's softmax runs over the tokens; out_proj is a residual
// linear.
#pragma once

#include <string>

#include "engine/model/builders/graph_steps.h"

namespace kpe::model::builders {

// The values of the cross-attention beside a stack's LayerScratch, in the
// memory layout (k | v, or a one-token memory's value and its out_proj) and
// the rows' layout (the queries).
struct CrossScratch {
  ValueId memory;     // the memory the layers attend to
  ValueId projected;  // W_v m + b_v (one token) or k | v [memory, 2d]
  ValueId attended;   // out_proj(W_v m + b_v) (one token) or the queries [rows, d]
};
CrossScratch add_cross_scratch(Graph& graph, const TransformerShape& shape, ValueId memory, Layout rows);

void add_decoder_layer(Graph& graph, const TransformerShape& shape, const LayerScratch& scratch,
                       const CrossScratch& cross, const std::string& prefix, ValueId in, ValueId out);

}  // namespace kpe::model::builders
