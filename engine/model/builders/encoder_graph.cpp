#include "engine/model/builders/encoder_graph.h"

#include "engine/encode/encoder_weights.h"
#include "engine/model/builders/encoder_layer.h"
#include "engine/model/builders/skip_stack.h"

namespace kpe::model {

using namespace builders;

namespace {

// The distribution tokens' rows, one table per token.
void set_prefix_tables(const encode::EncoderConfig& c, Op& prefix) {
  if (c.architecture == encode::Architecture::mld) {
    // global_motion_token [2, d]: row 0 becomes mu, row 1 logvar.
    prefix.tables = {rows_of("global_motion_token", 0, 1), rows_of("global_motion_token", 1, 1)};
    prefix.labelled = {false, false};
    return;
  }
  const bool by_label = c.architecture == encode::Architecture::actor;
  prefix.tables = {whole("mu_token")};
  if (c.has_logvar) prefix.tables.push_back(whole("logvar_token"));
  prefix.labelled.assign(prefix.tables.size(), by_label);
}

}  // namespace

Graph build_encoder_graph(const encode::EncoderConfig& c) {
  const bool mld = c.architecture == encode::Architecture::mld;
  const TransformerShape shape{c.d_model, c.nhead, c.dim_feedforward, c.activation, c.norm_first, c.layer_norm_eps};
  Graph g;
  g.prefix_tokens = encode::distribution_tokens(c);
  g.frames_input = g.add_value("frames", Layout::frames, c.input_dim);
  const ValueId embedded = g.add_value("embedded", Layout::frames, c.d_model);
  add_linear(g, embedded, g.frames_input, whole("skel_embedding.weight"), whole("skel_embedding.bias"));
  const ValueId tokens = g.add_value("distribution_tokens", Layout::prefix, c.d_model);
  set_prefix_tables(c, g.add(OpKind::prefix_rows, tokens));
  const ValueId x = g.add_value("x", Layout::tokens, c.d_model);
  Op& prepend = g.add(OpKind::prepend, x);
  prepend.x = tokens;
  prepend.b = embedded;
  Op& positions = g.add(OpKind::add_positions, x);
  positions.x = x;
  positions.positions.sinusoidal = !mld;
  if (mld) positions.positions.learned = whole("query_pos_encoder.pe");

  const LayerScratch scratch = add_layer_scratch(g, shape, Layout::tokens);
  auto layer = [&](const std::string& prefix, ValueId in, ValueId out) {
    add_encoder_layer(g, shape, scratch, prefix, in, out);
  };
  if (mld) {
    add_skip_stack(g, shape, "encoder", c.num_layers, x, layer);
  } else {
    for (int i = 0; i < c.num_layers; ++i) layer(encode::layer_prefix(c, i), x, x);
  }
  for (int t = 0; t < g.prefix_tokens; ++t) {
    const ValueId out = g.add_value(t == 0 ? "mu" : "logvar", Layout::sequences, c.d_model);
    Op& take = g.add(OpKind::take_row, out);
    take.x = x;
    take.index = t;
    g.outputs.push_back(out);
  }
  return g;
}

}  // namespace kpe::model
