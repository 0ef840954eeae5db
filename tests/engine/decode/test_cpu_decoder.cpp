// The CPU decoder against PyTorch (the committed fixtures of both
// architectures), its independence of the rest of a batch, the positional
// table, classification and the weight and latent checks.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "engine/base/error.h"
#include "engine/decode/cpu_decoder.h"
#include "engine/decode/positional_encoding.h"
#include "tests/engine/decode/decoder_fixtures.h"

namespace kpe::decode {
namespace {

using test::DecoderFixture;
using test::first_mismatch;
using test::load_decoder_fixture;

DecodeBatch whole_batch(const Latents& l) { return {l.z, l.lengths, l.labels}; }

std::vector<float> decode_all(const DecoderFixture& f, int threads, int64_t chunk_frames) {
  ThreadPool pool(threads);
  CpuDecoder decoder(f.weights, pool, chunk_frames);
  const DecodeBatch batch = whole_batch(f.latents);
  std::vector<float> out(batch.frames() * f.weights.config.output_dim);
  decoder.decode(batch, out.data());
  return out;
}

class PyTorchFixture : public ::testing::TestWithParam<std::string> {};

TEST_P(PyTorchFixture, CpuDecoderMatchesPyTorch) {
  const DecoderFixture f = load_decoder_fixture(GetParam());
  // One chunk, many small chunks (each sequence or group alone), 1 and 2 threads.
  for (const auto& [threads, chunk] : {std::pair{2, int64_t{4096}}, {1, int64_t{64}}, {2, int64_t{1}}}) {
    const std::vector<float> out = decode_all(f, threads, chunk);
    const int64_t bad = first_mismatch(out, f.expected);
    EXPECT_EQ(bad, -1) << f.path << " threads " << threads << " chunk " << chunk << ": value " << bad << " is "
                       << (bad >= 0 ? out[bad] : 0) << ", PyTorch " << (bad >= 0 ? f.expected[bad] : 0);
  }
}

std::vector<std::string> fixture_names() { return test::decoder_fixture_paths(); }

std::string fixture_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string name = std::filesystem::path(info.param).stem().string();
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PyTorchFixture, ::testing::ValuesIn(fixture_names()), fixture_test_name);
INSTANTIATE_TEST_SUITE_P(MldFixtures, PyTorchFixture, ::testing::ValuesIn(test::mld_fixture_paths()),
                         fixture_test_name);

TEST(CpuDecoder, FixturesCoverTheIssueGrid) {
  bool pre = false, post = false, gelu = false, relu = false, classes = false, long_and_short = false;
  int d_min = 1 << 30, d_max = 0, heads_max = 0, layers_max = 0, ff_max = 0;
  for (const std::string& path : fixture_names()) {
    const DecoderFixture f = load_decoder_fixture(path);
    const DecoderConfig& c = f.weights.config;
    (c.norm_first ? pre : post) = true;
    (c.activation == Activation::gelu ? gelu : relu) = true;
    classes = classes || c.num_classes > 0;
    d_min = std::min(d_min, c.d_model);
    d_max = std::max(d_max, c.d_model);
    heads_max = std::max(heads_max, c.nhead);
    layers_max = std::max(layers_max, c.num_layers);
    ff_max = std::max(ff_max, c.dim_feedforward);
    const auto [lo, hi] = std::minmax_element(f.latents.lengths.begin(), f.latents.lengths.end());
    long_and_short = long_and_short || (*lo == 1 && *hi == 300);
  }
  EXPECT_TRUE(pre && post && gelu && relu && classes && long_and_short);
  EXPECT_EQ(d_min, 32);
  EXPECT_EQ(d_max, 512);
  EXPECT_EQ(heads_max, 8);
  EXPECT_EQ(layers_max, 8);
  EXPECT_EQ(ff_max, 2048);
}

// MLD's fixtures: its SkipTransformerDecoder from 3 to its released 9 layers,
// d_model 32 to its released 256, both norm orders and activations, and
// lengths from 1 to HumanML3D's longest (196) in one batch.
TEST(CpuDecoder, MldFixturesCoverTheirGrid) {
  bool pre = false, post = false, gelu = false, relu = false, long_and_short = false;
  int d_min = 1 << 30, d_max = 0, layers_min = 1 << 30, layers_max = 0;
  const std::vector<std::string> paths = test::mld_fixture_paths();
  ASSERT_FALSE(paths.empty());
  for (const std::string& path : paths) {
    const DecoderFixture f = load_decoder_fixture(path);
    const DecoderConfig& c = f.weights.config;
    EXPECT_EQ(c.architecture, Architecture::mld) << path;
    EXPECT_EQ(c.max_length, 500) << path;  // PositionEmbeddingLearned1D's table
    (c.norm_first ? pre : post) = true;
    (c.activation == Activation::gelu ? gelu : relu) = true;
    d_min = std::min(d_min, c.d_model);
    d_max = std::max(d_max, c.d_model);
    layers_min = std::min(layers_min, c.num_layers);
    layers_max = std::max(layers_max, c.num_layers);
    const auto [lo, hi] = std::minmax_element(f.latents.lengths.begin(), f.latents.lengths.end());
    long_and_short = long_and_short || (*lo == 1 && *hi == 196);
  }
  EXPECT_TRUE(pre && post && gelu && relu && long_and_short);
  EXPECT_EQ(d_min, 32);
  EXPECT_EQ(d_max, 256);
  EXPECT_EQ(layers_min, 3);
  EXPECT_EQ(layers_max, 9);
}

// A sequence's frames do not depend on which sequences share its batch or
// how long they are: decode every sequence alone and compare with the batch.
// The products block their rows differently for other row counts, so float32
// rounding may differ by a few ulps per op; a frame of another sequence
// leaking into the attention would change the outputs by orders more.
constexpr double kRoundingTolerance = 1e-5;

void expect_sequences_independent_of_the_batch(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    const DecoderFixture f = load_decoder_fixture(path);
    const int64_t out_dim = f.weights.config.output_dim, d = f.weights.config.d_model;
    const std::vector<float> together = decode_all(f, 2, 1 << 20);
    ThreadPool pool(2);
    CpuDecoder decoder(f.weights, pool);
    int64_t row = 0;
    for (int64_t s = 0; s < f.latents.count(); ++s) {
      // The sequence alone, then between two others of other lengths.
      std::vector<float> z(f.latents.z.begin() + s * d, f.latents.z.begin() + (s + 1) * d);
      std::vector<float> z3;
      for (int k = 0; k < 3; ++k) z3.insert(z3.end(), z.begin(), z.end());
      const int64_t n = f.latents.lengths[s];
      std::vector<int64_t> one{n}, three{7, n, 250};
      std::vector<int64_t> label, labels;
      if (!f.latents.labels.empty()) {
        label = {f.latents.labels[s]};
        labels = {0, f.latents.labels[s], 0};
      }
      std::vector<float> alone(n * out_dim), mixed((257 + n) * out_dim);
      decoder.decode({z, one, label}, alone.data());
      decoder.decode({z3, three, labels}, mixed.data());
      const std::vector<float> in_fixture(together.begin() + row * out_dim, together.begin() + (row + n) * out_dim);
      const std::vector<float> in_mixed(mixed.begin() + 7 * out_dim, mixed.begin() + (7 + n) * out_dim);
      EXPECT_EQ(first_mismatch(alone, in_fixture, kRoundingTolerance), -1) << path << " sequence " << s;
      EXPECT_EQ(first_mismatch(alone, in_mixed, kRoundingTolerance), -1) << path << " sequence " << s;
      row += n;
    }
  }
}

