// Decoder files and `kpe decode` as a user runs it: bad weights and latents
// files are refused with one line naming the item, and the command's output
// (floats, KP classes, a HumanML3D corpus) is PyTorch's.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sys/wait.h>

#include "engine/decode/cpu_decoder.h"
#include "engine/import/humanml3d_features.h"
#include "host/decode/decode_run.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/support/cli_support.h"
#include "tests/support/test_hdf5_support.h"

namespace kpe {
namespace {

using kpe_test::error_of;
using kpe_test::expect_mentions;
using kpe_test::TempDir;

const std::string kFixtures = KPE_DECODE_FIXTURES;
const std::string kKpFixture = kFixtures + "/d32_h4_l8_gelu_pre.h5";
const std::string kClassFixture = kFixtures + "/d128_h4_l2_relu_pre_classes.h5";
const std::string kHml3dFixture = kFixtures + "/d256_h4_l1_ff1024_gelu_post_hml3d.h5";
const std::string kRawFixture = kFixtures + "/d32_h1_l1_relu_post.h5";
const std::string kMldFixture = kFixtures + "/mld/mld_d64_h4_l5_ff128_gelu_pre.h5";
const std::string kMldHml3dFixture = kFixtures + "/mld/mld_d256_h4_l3_ff64_gelu_post_hml3d.h5";

// Runs `kpe decode ARGS`; the exit status and stderr.
std::pair<int, std::string> kpe_decode(const TempDir& dir, const std::string& args) {
  const kpe_test::CliRun run = kpe_test::run_kpe(dir, "decode " + args);
  return {run.status, run.err};
}

decode::Tensor read_array(const std::string& path, const std::string& name) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  return read_float_array(file.get(), name, path);
}

// Edits one attribute of /decoder in a copy of a fixture.
void set_attribute(const std::string& path, const std::string& name, const std::string& value) {
  Hdf5Lock lock;
  const H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
  const H5Handle group(H5Gopen2(file.get(), "decoder", H5P_DEFAULT));
  if (has_attribute(group.get(), name)) H5Adelete(group.get(), name.c_str());
  write_string_attribute(group.get(), name, value, path);
}

std::string copy_of(const TempDir& dir, const std::string& fixture) {
  const std::string path = dir.file("copy.h5");
  std::filesystem::copy_file(fixture, path, std::filesystem::copy_options::overwrite_existing);
  return path;
}

TEST(DecoderFile, ReadsAFixtureAndWritesItBack) {
  TempDir dir;
  const decode::DecoderWeights w = read_decoder_weights(kClassFixture);
  EXPECT_EQ(w.config.d_model, 128);
  EXPECT_EQ(w.config.nhead, 4);
  EXPECT_EQ(w.config.num_layers, 2);
  EXPECT_EQ(w.config.num_classes, 5);
  EXPECT_TRUE(w.config.norm_first);
  EXPECT_EQ(w.config.activation, decode::Activation::relu);
  write_decoder_weights(dir.file("w.h5"), w);
  const decode::DecoderWeights again = read_decoder_weights(dir.file("w.h5"));
  EXPECT_EQ(again.config.num_classes, 5);
  EXPECT_EQ(again.config.layer_norm_eps, w.config.layer_norm_eps);
  for (const auto& [name, t] : w.tensors) EXPECT_EQ(again.tensors.at(name).values, t.values) << name;
}

TEST(DecoderFile, ReadsAnMldFixtureAndWritesItBack) {
  TempDir dir;
  const decode::DecoderWeights w = read_decoder_weights(kMldFixture);
  EXPECT_EQ(w.config.architecture, decode::Architecture::mld);
  EXPECT_EQ(w.config.num_layers, 5);
  EXPECT_EQ(w.config.max_length, 500);
  EXPECT_TRUE(w.config.norm_first);
  write_decoder_weights(dir.file("w.h5"), w);
  const decode::DecoderWeights again = read_decoder_weights(dir.file("w.h5"));
  EXPECT_EQ(again.config.architecture, decode::Architecture::mld);
  EXPECT_EQ(again.tensors.size(), w.tensors.size());
  for (const auto& [name, t] : w.tensors) EXPECT_EQ(again.tensors.at(name).values, t.values) << name;

  auto missing = w;
  missing.tensors.erase("decoder.middle_block.multihead_attn.out_proj.bias");
  write_decoder_weights(dir.file("missing.h5"), missing);
  expect_mentions(error_of([&] { read_decoder_weights(dir.file("missing.h5")); }),
                  {dir.file("missing.h5"), "decoder.middle_block.multihead_attn.out_proj.bias", "missing"});
  auto shape = w;
  shape.tensors["decoder.norm.weight"].shape = {32, 2};
  write_decoder_weights(dir.file("shape.h5"), shape);
  expect_mentions(error_of([&] { read_decoder_weights(dir.file("shape.h5")); }),
                  {dir.file("shape.h5"), "decoder.norm.weight", "[32, 2]", "[64]"});
}

TEST(DecoderFile, RefusesMissingAndMisshapenTensorsAndUnknownAttributes) {
  TempDir dir;
  decode::DecoderWeights w = read_decoder_weights(kRawFixture);
  const std::string path = dir.file("bad.h5");

  auto missing = w;
  missing.tensors.erase("seqTransDecoder.layers.0.norm2.bias");
  write_decoder_weights(path, missing);
  expect_mentions(error_of([&] { read_decoder_weights(path); }),
                  {path, "seqTransDecoder.layers.0.norm2.bias", "missing"});

  auto shape = w;
  shape.tensors["finallayer.weight"].shape = {32, 7};
  write_decoder_weights(path, shape);
  expect_mentions(error_of([&] { read_decoder_weights(path); }), {path, "finallayer.weight", "[32, 7]", "[7, 32]"});

  auto extra = w;
  extra.tensors["seqTransDecoder.norm.weight"] = {{32}, std::vector<float>(32, 1.0f)};
  write_decoder_weights(path, extra);
  expect_mentions(error_of([&] { read_decoder_weights(path); }), {path, "seqTransDecoder.norm.weight", "not part"});

  const std::string copy = copy_of(dir, kRawFixture);
  set_attribute(copy, "dropout", "0.1");
  expect_mentions(error_of([&] { read_decoder_weights(copy); }), {copy, "unknown decoder attribute 'dropout'"});
  const std::string copy2 = copy_of(dir, kRawFixture);
  set_attribute(copy2, "activation", "silu");
  expect_mentions(error_of([&] { read_decoder_weights(copy2); }), {copy2, "activation 'silu'"});
  const std::string copy3 = copy_of(dir, kRawFixture);
  set_attribute(copy3, "architecture", "vqvae");
  expect_mentions(error_of([&] { read_decoder_weights(copy3); }), {copy3, "architecture 'vqvae'"});
  // An actor file read as mld lacks MLD's tensors.
  const std::string copy4 = copy_of(dir, kRawFixture);
  set_attribute(copy4, "architecture", "mld");
  expect_mentions(error_of([&] { read_decoder_weights(copy4); }),
                  {copy4, "decoder.middle_block.self_attn.in_proj_weight", "missing"});

  expect_mentions(error_of([&] { read_decoder_weights(dir.file("absent.h5")); }), {"absent.h5"});
}

TEST(LatentsFile, RefusesWrongWidthAndLengths) {
  TempDir dir;
  const decode::DecoderWeights w = read_decoder_weights(kRawFixture);
  const std::string path = dir.file("z.h5");
  decode::Latents l{16, std::vector<float>(32, 0.5f), {3, 4}, {}, {}};
  write_latents(path, l);
  expect_mentions(error_of([&] { read_latents(path, w.config); }), {path, "/z has 16 columns", "d_model is 32"});
  l = {32, std::vector<float>(64, 0.5f), {0, 4}, {}, {}};
  write_latents(path, l);
  expect_mentions(error_of([&] { read_latents(path, w.config); }), {path, "/lengths[0] is 0"});
  l.lengths = {3, 5001};
  write_latents(path, l);
  expect_mentions(error_of([&] { read_latents(path, w.config); }), {path, "/lengths[1] is 5001"});
  l.lengths = {3, 5000};
  write_latents(path, l);
  const decode::Latents ok = read_latents(path, w.config);
  EXPECT_EQ(ok.names, (std::vector<std::string>{"0", "1"}));
}

TEST(KpeDecode, FloatOutputIsPyTorchs) {
  TempDir dir;
  const std::string out = dir.file("out.h5");
  for (const std::string& fixture : {kRawFixture, kClassFixture, kMldFixture}) {
    const auto [status, err] = kpe_decode(dir, "--weights " + fixture + " --latents " + fixture + " -o " + out +
                                                   " --device cpu --batch 2 --threads 2 --force --quiet");
    ASSERT_EQ(status, 0) << err;
    const test::DecoderFixture f = test::load_decoder_fixture(fixture);
    EXPECT_EQ(test::first_mismatch(read_array(out, "out").values, f.expected), -1) << fixture;
    std::vector<float> offsets{0};
    for (int64_t n : f.latents.lengths) offsets.push_back(offsets.back() + n);
    EXPECT_EQ(read_array(out, "offsets").values, offsets);
    Hdf5Lock lock;
    const H5Handle file = open_hdf5_file(out).file;
    EXPECT_EQ(read_string_dataset(file.get(), "names", out, nullptr), f.latents.names);
    EXPECT_FALSE(has_link(file.get(), "kp"));
    EXPECT_EQ(read_string_attribute(file.get(), "device", out, nullptr), "cpu");
    EXPECT_EQ(read_string_attribute(file.get(), "architecture", out, nullptr), fixture == kMldFixture ? "mld" : "actor");
  }
}

TEST(KpeDecode, KpDecoderClassifiesWithTheThreshold) {
  TempDir dir;
  const std::string out = dir.file("kp.h5");
  const double threshold = 0.05;
  const auto [status, err] = kpe_decode(dir, "--weights " + kKpFixture + " --latents " + kKpFixture + " -o " + out +
                                                 " --device auto --threshold 0.05 --quiet");
  ASSERT_EQ(status, 0) << err;
  const test::DecoderFixture f = test::load_decoder_fixture(kKpFixture);
  const decode::Tensor kp = read_array(out, "kp");
  ASSERT_EQ(kp.values.size(), f.expected.size());
  int64_t decided = 0;
  for (size_t i = 0; i < kp.values.size(); ++i) {
    const double v = f.expected[i];
    if (std::abs(std::abs(v) - threshold) < 1e-3) continue;  // within the float tolerance of the threshold
    const int expected_class = v >= threshold ? 1 : v <= -threshold ? -1 : 0;
    EXPECT_EQ(kp.values[i], expected_class) << i;
    decided += expected_class != 0;
  }
  EXPECT_GT(decided, 0);
}

TEST(KpeDecode, HumanMl3dDecoderWritesACorpusOfRecoveredJoints) {
  TempDir dir;
  for (const std::string& fixture : {kHml3dFixture, kMldHml3dFixture}) {
    const std::string out = dir.file(std::filesystem::path(fixture).stem().string() + "_corpus.h5");
    const auto [status, err] = kpe_decode(dir, "--weights " + fixture + " --latents " + fixture + " -o " + out +
                                                   " --to-corpus --device cpu --threads 2 --quiet");
    ASSERT_EQ(status, 0) << err;
    // The features decoded here as kpe decodes them (same threads and
    // batch), through HumanML3D's recovery: the corpus holds those joints.
    // That the features are PyTorch's is CpuDecoderMatchesPyTorch's to show;
    // recovery integrates velocities, which would magnify 1e-4 differences.
    const test::DecoderFixture f = test::load_decoder_fixture(fixture);
    ThreadPool pool(2);
    decode::CpuDecoder decoder(f.weights, pool);
    std::vector<float> features(f.expected.size());
    decoder.decode({f.latents.z, f.latents.lengths, f.latents.labels}, features.data());
    ASSERT_EQ(test::first_mismatch(features, f.expected), -1) << fixture;
    const decode::Tensor joints = read_array(out, "joints");
    ASSERT_EQ(joints.shape, (std::vector<int64_t>{static_cast<int64_t>(f.expected.size() / 263), 22, 3}));
    int64_t row = 0;
    for (int64_t s = 0; s < f.latents.count(); ++s) {
      const int64_t n = f.latents.lengths[s];
      const std::vector<float> recovered = recover_from_ric(features.data() + row * 263, n, 263);
      for (size_t i = 0; i < recovered.size(); ++i)
        ASSERT_NEAR(joints.values[row * 66 + i], recovered[i], 1e-5 * (1 + std::abs(recovered[i])))
            << fixture << " " << s << " " << i;
      row += n;
    }
    Hdf5Lock lock;
    const H5Handle file = open_hdf5_file(out).file;
    EXPECT_EQ(read_string_attribute(file.get(), "skeleton", out, nullptr), "humanml3d");
    EXPECT_EQ(read_string_attribute(file.get(), "up_axis", out, nullptr), "y");
    EXPECT_EQ(read_number_attribute(file.get(), "fps", out), 20.0);
  }
}

// A float32 [n] .npy file, as numpy.save writes it.
void write_npy(const std::string& path, const std::vector<float>& values) {
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': (" + std::to_string(values.size()) + ",), }";
  header.append(63 - (10 + header.size()) % 64, ' ');
  header += '\n';
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const uint16_t size = static_cast<uint16_t>(header.size());
  out.write(reinterpret_cast<const char*>(&size), 2);
  out << header;
  out.write(reinterpret_cast<const char*>(values.data()), sizeof(float) * values.size());
}

TEST(KpeDecode, MeanAndStdUndoTheNormalisationBeforeRecovery) {
  TempDir dir;
  std::vector<float> mean(263), std_dev(263);
  for (int c = 0; c < 263; ++c) {
    mean[c] = 0.01f * (c % 7) - 0.02f;
    std_dev[c] = 0.5f + 0.01f * (c % 5);
  }
  write_npy(dir.file("mean.npy"), mean);
  write_npy(dir.file("std.npy"), std_dev);
  const std::string out = dir.file("corpus.h5");
  const auto [status, err] =
      kpe_decode(dir, "--weights " + kHml3dFixture + " --latents " + kHml3dFixture + " -o " + out +
                          " --to-corpus --mean " + dir.file("mean.npy") + " --std " + dir.file("std.npy") +
                          " --device cpu --threads 2 --quiet");
  ASSERT_EQ(status, 0) << err;
  const test::DecoderFixture f = test::load_decoder_fixture(kHml3dFixture);
  ThreadPool pool(2);
  decode::CpuDecoder decoder(f.weights, pool);
  std::vector<float> features(f.expected.size());
  decoder.decode({f.latents.z, f.latents.lengths, f.latents.labels}, features.data());
  // Denormalised by hand: d * std + mean per column.
  for (size_t i = 0; i < features.size(); ++i) features[i] = features[i] * std_dev[i % 263] + mean[i % 263];
  const decode::Tensor joints = read_array(out, "joints");
  const int64_t n = f.latents.lengths[0];
  const std::vector<float> recovered = recover_from_ric(features.data(), n, 263);
  for (size_t i = 0; i < recovered.size(); ++i)
    ASSERT_NEAR(joints.values[i], recovered[i], 1e-5 * (1 + std::abs(recovered[i]))) << i;
}

TEST(KpeDecode, BadInputAndExistingOutputLeaveNoFile) {
  TempDir dir;
  const std::string out = dir.file("out.h5");
  // Latents of the wrong width: the hml3d fixture's z (256) for a 32-wide decoder.
  auto [status, err] = kpe_decode(dir, "--weights " + kRawFixture + " --latents " + kHml3dFixture + " -o " + out);
  EXPECT_EQ(status, 1);
  expect_mentions(err, {kHml3dFixture, "/z has 256 columns", "d_model is 32"});
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(dir.entries().size(), 0u);

  std::tie(status, err) = kpe_decode(dir, "--weights " + kRawFixture + " --latents " + kRawFixture + " -o " + out +
                                              " --to-corpus");
  EXPECT_EQ(status, 1);
  expect_mentions(err, {"--to-corpus needs a humanml3d decoder"});
  std::tie(status, err) = kpe_decode(dir, "--weights " + kRawFixture + " --latents " + kRawFixture + " -o " + out +
                                              " --threshold 0.1");
  EXPECT_EQ(status, 1);
  expect_mentions(err, {"--threshold applies to KP decoders"});

  std::tie(status, err) = kpe_decode(dir, "--weights " + kRawFixture + " --latents " + kRawFixture + " -o " + out +
                                              " --device gpu");
  EXPECT_EQ(status, 1);
  expect_mentions(err, {"unknown device 'gpu'"});
  EXPECT_FALSE(std::filesystem::exists(out));

  kpe_test::write_text_file(out, "keep");
  std::tie(status, err) = kpe_decode(dir, "--weights " + kRawFixture + " --latents " + kRawFixture + " -o " + out);
  EXPECT_EQ(status, 1);
  expect_mentions(err, {out, "exists"});
  EXPECT_EQ(kpe_test::read_file_bytes(out), "keep");
}

}  // namespace
}  // namespace kpe
