// The files of `kpe encode` but the features (test_features_file.cpp):
// encoder weights (/encoder, beside /decoder in a VAE file), every fixture
// as weights and features, and the output that `kpe decode --latents`
// reads. Each refusal is one InputError naming the file and the item.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "engine/decode/decoder_config.h"
#include "host/decode/decoder_file.h"
#include "host/decode/latents_file.h"
#include "host/encode/encode_output.h"
#include "host/encode/encoder_file.h"
#include "host/encode/features_file.h"
#include "tests/engine/encode/tiny_encoders.h"
#include "tests/host/encode/features_support.h"
#include "tests/support/error_message.h"
#include "tests/support/temp_dir.h"

namespace kpe {
namespace {

using encode::Architecture;
using encode::EncoderWeights;
using kpe_test::message_of;
using kpe_test::TempDir;
using test::tiny_encoder;

// `path` and `weights` with one edit of the /encoder group.
void edit_group(const std::string& path, const std::function<void(hid_t)>& edit) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  const H5Handle group(H5Gopen2(file.get(), "encoder", H5P_DEFAULT));
  edit(group.get());
}

std::string refusal(const std::string& path) {
  return message_of<InputError>([&] { read_encoder_weights(path); });
}

TEST(EncoderFile, EveryArchitectureRoundTrips) {
  TempDir dir;
  for (Architecture a : {Architecture::temos, Architecture::tmr, Architecture::actor, Architecture::mld}) {
    EncoderWeights w = tiny_encoder(a, 4, 11);
    w.config.norm_first = true;
    w.config.activation = decode::Activation::relu;
    w.config.layer_norm_eps = 1e-6f;
    w.config.input = encode::InputKind::kp;
    const std::string path = dir.file(std::string(encode::architecture_name(a)) + ".h5");
    write_encoder_weights(path, w);
    const EncoderWeights r = read_encoder_weights(path);
    EXPECT_EQ(r.config.architecture, a);
    EXPECT_EQ(r.config.d_model, 4);
    EXPECT_EQ(r.config.num_layers, w.config.num_layers);
    EXPECT_EQ(r.config.input_dim, 5);
    EXPECT_TRUE(r.config.norm_first);
    EXPECT_EQ(r.config.activation, decode::Activation::relu);
    EXPECT_EQ(r.config.layer_norm_eps, 1e-6f);
    EXPECT_EQ(r.config.input, encode::InputKind::kp);
    EXPECT_EQ(r.config.num_classes, a == Architecture::actor ? 4 : 0);
    EXPECT_EQ(r.config.max_length, a == Architecture::mld ? 11 : 5000);
    ASSERT_EQ(r.tensors.size(), w.tensors.size());
    for (const auto& [name, t] : w.tensors) {
      EXPECT_EQ(r.tensors.at(name).shape, t.shape) << name;
      EXPECT_EQ(r.tensors.at(name).values, t.values) << name;
    }
  }
}

TEST(EncoderFile, AVaeFileHoldsBothParts) {
  TempDir dir;
  const std::string path = dir.file("vae.h5");
  decode::DecoderWeights decoder;
  decoder.config = {.d_model = 4, .nhead = 2, .num_layers = 1, .dim_feedforward = 6, .output_dim = 5};
  for (const auto& [name, shape] : decode::required_tensors(decoder.config)) {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    decoder.tensors[name] = {shape, std::vector<float>(n, 0.125f)};
  }
  write_decoder_weights(path, decoder);
  write_encoder_weights(path, tiny_encoder(Architecture::temos), /*append=*/true);
  EXPECT_EQ(read_decoder_weights(path).config.output_dim, 5);
  EXPECT_EQ(read_encoder_weights(path).config.input_dim, 5);
  // A decoder's file is no encoder's.
  const std::string decoder_only = dir.file("decoder.h5");
  write_decoder_weights(decoder_only, decoder);
  EXPECT_EQ(refusal(decoder_only), decoder_only + ": missing group /encoder (not a weights file)");
}

TEST(EncoderFile, RefusesBadAttributesNamingThem) {
  TempDir dir;
  const std::string path = dir.file("w.h5");
  const auto fresh = [&] { write_encoder_weights(path, tiny_encoder(Architecture::temos)); };
  fresh();
  edit_group(path, [](hid_t g) { H5Adelete(g, "nhead"); });
  EXPECT_EQ(refusal(path), path + ": encoder attribute nhead is missing");
  fresh();
  edit_group(path, [&](hid_t g) { write_double_attribute(g, "dropout", 0.1, path); });
  EXPECT_EQ(refusal(path), path + ": unknown encoder attribute 'dropout'");
  fresh();
  edit_group(path, [&](hid_t g) {
    H5Adelete(g, "architecture");
    write_string_attribute(g, "architecture", "bert", path);
  });
  EXPECT_EQ(refusal(path), path + ": encoder architecture 'bert' is not temos, tmr, actor or mld");
  fresh();
  edit_group(path, [&](hid_t g) {
    H5Adelete(g, "input_kind");
    write_string_attribute(g, "input_kind", "smpl", path);
  });
  EXPECT_EQ(refusal(path), path + ": encoder attribute input_kind 'smpl' is not kp, humanml3d or raw");
  fresh();
  edit_group(path, [&](hid_t g) {
    H5Adelete(g, "activation");
    write_string_attribute(g, "activation", "tanh", path);
  });
  EXPECT_EQ(refusal(path), path + ": encoder attribute activation 'tanh' is not gelu or relu");
  fresh();
  edit_group(path, [&](hid_t g) {
    H5Adelete(g, "norm_first");
    write_double_attribute(g, "norm_first", 2, path);
  });
  EXPECT_EQ(refusal(path), path + ": encoder attribute norm_first is 2, not 0 or 1");
  fresh();
  edit_group(path, [&](hid_t g) {
    H5Adelete(g, "d_model");
    write_double_attribute(g, "d_model", 4.5, path);
  });
  EXPECT_EQ(refusal(path), path + ": encoder attribute d_model is not an integer");
  // Without architecture and input_kind: temos reading raw rows.
  fresh();
  edit_group(path, [](hid_t g) {
    H5Adelete(g, "architecture");
    H5Adelete(g, "input_kind");
  });
  const EncoderWeights defaults = read_encoder_weights(path);
  EXPECT_EQ(defaults.config.architecture, Architecture::temos);
  EXPECT_EQ(defaults.config.input, encode::InputKind::raw);
}

TEST(EncoderFile, NamesEachMissingMisshapenUnknownOrNonFiniteTensor) {
  TempDir dir;
  const std::string path = dir.file("w.h5");
  EncoderWeights w = tiny_encoder(Architecture::temos);
  w.tensors.erase("seqTransEncoder.layers.0.norm1.bias");
  write_encoder_weights(path, w);
  EXPECT_EQ(refusal(path), path + ": encoder tensor seqTransEncoder.layers.0.norm1.bias is missing");

  w = tiny_encoder(Architecture::temos);
  w.tensors["skel_embedding.weight"].shape = {5, 4};
  write_encoder_weights(path, w);
  EXPECT_EQ(refusal(path),
            path + ": encoder tensor skel_embedding.weight has shape [5, 4], expected [4, 5] from the attributes");

  w = tiny_encoder(Architecture::temos);
  w.tensors["emb_token"] = {{4}, std::vector<float>(4, 1.0f)};
  write_encoder_weights(path, w);
  EXPECT_EQ(refusal(path), path + ": encoder tensor emb_token is not part of this encoder");

  w = tiny_encoder(Architecture::temos);
  w.tensors["logvar_token"].values[3] = INFINITY;
  write_encoder_weights(path, w);
  EXPECT_EQ(refusal(path), path + ": encoder tensor logvar_token has a non-finite value");

  // A tensor declaring a billion values in a few hundred bytes: refused on
  // its shape, before any value is read.
  write_encoder_weights(path, tiny_encoder(Architecture::temos));
  edit_group(path, [](hid_t g) {
    H5Ldelete(g, "mu_token", H5P_DEFAULT);
    const hsize_t dims[1] = {1000000000}, chunk[1] = {4096};
    const H5Handle space(H5Screate_simple(1, dims, nullptr));
    const H5Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
    H5Pset_chunk(dcpl.get(), 1, chunk);
    H5Pset_deflate(dcpl.get(), 6);
    H5Handle(H5Dcreate2(g, "mu_token", H5T_IEEE_F32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT));
  });
  EXPECT_EQ(refusal(path), path + ": encoder tensor mu_token has shape [1000000000], expected [4] from the attributes");
}

// Every PyTorch fixture reads as weights and as features, with what its
// class fixes: actor's classes from mu_token, no logvar for the TMR that is
// not a VAE, mld's table rows.
TEST(EncoderFile, EveryFixtureReads) {
  int fixtures = 0;
  for (const auto& entry : std::filesystem::directory_iterator(KPE_ENCODE_FIXTURES)) {
    if (entry.path().extension() != ".h5") continue;
    ++fixtures;
    const std::string path = entry.path().string();
    const EncoderWeights w = read_encoder_weights(path);
    const encode::EncoderConfig& c = w.config;
    const FeaturesFile features(path, c);
    const decode::Tensor mu = test::file_array(path, "expected_mu");
    const decode::Tensor logvar = test::file_array(path, "expected_logvar");
    EXPECT_EQ(mu.shape, (std::vector<int64_t>{features.count(), c.d_model})) << path;
    EXPECT_EQ(!logvar.shape.empty(), c.has_logvar) << path;
    EXPECT_EQ(c.num_classes > 0, c.architecture == Architecture::actor) << path;
    EXPECT_EQ(features.has_labels(), c.architecture == Architecture::actor) << path;
    if (c.architecture == Architecture::mld) EXPECT_GT(c.max_length, 300) << path;
    EXPECT_EQ(features.read_sequences(0, features.count()), test::file_array(path, "x").values) << path;
  }
  EXPECT_GE(fixtures, 9);
}

// --- Output ---

TEST(EncodeOutput, IsALatentsFileOfMu) {
  TempDir dir;
  const std::string path = dir.file("z.h5");
  const std::vector<float> mu{1, 2, 3, 4, 5, 6, 7, 8}, logvar{-1, -2, -3, -4, -5, -6, -7, -8};
  const std::vector<int64_t> lengths{3, 9};
  const std::vector<std::string> names{"a", "b"};
  const std::vector<int64_t> labels{1, 0};
  {
    EncodeOutputFile out(path, path, 2, 4, true);
    out.write_rows(0, 1, std::span(mu).first(4), std::span(logvar).first(4));
    out.write_rows(1, 1, std::span(mu).last(4), std::span(logvar).last(4));
    out.finish(lengths, names, labels, {"cpu", "temos", "raw", "w.h5", "x.h5"});
  }
  decode::DecoderConfig decoder{.d_model = 4, .nhead = 2, .num_layers = 1, .dim_feedforward = 6, .output_dim = 5,
                                .num_classes = 2};
  const decode::Latents latents = read_latents(path, decoder);
  EXPECT_EQ(latents.z, mu);
  EXPECT_EQ(latents.lengths, lengths);
  EXPECT_EQ(latents.names, names);
  EXPECT_EQ(latents.labels, labels);
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  EXPECT_EQ(read_float_array(file.get(), "mu", path).values, mu);
  EXPECT_EQ(read_float_array(file.get(), "logvar", path).values, logvar);
  EXPECT_EQ(read_string_attribute(file.get(), "architecture", path, nullptr), "temos");
  EXPECT_EQ(read_string_attribute(file.get(), "features", path, nullptr), "x.h5");
}

TEST(EncodeOutput, WithoutLogvarOrLabels) {
  TempDir dir;
  const std::string path = dir.file("z.h5");
  const std::vector<float> mu{1, 2, 3, 4};
  {
    EncodeOutputFile out(path, path, 1, 4, false);
    out.write_rows(0, 1, mu, {});
    out.finish(std::vector<int64_t>{2}, std::vector<std::string>{"a"}, {}, {"cpu", "tmr", "raw", "w.h5", "x.h5"});
  }
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  EXPECT_TRUE(has_link(file.get(), "z"));
  EXPECT_FALSE(has_link(file.get(), "logvar"));
  EXPECT_FALSE(has_link(file.get(), "y"));
}

}  // namespace
}  // namespace kpe