TEST(CpuDecoder, SequenceOutputIndependentOfTheBatch) { expect_sequences_independent_of_the_batch(fixture_names()); }

TEST(CpuDecoder, MldSequenceOutputIndependentOfTheBatch) {
  expect_sequences_independent_of_the_batch(test::mld_fixture_paths());
}

TEST(PositionalEncoding, ClosedForm) {
  const int d = 6;
  const std::vector<float> pe = sinusoidal_encoding(301, d);
  for (int64_t t = 0; t <= 300; ++t)
    for (int i = 0; i < d / 2; ++i) {
      const double w = std::exp(-2.0 * i * std::log(10000.0) / d);
      // float32 rounding of w and t w (as PyTorch's float32 buffer) moves
      // the angle by at most ~t w 2^-23.
      const double slack = 1e-6 + t * w * 2.5e-7;
      EXPECT_NEAR(pe[t * d + 2 * i], std::sin(t * w), slack) << t << " " << i;
      EXPECT_NEAR(pe[t * d + 2 * i + 1], std::cos(t * w), slack) << t << " " << i;
    }
  EXPECT_EQ(pe[0], 0.0f);
  EXPECT_EQ(pe[1], 1.0f);
}

TEST(ClassifyOutputs, ThresholdRuleOfExtraction) {
  const std::vector<float> v{-1.0f, -0.5f, -0.49f, 0.0f, 0.49f, 0.5f, 2.0f};
  std::vector<int8_t> c(v.size());
  classify_outputs(v, 0.5, c.data());
  EXPECT_EQ(c, (std::vector<int8_t>{-1, -1, 0, 0, 0, 1, 1}));
}

