// The Vulkan encoder (host/encode/vulkan_encoder.h) against the projects'
// own classes (tests/data/encode, within 1e-4), against the CPU encoder on
// random weights of every architecture, through the VAE fixtures' decoders
// (the reconstruction of mu), and against itself: a batch split over many
// submissions gives exactly what each sequence gives alone.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/encode/cpu_encoder.h"
#include "engine/encode/encoder_weights.h"
#include "host/decode/decoder_file.h"
#include "host/decode/vulkan_decoder.h"
#include "host/encode/vulkan_encoder.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/engine/encode/encoder_fixtures.h"
#include "tests/support/vulkan_test_support.h"

namespace {

using kpe::encode::EncodeBatch;
using kpe::encode::EncoderWeights;
using kpe::encode::VulkanEncoder;
using kpe::test::first_mismatch;
using kpe::test::load_encoder_fixture;
namespace vk = kpe::vk;

struct Encoded {
  std::vector<float> mu, logvar;
};

Encoded encode_with(kpe::encode::Encoder& encoder, const EncodeBatch& batch) {
  const int64_t d = encoder.config().d_model;
  Encoded e{std::vector<float>(batch.count() * d), {}};
  if (encoder.config().has_logvar) e.logvar.resize(batch.count() * d);
  encoder.encode(batch, e.mu.data(), e.logvar.empty() ? nullptr : e.logvar.data());
  return e;
}

class PyTorchEncoderFixture : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { KPE_REQUIRE_VULKAN(); }
};

TEST_P(PyTorchEncoderFixture, VulkanEncoderMatchesPyTorch) {
  const kpe::test::EncoderFixture f = load_encoder_fixture(GetParam());
  VulkanEncoder encoder(vk::testing::test_context(), f.weights);
  const Encoded e = encode_with(encoder, f.batch());
  EXPECT_EQ(first_mismatch(e.mu, f.expected_mu), -1) << f.path;
  EXPECT_EQ(first_mismatch(e.logvar, f.expected_logvar), -1) << f.path;
  EXPECT_EQ(f.weights.config.has_logvar, !f.expected_logvar.empty()) << f.path;
  EXPECT_EQ(encoder.last_times().submissions, 1);
}

std::string fixture_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(EncoderFixtures, PyTorchEncoderFixture,
                         ::testing::ValuesIn(kpe::test::encoder_fixture_paths()), fixture_name);

using VulkanEncoderTest = vk::testing::VulkanTest;

// The VAE fixtures (a /decoder beside the /encoder): encoding, then
// decoding mu, both on the device, gives the PyTorch VAE's reconstruction.
TEST_F(VulkanEncoderTest, EncodeThenDecodeEqualsTheVaeReconstruction) {
  int vaes = 0;
  for (const std::string& path : kpe::test::encoder_fixture_paths()) {
    std::vector<float> expected;
    {
      kpe::Hdf5Lock lock;
      const kpe::H5Handle file = kpe::open_hdf5_file(path).file;
      if (!kpe::has_link(file.get(), "decoder")) continue;
      expected = kpe::read_float_array(file.get(), "expected_reconstruction", path).values;
    }
    ++vaes;
    const kpe::test::EncoderFixture f = load_encoder_fixture(path);
    const kpe::decode::DecoderWeights decoder_weights = kpe::read_decoder_weights(path);
    VulkanEncoder encoder(context(), f.weights);
    const Encoded e = encode_with(encoder, f.batch());
    std::vector<int64_t> lengths;
    for (int64_t s = 0; s < f.count(); ++s) lengths.push_back(f.offsets[s + 1] - f.offsets[s]);
    kpe::decode::VulkanDecoder decoder(context(), decoder_weights);
    std::vector<float> out(expected.size());
    decoder.decode({e.mu, lengths, f.labels}, out.data());
    EXPECT_EQ(first_mismatch(out, expected), -1) << path;
  }
  EXPECT_GE(vaes, 2);
}

// An encoder of `architecture` with odd sizes and random weights off their
// initialisation: matrices on PyTorch's 1/sqrt(in) scale, biases and tokens
// in +-0.5, LayerNorm gains in 0.5..1.5.
EncoderWeights random_encoder(kpe::encode::Architecture architecture, bool norm_first, bool has_logvar,
                              kpe::decode::Activation activation, uint32_t seed) {
  EncoderWeights w;
  kpe::encode::EncoderConfig& c = w.config;
  c.architecture = architecture;
  c.d_model = 48;
  c.nhead = 3;
  c.num_layers = architecture == kpe::encode::Architecture::mld ? 3 : 2;
  c.dim_feedforward = 70;
  c.input_dim = 11;
  c.activation = activation;
  c.norm_first = norm_first;
  c.has_logvar = has_logvar;
  c.num_classes = architecture == kpe::encode::Architecture::actor ? 4 : 0;
  if (architecture == kpe::encode::Architecture::mld) c.max_length = 310;
  std::mt19937 rng(seed);
  for (const auto& [name, shape] : kpe::encode::required_tensors(c)) {
    kpe::encode::Tensor& t = w.tensors[name];
    t.shape = shape;
    int64_t count = 1;
    for (int64_t s : shape) count *= s;
    const bool gain = name.find("norm") != std::string::npos && name.find("weight") != std::string::npos;
    const float bound = shape.size() == 2 && name.find("weight") != std::string::npos
                            ? 1.0f / std::sqrt(static_cast<float>(shape[1]))
                            : 0.5f;
    std::uniform_real_distribution<float> values(gain ? 0.5f : -bound, gain ? 1.5f : bound);
    for (int64_t i = 0; i < count; ++i) t.values.push_back(values(rng));
  }
  kpe::encode::check_weights(w, "random " + std::string(kpe::encode::architecture_name(architecture)));
  return w;
}

