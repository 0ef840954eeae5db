// The model graph's checks (check_graph) and the builders: every builder's
// graph passes check_graph against the weights its architecture requires,
// and check_graph refuses each kind of builder bug with a message naming
// the op.
#include <gtest/gtest.h>

#include <numeric>

#include "engine/base/error.h"
#include "engine/decode/decoder_weights.h"
#include "engine/model/builders/decoder_graph.h"
#include "engine/model/builders/encoder_graph.h"
#include "engine/model/builders/graph_steps.h"
#include "engine/model/graph.h"
#include "tests/engine/encode/tiny_encoders.h"

namespace kpe::model {
namespace {

std::map<std::string, Tensor> tensors_of(const std::vector<std::pair<std::string, std::vector<int64_t>>>& shapes) {
  std::map<std::string, Tensor> out;
  for (const auto& [name, shape] : shapes) {
    const int64_t n = std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
    out[name] = {shape, std::vector<float>(n, 0.5f)};
  }
  return out;
}

decode::DecoderConfig tiny_decoder(decode::Architecture architecture) {
  decode::DecoderConfig c{.d_model = 8, .nhead = 2, .num_layers = 3, .dim_feedforward = 6, .output_dim = 5};
  c.architecture = architecture;
  if (architecture == decode::Architecture::mld) c.max_length = 20;
  return c;
}

int count_ops(const Graph& g, OpKind kind) {
  int n = 0;
  for (const Op& op : g.ops) n += op.kind == kind;
  return n;
}

TEST(Builders, DecoderGraphsPassTheirChecks) {
  for (auto architecture : {decode::Architecture::actor, decode::Architecture::mld})
    for (int64_t memory_tokens : {1, 2, 3}) {
      decode::DecoderConfig c = tiny_decoder(architecture);
      auto weights = tensors_of(decode::required_tensors(c));
      const Graph g = build_decoder_graph(c, memory_tokens);
      EXPECT_NO_THROW(check_graph(g, weights)) << decode::architecture_name(architecture) << " " << memory_tokens;
      // One memory token: no softmax over it; two or more: one per layer.
      EXPECT_EQ(count_ops(g, OpKind::cross_attention), memory_tokens == 1 ? 0 : c.num_layers);
      EXPECT_EQ(count_ops(g, OpKind::add_sequence_rows), memory_tokens == 1 ? c.num_layers : 0);
      EXPECT_EQ(count_ops(g, OpKind::self_attention), c.num_layers);
      ASSERT_EQ(g.outputs.size(), 1u);
      EXPECT_EQ(g.values[g.outputs[0]].width, c.output_dim);
    }
}

TEST(Builders, ClassConditionalDecoderAddsItsLabelRowsToTheMemory) {
  decode::DecoderConfig c = tiny_decoder(decode::Architecture::actor);
  c.num_classes = 4;
  auto weights = tensors_of(decode::required_tensors(c));
  const Graph without = build_decoder_graph(c);
  EXPECT_THROW(check_graph(without, weights), Error);  // actionBiases is not among them
  weights["actionBiases"] = {{4, 8}, std::vector<float>(32, 1.0f)};
  const Graph g = build_decoder_graph(c);
  check_graph(g, weights);
  ASSERT_EQ(count_ops(g, OpKind::add_label_rows), 1);
  EXPECT_EQ(g.ops[0].kind, OpKind::add_label_rows);
  EXPECT_EQ(g.ops[0].y, g.memory_input);
}

TEST(Builders, EncoderGraphsPassTheirChecks) {
  for (auto architecture : {encode::Architecture::temos, encode::Architecture::tmr, encode::Architecture::actor,
                            encode::Architecture::mld}) {
    encode::EncoderWeights w = test::tiny_encoder(architecture);
    const Graph g = build_encoder_graph(w.config);
    EXPECT_NO_THROW(check_graph(g, w.tensors)) << encode::architecture_name(architecture);
    EXPECT_EQ(g.prefix_tokens, 2);
    ASSERT_EQ(g.outputs.size(), 2u);
    EXPECT_EQ(g.values[g.outputs[0]].name, "mu");
    EXPECT_EQ(g.values[g.outputs[1]].name, "logvar");
  }
  // A TMR that is not a VAE: one token, mu only.
  encode::EncoderWeights w = test::tiny_encoder(encode::Architecture::tmr);
  w.config.has_logvar = false;
  w.tensors.erase("logvar_token");
  const Graph g = build_encoder_graph(w.config);
  check_graph(g, w.tensors);
  EXPECT_EQ(g.prefix_tokens, 1);
  EXPECT_EQ(g.outputs.size(), 1u);
}

void expect_graph_error(const Graph& g, const std::map<std::string, Tensor>& weights, const std::string& fragment) {
  try {
    check_graph(g, weights);
    ADD_FAILURE() << "no error; expected one mentioning '" << fragment << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// A graph of two linears, x -> h -> y, over the frames.
struct SmallGraph {
  Graph g;
  std::map<std::string, Tensor> weights;
  ValueId x, h, y;
  SmallGraph() {
    weights["w1"] = {{6, 4}, std::vector<float>(24, 1.0f)};
    weights["w2"] = {{3, 6}, std::vector<float>(18, 1.0f)};
    weights["b2"] = {{3}, std::vector<float>(3, 1.0f)};
    x = g.frames_input = g.add_value("x", Layout::frames, 4);
    h = g.add_value("h", Layout::frames, 6);
    y = g.add_value("y", Layout::frames, 3);
    builders::add_linear(g, h, x, builders::whole("w1"), {});
    builders::add_linear(g, y, h, builders::whole("w2"), builders::whole("b2"));
    g.outputs = {y};
  }
};

TEST(CheckGraph, AcceptsAWellFormedGraph) {
  SmallGraph s;
  EXPECT_NO_THROW(check_graph(s.g, s.weights));
}

TEST(CheckGraph, RefusesAValueReadBeforeItIsWritten) {
  SmallGraph s;
  std::swap(s.g.ops[0], s.g.ops[1]);
  expect_graph_error(s.g, s.weights, "graph op 0 (linear -> y): reads h (its input) before anything writes it");
}

TEST(CheckGraph, RefusesALayoutMismatch) {
  SmallGraph s;
  s.g.values[s.y].layout = Layout::tokens;
  expect_graph_error(s.g, s.weights, "graph op 1 (linear -> y): h [frames, 6] is not in the tokens layout");
}

TEST(CheckGraph, RefusesAWidthMismatch) {
  SmallGraph s;
  s.g.values[s.h].width = 5;
  expect_graph_error(s.g, s.weights, "graph op 0 (linear -> h): weight w1 is [6, 4], expected [5, 4]");
  SmallGraph residual;
  residual.g.ops[1].residual = residual.h;  // [frames, 6] added to a [frames, 3] output
  expect_graph_error(residual.g, residual.weights, "graph op 1 (linear -> y): h [frames, 6] is not 3 wide");
}

TEST(CheckGraph, RefusesAMissingWeightOrBlockOutsideIt) {
  SmallGraph s;
  s.weights.erase("b2");
  expect_graph_error(s.g, s.weights, "graph op 1 (linear -> y): bias: tensor b2 is missing");
  SmallGraph block;
  block.g.ops[0].weight = builders::rows_of("w1", 4, 6);
  expect_graph_error(block.g, block.weights, "tensor w1: rows [4, 10) are outside the tensor's 6");
}

TEST(CheckGraph, RefusesForbiddenAliasingAndUnwrittenOutputs) {
  SmallGraph s;
  s.g.ops[0].y = s.x;
  expect_graph_error(s.g, s.weights, "graph op 0 (linear -> x): writes its input x, which it may not alias");
  SmallGraph unwritten;
  unwritten.g.outputs.push_back(unwritten.g.add_value("never", Layout::frames, 3));
  expect_graph_error(unwritten.g, unwritten.weights, "graph: output never is never written");
}

TEST(CheckGraph, NamesTheOpOfABuilderBugInALargeGraph) {
  decode::DecoderConfig c = tiny_decoder(decode::Architecture::mld);
  auto weights = tensors_of(decode::required_tensors(c));
  weights["decoder.linear_blocks.0.weight"].shape = {8, 12};
  weights["decoder.linear_blocks.0.weight"].values.resize(96);
  const Graph g = build_decoder_graph(c);
  expect_graph_error(g, weights,
                     "(linear -> decoder.joined): weight: tensor decoder.linear_blocks.0.weight: columns [8, 16)");
}

TEST(RowsPerSequence, EachLayout) {
  Graph g;
  g.prefix_tokens = 2;
  g.memory_tokens = 3;
  EXPECT_EQ(rows_per_sequence(g, Layout::frames, 7), 7);
  EXPECT_EQ(rows_per_sequence(g, Layout::tokens, 7), 9);
  EXPECT_EQ(rows_per_sequence(g, Layout::prefix, 7), 2);
  EXPECT_EQ(rows_per_sequence(g, Layout::sequences, 7), 1);
  EXPECT_EQ(rows_per_sequence(g, Layout::memory, 7), 3);
}

}  // namespace
}  // namespace kpe::model
