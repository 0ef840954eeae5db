#include "engine/model/builders/decoder_graph.h"

#include "engine/model/builders/decoder_layer.h"
#include "engine/model/builders/skip_stack.h"
#include "engine/model/weight_checks.h"

namespace kpe::model {

using namespace builders;

Graph build_decoder_graph(const decode::DecoderConfig& c, int64_t memory_tokens) {
  const bool mld = c.architecture == decode::Architecture::mld;
  const TransformerShape shape{c.d_model, c.nhead, c.dim_feedforward, c.activation, c.norm_first, c.layer_norm_eps};
  Graph g;
  g.memory_tokens = memory_tokens;
  g.memory_input = g.add_value("memory", Layout::memory, c.d_model);
  if (c.num_classes > 0) {
    Op& biases = g.add(OpKind::add_label_rows, g.memory_input);
    biases.x = g.memory_input;
    biases.weight = whole("actionBiases");
  }
  // The queries: zeros plus the encoding of each frame's index.
  const ValueId x = g.add_value("x", Layout::tokens, c.d_model);
  Op& queries = g.add(OpKind::add_positions, x);
  queries.positions.sinusoidal = !mld;
  if (mld) queries.positions.learned = whole("query_pos_decoder.pe");

  const LayerScratch scratch = add_layer_scratch(g, shape, Layout::tokens);
  const CrossScratch cross = add_cross_scratch(g, shape, g.memory_input, Layout::tokens);
  auto layer = [&](const std::string& prefix, ValueId in, ValueId out) {
    add_decoder_layer(g, shape, scratch, cross, prefix, in, out);
  };
  if (mld) {
    add_skip_stack(g, shape, "decoder", c.num_layers, x, layer);
  } else {
    for (int i = 0; i < c.num_layers; ++i) layer(layer_prefix("seqTransDecoder", false, c.num_layers, i), x, x);
  }
  const ValueId out = g.add_value("out", Layout::tokens, c.output_dim);
  const std::string final_layer = mld ? "final_layer." : "finallayer.";
  add_linear(g, out, x, whole(final_layer + "weight"), whole(final_layer + "bias"));
  g.outputs = {out};
  return g;
}

}  // namespace kpe::model