// Lengths 1..300 mixed, features in +-1.
struct RandomBatch {
  std::vector<float> x;
  std::vector<int64_t> offsets{0}, labels;
  EncodeBatch batch() const { return {x, offsets, labels}; }
};

RandomBatch random_batch(const kpe::encode::EncoderConfig& c, uint32_t seed) {
  RandomBatch b;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-1, 1);
  for (int64_t length : {1, 300, 7, 2, 121, 1, 45, 299, 13, 64}) {
    b.offsets.push_back(b.offsets.back() + length);
    for (int64_t i = 0; i < length * c.input_dim; ++i) b.x.push_back(value(rng));
    if (c.num_classes > 0) b.labels.push_back(static_cast<int64_t>(rng() % c.num_classes));
  }
  return b;
}

TEST_F(VulkanEncoderTest, MatchesTheCpuEncoderOnRandomWeights) {
  using kpe::decode::Activation;
  using kpe::encode::Architecture;
  kpe::ThreadPool pool(2);
  uint32_t seed = 1;
  for (Architecture architecture : {Architecture::temos, Architecture::tmr, Architecture::actor, Architecture::mld})
    for (bool norm_first : {false, true}) {
      const bool has_logvar = !(architecture == Architecture::tmr && norm_first);  // a TMR without logvar too
      const Activation activation = norm_first ? Activation::relu : Activation::gelu;
      const EncoderWeights w = random_encoder(architecture, norm_first, has_logvar, activation, seed++);
      const RandomBatch b = random_batch(w.config, seed++);
      VulkanEncoder gpu(context(), w);
      kpe::encode::CpuEncoder cpu(w, pool);
      const Encoded device = encode_with(gpu, b.batch()), host = encode_with(cpu, b.batch());
      const std::string what = std::string(kpe::encode::architecture_name(architecture)) +
                               (norm_first ? " pre-norm" : " post-norm");
      // Float rounding: the kernels sum in other orders than Eigen.
      EXPECT_EQ(first_mismatch(device.mu, host.mu, 2e-5), -1) << what;
      EXPECT_EQ(first_mismatch(device.logvar, host.logvar, 2e-5), -1) << what;
      EXPECT_EQ(device.logvar.empty(), !has_logvar) << what;
    }
}

// Every fixture's sequences in one batch split over submissions of at most
// 40 rows (a sequence longer than that alone in its own), three times over,
// equal exactly what each sequence gives alone: packing changes no value.
TEST_F(VulkanEncoderTest, BatchSplitAcrossSubmissionsEqualsEachSequenceAlone) {
  for (const std::string& path : kpe::test::encoder_fixture_paths()) {
    const kpe::test::EncoderFixture f = load_encoder_fixture(path);
    const int64_t d = f.weights.config.d_model, n = static_cast<int64_t>(f.offsets.size()) - 1,
                  input = f.weights.config.input_dim;
    std::vector<float> x;
    std::vector<int64_t> offsets{0}, labels;
    for (int repeat = 0; repeat < 3; ++repeat)
      for (int64_t s = 0; s < n; ++s) {
        x.insert(x.end(), f.x.begin() + f.offsets[s] * input, f.x.begin() + f.offsets[s + 1] * input);
        offsets.push_back(offsets.back() + f.offsets[s + 1] - f.offsets[s]);
        if (!f.labels.empty()) labels.push_back(f.labels[s]);
      }
    VulkanEncoder split(context(), f.weights, 40), alone(context(), f.weights);
    ASSERT_EQ(split.max_rows_per_submission(), 40);
    const Encoded all = encode_with(split, {x, offsets, labels});
    EXPECT_GT(split.last_times().submissions, 3) << path;
    for (int64_t s = 0; s < 3 * n; ++s) {
      const int64_t t = s % n;
      const std::vector<float> one_x(f.x.begin() + f.offsets[t] * input, f.x.begin() + f.offsets[t + 1] * input);
      const std::vector<int64_t> one_offsets{0, f.offsets[t + 1] - f.offsets[t]};
      const std::vector<int64_t> one_label = f.labels.empty() ? std::vector<int64_t>{} : std::vector{f.labels[t]};
      const Encoded one = encode_with(alone, {one_x, one_offsets, one_label});
      EXPECT_EQ(std::vector<float>(all.mu.begin() + s * d, all.mu.begin() + (s + 1) * d), one.mu) << path << " " << s;
      if (!one.logvar.empty()) {
        EXPECT_EQ(std::vector<float>(all.logvar.begin() + s * d, all.logvar.begin() + (s + 1) * d), one.logvar)
            << path << " " << s;
      }
    }
  }
}

}  // namespace
