// The Vulkan encoder (host/encode/vulkan_encoder.h) against the projects'
// own classes (tests/data/encode, within 1e-4), and against itself: a batch
// split over many submissions gives exactly what each sequence gives alone.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "engine/encode/encoder_weights.h"
#include "host/encode/vulkan_encoder.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/host/encode/encoder_fixtures.h"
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
