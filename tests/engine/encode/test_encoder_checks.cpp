// The encoder's checks of its config, weights and inputs: every rule of
// encoder_config.h, encoder_weights.h and encoder.h, with the item it names.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "engine/base/error.h"
#include "engine/encode/encoder.h"
#include "engine/encode/encoder_weights.h"
#include "tests/engine/encode/tiny_encoders.h"
#include "tests/support/error_message.h"

namespace kpe::encode {
namespace {

using test::tiny_encoder;

// The InputError `f` throws holds `fragment`.
void expect_input_error(const std::function<void()>& f, const std::string& fragment) {
  const std::string message = kpe_test::message_of<InputError>(f);
  EXPECT_NE(message.find(fragment), std::string::npos) << message;
}

constexpr Architecture kAll[] = {Architecture::temos, Architecture::tmr, Architecture::actor, Architecture::mld};

TEST(EncoderNames, ArchitectureNamesRoundTripAndUnknownOnesAreListed) {
  for (Architecture a : kAll) EXPECT_EQ(architecture_from_name(architecture_name(a), "w.h5"), a);
  expect_input_error([] { architecture_from_name("bert", "w.h5"); },
                     "w.h5: encoder architecture 'bert' is not temos, tmr, actor or mld");
}

TEST(EncoderNames, LayerPrefixesFollowTheReferenceModules) {
  EncoderConfig temos = tiny_encoder(Architecture::temos).config;
  EXPECT_EQ(layer_prefix(temos, 0), "seqTransEncoder.layers.0.");
  EncoderConfig mld = tiny_encoder(Architecture::mld).config;
  mld.num_layers = 5;
  EXPECT_EQ(layer_prefix(mld, 0), "encoder.input_blocks.0.");
  EXPECT_EQ(layer_prefix(mld, 1), "encoder.input_blocks.1.");
  EXPECT_EQ(layer_prefix(mld, 2), "encoder.middle_block.");
  EXPECT_EQ(layer_prefix(mld, 3), "encoder.output_blocks.0.");
  EXPECT_EQ(layer_prefix(mld, 4), "encoder.output_blocks.1.");
}

TEST(EncoderConfig, RefusesEachBadAttribute) {
  const EncoderConfig ok = tiny_encoder(Architecture::temos).config;
  check_config(ok, "w.h5");
  auto refused = [&](const std::function<void(EncoderConfig&)>& edit, const std::string& fragment) {
    EncoderConfig c = ok;
    edit(c);
    expect_input_error([&] { check_config(c, "w.h5"); }, fragment);
  };
  refused([](EncoderConfig& c) { c.d_model = 0; }, "w.h5: encoder attribute d_model is 0, not a positive integer");
  refused([](EncoderConfig& c) { c.nhead = -1; }, "encoder attribute nhead is -1");
  refused([](EncoderConfig& c) { c.num_layers = 0; }, "encoder attribute num_layers is 0");
  refused([](EncoderConfig& c) { c.dim_feedforward = 0; }, "encoder attribute dim_feedforward is 0");
  refused([](EncoderConfig& c) { c.input_dim = 0; }, "encoder attribute input_dim is 0");
  refused([](EncoderConfig& c) { c.nhead = 3; }, "encoder attribute nhead 3 does not divide d_model 4");
  refused([](EncoderConfig& c) { c.layer_norm_eps = 0; }, "encoder attribute layer_norm_eps is not a positive number");
  refused([](EncoderConfig& c) { c.layer_norm_eps = std::nanf(""); }, "layer_norm_eps is not a positive number");
  refused([](EncoderConfig& c) { c.activation = decode::Activation::none; }, "activation must be gelu or relu");
  refused([](EncoderConfig& c) { c.input = InputKind::humanml3d; },
          "encoder input_kind humanml3d needs input_dim 263, not 5");
}

TEST(EncoderWeights, EveryArchitectureAcceptsItsOwnTensors) {
  for (Architecture a : kAll) {
    EncoderWeights w = tiny_encoder(a);
    check_weights(w, "w.h5");
    EXPECT_EQ(w.config.has_logvar, true) << architecture_name(a);
    EXPECT_EQ(w.config.num_classes, a == Architecture::actor ? 3 : 0) << architecture_name(a);
    EXPECT_EQ(w.config.max_length, a == Architecture::mld ? 12 : 5000) << architecture_name(a);
  }
}

TEST(EncoderWeights, RefusesMissingMisshapenUnknownAndNonFiniteTensors) {
  const std::string linear1 = "seqTransEncoder.layers.0.linear1.weight";
  EncoderWeights missing = tiny_encoder(Architecture::temos);
  missing.tensors.erase(linear1);
  expect_input_error([&] { check_weights(missing, "w.h5"); }, "w.h5: encoder tensor " + linear1 + " is missing");
  EncoderWeights no_logvar = tiny_encoder(Architecture::temos);  // only a TMR may lack it
  no_logvar.tensors.erase("logvar_token");
  expect_input_error([&] { check_weights(no_logvar, "w.h5"); }, "encoder tensor logvar_token is missing");

  EncoderWeights shape = tiny_encoder(Architecture::temos);
  shape.tensors["skel_embedding.weight"].shape = {5, 4};
  expect_input_error([&] { check_weights(shape, "w.h5"); },
                     "encoder tensor skel_embedding.weight has shape [5, 4], expected [4, 5] from the attributes");

  EncoderWeights unknown = tiny_encoder(Architecture::temos);
  unknown.tensors["seqTransEncoder.layers.1.linear1.weight"] = {{6, 4}, std::vector<float>(24)};
  expect_input_error([&] { check_weights(unknown, "w.h5"); },
                     "encoder tensor seqTransEncoder.layers.1.linear1.weight is not part of this encoder");
  EncoderWeights decoder_layer = tiny_encoder(Architecture::temos);  // an encoder layer has no cross-attention
  decoder_layer.tensors["seqTransEncoder.layers.0.norm3.weight"] = {{4}, std::vector<float>(4)};
  expect_input_error([&] { check_weights(decoder_layer, "w.h5"); }, "norm3.weight is not part of this encoder");

  EncoderWeights nan = tiny_encoder(Architecture::temos);
  nan.tensors["mu_token"].values[2] = std::nanf("");
  expect_input_error([&] { check_weights(nan, "w.h5"); }, "w.h5: encoder tensor mu_token has a non-finite value");
  EncoderWeights inf = tiny_encoder(Architecture::temos);
  inf.tensors["seqTransEncoder.layers.0.norm2.bias"].values[0] = INFINITY;
  expect_input_error([&] { check_weights(inf, "w.h5"); }, "norm2.bias has a non-finite value");
  EncoderWeights short_values = tiny_encoder(Architecture::temos);
  short_values.tensors["skel_embedding.bias"].values.pop_back();
  expect_input_error([&] { check_weights(short_values, "w.h5"); }, "skel_embedding.bias holds 3 values for shape [4]");
}

TEST(EncoderWeights, ShapeCheckAloneReadsNoValues) {
  EncoderWeights declared = tiny_encoder(Architecture::actor);
  for (auto& [name, tensor] : declared.tensors) tensor.values.clear();
  check_tensor_shapes(declared, "w.h5");
  EXPECT_EQ(declared.config.num_classes, 3);
  expect_input_error([&] { check_weights(declared, "w.h5"); }, "holds 0 values");
}

TEST(EncoderWeights, ActorReadsItsClassesFromMuToken) {
  EncoderWeights w = tiny_encoder(Architecture::actor, 7);
  w.config.num_classes = 1;  // the rows of mu_token, not the config, set it
  check_weights(w, "w.h5");
  EXPECT_EQ(w.config.num_classes, 7);

  EncoderWeights flat = tiny_encoder(Architecture::actor);
  flat.tensors["mu_token"].shape = {12};
  expect_input_error([&] { check_weights(flat, "w.h5"); }, "encoder tensor mu_token has shape [12], expected [classes, 4]");
  EncoderWeights sigma = tiny_encoder(Architecture::actor, 3);
  sigma.tensors["logvar_token"] = {{2, 4}, std::vector<float>(8)};
  expect_input_error([&] { check_weights(sigma, "w.h5"); }, "logvar_token has shape [2, 4], expected [3, 4]");
  EncoderWeights none = tiny_encoder(Architecture::actor);
  none.tensors.erase("mu_token");
  expect_input_error([&] { check_weights(none, "w.h5"); }, "encoder tensor mu_token is missing");
}

TEST(EncoderWeights, TmrWithoutLogvarTokenGivesMuOnly) {
  EncoderWeights w = tiny_encoder(Architecture::tmr);
  w.tensors.erase("logvar_token");
  check_weights(w, "w.h5");
  EXPECT_FALSE(w.config.has_logvar);
  EXPECT_EQ(distribution_tokens(w.config), 1);
  EXPECT_EQ(max_frames(w.config), 4999);
  EncoderWeights vae = tiny_encoder(Architecture::tmr);
  vae.config.has_logvar = false;  // the tensors, not the config, decide
  check_weights(vae, "w.h5");
  EXPECT_TRUE(vae.config.has_logvar);
  EXPECT_EQ(max_frames(vae.config), 4998);
}

TEST(EncoderWeights, MldReadsMaxLengthFromItsTableAndNeedsAnOddStack) {
  EncoderWeights w = tiny_encoder(Architecture::mld, 0, 9);
  w.config.max_length = 5000;
  check_weights(w, "mld.h5");
  EXPECT_EQ(w.config.max_length, 9);
  EXPECT_EQ(max_frames(w.config), 7);
  EXPECT_EQ(w.tensors.count("encoder.middle_block.self_attn.in_proj_weight"), 1u);
  EXPECT_EQ(w.tensors.at("encoder.linear_blocks.0.weight").shape, (std::vector<int64_t>{4, 8}));
  EXPECT_EQ(w.tensors.at("global_motion_token").shape, (std::vector<int64_t>{2, 4}));
  EXPECT_EQ(w.tensors.count("mu_token"), 0u);

  EncoderWeights even = tiny_encoder(Architecture::mld);
  even.config.num_layers = 4;
  expect_input_error([&] { check_weights(even, "mld.h5"); },
                     "encoder attribute num_layers is 4, but an mld encoder needs an odd number");
  EncoderWeights table = tiny_encoder(Architecture::mld);
  table.tensors["query_pos_encoder.pe"].shape = {12, 4};
  expect_input_error([&] { check_weights(table, "mld.h5"); },
                     "query_pos_encoder.pe has shape [12, 4], expected [12, 1, 4]");
  EncoderWeights tiny_table = tiny_encoder(Architecture::mld, 0, 2);
  expect_input_error([&] { check_weights(tiny_table, "mld.h5"); },
                     "query_pos_encoder.pe has 2 rows, too few for the 2 distribution tokens and a frame");
  EncoderWeights norm = tiny_encoder(Architecture::mld);
  norm.tensors.erase("encoder.norm.bias");
  expect_input_error([&] { check_weights(norm, "mld.h5"); }, "encoder tensor encoder.norm.bias is missing");
  EncoderWeights temos_token = tiny_encoder(Architecture::mld);
  temos_token.tensors["mu_token"] = {{4}, std::vector<float>(4)};
  expect_input_error([&] { check_weights(temos_token, "mld.h5"); }, "mu_token is not part of this encoder");
}

TEST(EncoderWeights, DataOfAMissingTensorIsAnError) {
  EncoderWeights w = tiny_encoder(Architecture::temos);
  check_weights(w, "w.h5");
  EXPECT_EQ(w.data("mu_token"), w.tensors.at("mu_token").values.data());
  EXPECT_THROW(w.data("nothing"), Error);
}

// A two-sequence batch (3 and 1 frames) of input_dim 5.
struct Inputs {
  std::vector<float> x = std::vector<float>(20, 0.5f);
  std::vector<int64_t> offsets{0, 3, 4};
  std::vector<int64_t> labels;
  EncodeBatch batch() const { return {x, offsets, labels}; }
};

TEST(CheckInputs, AcceptsPackedSequencesAndRefusesEachBadInput) {
  EncoderWeights w = tiny_encoder(Architecture::temos);
  check_weights(w, "w.h5");
  const EncoderConfig& c = w.config;
  check_inputs(Inputs{}.batch(), c, "x.h5");
  check_inputs(EncodeBatch{{}, std::vector<int64_t>{0}, {}}, c, "x.h5");  // no sequences

  Inputs empty;
  empty.offsets.clear();
  expect_input_error([&] { check_inputs(empty.batch(), c, "x.h5"); }, "x.h5: /offsets must start at 0");
  Inputs late;
  late.offsets = {1, 3, 4};
  expect_input_error([&] { check_inputs(late.batch(), c, "x.h5"); }, "/offsets must start at 0");
  Inputs decreasing;
  decreasing.offsets = {0, 3, 2};
  expect_input_error([&] { check_inputs(decreasing.batch(), c, "x.h5"); }, "x.h5: sequence 1 has 0 frames");
  Inputs repeated;
  repeated.offsets = {0, 0, 4};
  expect_input_error([&] { check_inputs(repeated.batch(), c, "x.h5"); }, "sequence 0 has 0 frames");
  Inputs wide;
  wide.x.resize(24);
  expect_input_error([&] { check_inputs(wide.batch(), c, "x.h5"); },
                     "x.h5: /x holds 24 values, but /offsets ends at 4 rows of 5 (the encoder's input_dim)");
  Inputs nan;
  nan.x[17] = std::nanf("");
  expect_input_error([&] { check_inputs(nan.batch(), c, "x.h5"); }, "x.h5: /x row 3 column 2 is not a finite number");
  Inputs labelled;
  labelled.labels = {0, 1};
  expect_input_error([&] { check_inputs(labelled.batch(), c, "x.h5"); }, "/labels is given but the encoder is not class-conditional");
}

TEST(CheckInputs, LengthsStopAtThePositionalTable) {
  EncoderWeights w = tiny_encoder(Architecture::mld, 0, 6);  // 4 frames after the two tokens
  check_weights(w, "w.h5");
  Inputs four;
  four.offsets = {0, 4};
  check_inputs(four.batch(), w.config, "x.h5");
  Inputs five;
  five.x.resize(25, 0.5f);
  five.offsets = {0, 5};
  expect_input_error([&] { check_inputs(five.batch(), w.config, "x.h5"); },
                     "x.h5: sequence 0 has 5 frames (/offsets[0] 0 to 5), outside 1..4");
  EncoderWeights temos = tiny_encoder(Architecture::temos);
  check_weights(temos, "w.h5");
  Inputs huge;
  huge.offsets = {0, 4999};
  expect_input_error([&] { check_inputs(huge.batch(), temos.config, "x.h5"); }, "outside 1..4998");
}

TEST(CheckInputs, SequencesAreNamedWhenNamesAreGiven) {
  EncoderWeights w = tiny_encoder(Architecture::mld, 0, 6);
  check_weights(w, "w.h5");
  const std::vector<int64_t> offsets{0, 4, 9};
  const std::vector<std::string> names{"walk", "run\n"};
  expect_input_error([&] { check_sequences(offsets, {}, w.config, "x.h5", names); },
                     "x.h5: sequence 'run\\n' has 5 frames (/offsets[1] 4 to 9), outside 1..4");
  expect_input_error([&] { check_sequences(offsets, {}, w.config, "x.h5"); }, "x.h5: sequence 1 has 5 frames");
}

TEST(CheckInputs, ActorNeedsALabelPerSequenceInRange) {
  EncoderWeights w = tiny_encoder(Architecture::actor, 3);
  check_weights(w, "w.h5");
  Inputs ok;
  ok.labels = {2, 0};
  check_inputs(ok.batch(), w.config, "x.h5");
  expect_input_error([&] { check_inputs(Inputs{}.batch(), w.config, "x.h5"); },
                     "x.h5: the encoder is class-conditional (actor, 3 classes) and needs /labels, one per sequence; "
                     "none are given");
  Inputs one;
  one.labels = {1};
  expect_input_error([&] { check_inputs(one.batch(), w.config, "x.h5"); }, "1 are given for 2");
  Inputs high;
  high.labels = {0, 3};
  expect_input_error([&] { check_inputs(high.batch(), w.config, "x.h5"); }, "x.h5: /labels[1] is 3, outside 0..2");
  Inputs negative;
  negative.labels = {-1, 0};
  expect_input_error([&] { check_inputs(negative.batch(), w.config, "x.h5"); }, "/labels[0] is -1, outside 0..2");
}

}  // namespace
}  // namespace kpe::encode