// A small valid model built here, for the checks.
DecoderWeights weights_of(const DecoderConfig& config) {
  DecoderWeights w;
  w.config = config;
  for (const auto& [name, shape] : required_tensors(w.config))
    w.tensors[name] = {shape, std::vector<float>(std::accumulate(shape.begin(), shape.end(), int64_t{1},
                                                                 std::multiplies<>()),
                                                 0.25f)};
  return w;
}

DecoderWeights tiny_weights(int classes) {
  DecoderWeights w = weights_of({.d_model = 4, .nhead = 2, .num_layers = 2, .dim_feedforward = 6, .output_dim = 3});
  if (classes) w.tensors["actionBiases"] = {{classes, 4}, std::vector<float>(classes * 4, 0.5f)};
  return w;
}

DecoderWeights tiny_mld_weights() {
  return weights_of({.d_model = 4, .nhead = 2, .num_layers = 3, .dim_feedforward = 6, .output_dim = 3,
                     .max_length = 10, .architecture = Architecture::mld});
}

void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(CheckWeights, RefusesMissingMisshapenUnknownAndNonFinite) {
  DecoderWeights ok = tiny_weights(3);
  check_weights(ok, "m.h5");
  EXPECT_EQ(ok.config.num_classes, 3);
  const std::string linear1 = "seqTransDecoder.layers.1.linear1.weight";

  DecoderWeights missing = tiny_weights(0);
  missing.tensors.erase(linear1);
  expect_input_error([&] { check_weights(missing, "m.h5"); }, "m.h5: decoder tensor " + linear1 + " is missing");

  DecoderWeights shape = tiny_weights(0);
  shape.tensors[linear1].shape = {4, 6};
  expect_input_error([&] { check_weights(shape, "m.h5"); }, "has shape [4, 6], expected [6, 4]");

  DecoderWeights unknown = tiny_weights(0);
  unknown.tensors["seqTransDecoder.layers.2.linear1.weight"] = {{6, 4}, std::vector<float>(24)};
  expect_input_error([&] { check_weights(unknown, "m.h5"); }, "layers.2.linear1.weight is not part of this decoder");

  DecoderWeights biases = tiny_weights(2);
  biases.tensors["actionBiases"].shape = {2, 5};
  expect_input_error([&] { check_weights(biases, "m.h5"); }, "actionBiases has shape [2, 5]");

  DecoderWeights nan = tiny_weights(0);
  nan.tensors["finallayer.bias"].values[1] = std::nanf("");
  expect_input_error([&] { check_weights(nan, "m.h5"); }, "finallayer.bias has a non-finite value");

  DecoderWeights heads = tiny_weights(0);
  heads.config.nhead = 3;
  expect_input_error([&] { check_weights(heads, "m.h5"); }, "nhead 3 does not divide d_model 4");
}

TEST(CheckWeights, MldNamesShapesAndTableLength) {
  DecoderWeights ok = tiny_mld_weights();
  ok.config.max_length = 5000;  // the table's rows, not the config, set it
  check_weights(ok, "mld.h5");
  EXPECT_EQ(ok.config.max_length, 10);
  EXPECT_EQ(ok.tensors.count("decoder.input_blocks.0.multihead_attn.in_proj_weight"), 1u);
  EXPECT_EQ(ok.tensors.count("decoder.middle_block.norm3.bias"), 1u);
  EXPECT_EQ(ok.tensors.at("decoder.linear_blocks.0.weight").shape, (std::vector<int64_t>{4, 8}));
  EXPECT_EQ(ok.tensors.at("query_pos_decoder.pe").shape, (std::vector<int64_t>{10, 1, 4}));
  EXPECT_EQ(ok.tensors.at("final_layer.weight").shape, (std::vector<int64_t>{3, 4}));
  EXPECT_EQ(ok.tensors.count("decoder.input_blocks.1.linear1.weight"), 0u);
  EXPECT_EQ(ok.tensors.count("finallayer.weight"), 0u);

  DecoderWeights missing = tiny_mld_weights();
  missing.tensors.erase("decoder.linear_blocks.0.bias");
  expect_input_error([&] { check_weights(missing, "mld.h5"); },
                     "mld.h5: decoder tensor decoder.linear_blocks.0.bias is missing");
  DecoderWeights no_cross = tiny_mld_weights();  // MLD's arch all_encoder has no cross-attention
  no_cross.tensors.erase("decoder.output_blocks.0.multihead_attn.in_proj_weight");
  expect_input_error([&] { check_weights(no_cross, "mld.h5"); },
                     "decoder.output_blocks.0.multihead_attn.in_proj_weight is missing");

  DecoderWeights projection = tiny_mld_weights();
  projection.tensors["decoder.linear_blocks.0.weight"].shape = {8, 4};
  expect_input_error([&] { check_weights(projection, "mld.h5"); },
                     "decoder.linear_blocks.0.weight has shape [8, 4], expected [4, 8]");
  DecoderWeights table = tiny_mld_weights();
  table.tensors["query_pos_decoder.pe"].shape = {10, 4};
  expect_input_error([&] { check_weights(table, "mld.h5"); },
                     "query_pos_decoder.pe has shape [10, 4], expected [10, 1, 4]");

  DecoderWeights biases = tiny_mld_weights();
  biases.tensors["actionBiases"] = {{2, 4}, std::vector<float>(8, 0.5f)};
  expect_input_error([&] { check_weights(biases, "mld.h5"); }, "actionBiases is not part of this decoder");
  DecoderWeights actor_name = tiny_mld_weights();
  actor_name.tensors["finallayer.weight"] = {{3, 4}, std::vector<float>(12)};
  expect_input_error([&] { check_weights(actor_name, "mld.h5"); }, "finallayer.weight is not part of this decoder");

  DecoderWeights even = tiny_mld_weights();
  even.config.num_layers = 4;
  expect_input_error([&] { check_weights(even, "mld.h5"); }, "num_layers is 4, but an mld decoder needs an odd number");

  const Latents longest{4, std::vector<float>(4, 0.1f), {11}, {}, {}};
  expect_input_error([&] { check_latents(longest, ok.config, "z.h5"); }, "/lengths[0] is 11, outside 1..10");
}

TEST(CheckLatents, RefusesWrongWidthLengthsAndLabels) {
  DecoderWeights w = tiny_weights(2);
  check_weights(w, "m.h5");
  const Latents ok{4, std::vector<float>(8, 0.1f), {1, 5000}, {"a", "b"}, {0, 1}};
  check_latents(ok, w.config, "z.h5");

  Latents width = ok;
  width.width = 2;
  width.z.resize(4);
  expect_input_error([&] { check_latents(width, w.config, "z.h5"); }, "z.h5: /z has 2 columns, the decoder's d_model is 4");
  Latents zero = ok;
  zero.lengths[0] = 0;
  expect_input_error([&] { check_latents(zero, w.config, "z.h5"); }, "/lengths[0] is 0, outside 1..5000");
  Latents too_long = ok;
  too_long.lengths[1] = 5001;
  expect_input_error([&] { check_latents(too_long, w.config, "z.h5"); }, "/lengths[1] is 5001, outside 1..5000");
  Latents label = ok;
  label.labels[1] = 2;
  expect_input_error([&] { check_latents(label, w.config, "z.h5"); }, "/y[1] is 2, outside 0..1");
  Latents rows = ok;
  rows.z.resize(4);
  expect_input_error([&] { check_latents(rows, w.config, "z.h5"); }, "/z has 1 rows for 2 lengths");

  DecoderWeights plain = tiny_weights(0);
  check_weights(plain, "m.h5");
  expect_input_error([&] { check_latents(ok, plain.config, "z.h5"); }, "/y is given but the decoder has no actionBiases");
}

}  // namespace
}  // namespace kpe::decode
