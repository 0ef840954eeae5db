// The Vulkan decoder against PyTorch (the committed actor and mld fixtures)
// and the CPU decoder, its independence of the rest of a batch, batches split
// across submissions and resubmitted recordings, the factory, and
// `kpe decode --device vulkan` end to end against `--device cpu`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sys/wait.h>
#include <tuple>

#include "engine/decode/cpu_decoder.h"
#include "host/decode/decoder_factory.h"
#include "host/decode/vulkan_decoder.h"
#include "host/vulkan/device_select.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/support/test_hdf5_support.h"
#include "tests/support/vulkan_test_support.h"

namespace kpe::decode {
namespace {

using test::DecoderFixture;
using test::first_mismatch;
using test::load_decoder_fixture;

// The Vulkan decoder runs the CPU decoder's ops in the same order; their
// kernels round differently from Eigen's products by a few ulps per op.
constexpr double kCpuTolerance = 1e-5;

DecodeBatch whole_batch(const Latents& l) { return {l.z, l.lengths, l.labels}; }

// The actor fixtures, then MLD's.
std::vector<std::string> all_fixture_paths() {
  std::vector<std::string> paths = test::decoder_fixture_paths();
  const std::vector<std::string> mld = test::mld_fixture_paths();
  paths.insert(paths.end(), mld.begin(), mld.end());
  return paths;
}

std::vector<float> decode_with(Decoder& decoder, const DecodeBatch& batch) {
  std::vector<float> out(batch.frames() * decoder.config().output_dim);
  decoder.decode(batch, out.data());
  return out;
}

std::vector<float> decode_on_cpu(const DecoderFixture& f) {
  ThreadPool pool(2);
  CpuDecoder decoder(f.weights, pool);
  return decode_with(decoder, whole_batch(f.latents));
}

std::string mismatch_text(const std::vector<float>& actual, const std::vector<float>& expected, int64_t bad) {
  if (bad < 0) return "";
  if (actual.size() != expected.size())
    return std::to_string(actual.size()) + " values, expected " + std::to_string(expected.size());
  return "value " + std::to_string(bad) + " is " + std::to_string(actual[bad]) + ", expected " +
         std::to_string(expected[bad]);
}

class PyTorchFixture : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { KPE_REQUIRE_VULKAN(); }
};

TEST_P(PyTorchFixture, VulkanDecoderMatchesPyTorchAndTheCpuDecoder) {
  const DecoderFixture f = load_decoder_fixture(GetParam());
  VulkanDecoder decoder(vk::testing::test_context(), f.weights);
  const std::vector<float> out = decode_with(decoder, whole_batch(f.latents));
  const int64_t bad = first_mismatch(out, f.expected);
  EXPECT_EQ(bad, -1) << f.path << ": " << mismatch_text(out, f.expected, bad) << " (PyTorch)";
  const std::vector<float> cpu = decode_on_cpu(f);
  const int64_t bad_cpu = first_mismatch(out, cpu, kCpuTolerance);
  EXPECT_EQ(bad_cpu, -1) << f.path << ": " << mismatch_text(out, cpu, bad_cpu) << " (CPU decoder)";
  EXPECT_EQ(decoder.last_times().submissions, 1);
}

std::string fixture_test_name(const ::testing::TestParamInfo<std::string>& info) {
  return std::filesystem::path(info.param).stem().string();
}

INSTANTIATE_TEST_SUITE_P(Fixtures, PyTorchFixture, ::testing::ValuesIn(test::decoder_fixture_paths()),
                         fixture_test_name);
INSTANTIATE_TEST_SUITE_P(MldFixtures, PyTorchFixture, ::testing::ValuesIn(test::mld_fixture_paths()),
                         fixture_test_name);

using VulkanDecoderTest = vk::testing::VulkanTest;

// A sequence decoded alone, and between two others of other lengths, gives
// exactly its frames of the whole batch: every kernel computes a row of its
// output from that row's inputs (and, in attention, its own sequence's rows)
// in an order that does not depend on the row count, so any frame of another
// sequence leaking in would show as a difference.
TEST_F(VulkanDecoderTest, SequenceOutputIndependentOfTheBatch) {
  for (const std::string& path : all_fixture_paths()) {
    const DecoderFixture f = load_decoder_fixture(path);
    const int64_t out_dim = f.weights.config.output_dim, d = f.weights.config.d_model;
    VulkanDecoder decoder(context(), f.weights);
    const std::vector<float> together = decode_with(decoder, whole_batch(f.latents));
    int64_t row = 0;
    for (int64_t s = 0; s < f.latents.count(); ++s) {
      std::vector<float> z(f.latents.z.begin() + s * d, f.latents.z.begin() + (s + 1) * d), z3;
      for (int k = 0; k < 3; ++k) z3.insert(z3.end(), z.begin(), z.end());
      const int64_t n = f.latents.lengths[s];
      const std::vector<int64_t> one{n}, three{7, n, 250};
      std::vector<int64_t> label, labels;
      if (!f.latents.labels.empty()) {
        label = {f.latents.labels[s]};
        labels = {0, f.latents.labels[s], 0};
      }
      const std::vector<float> alone = decode_with(decoder, {z, one, label});
      const std::vector<float> mixed = decode_with(decoder, {z3, three, labels});
      const std::vector<float> in_batch(together.begin() + row * out_dim, together.begin() + (row + n) * out_dim);
      const std::vector<float> in_mixed(mixed.begin() + 7 * out_dim, mixed.begin() + (7 + n) * out_dim);
      EXPECT_EQ(alone, in_batch) << path << " sequence " << s;
      EXPECT_EQ(alone, in_mixed) << path << " sequence " << s;
      row += n;
    }
  }
}

// The fixture's sequences three times over, in submissions of one sequence
// each (through both slots in turn, three times per fixture at least) or of
// up to 301 frames, give the one-submission result exactly (for mld with the
// skips' slot buffers grown as the submissions grow).
TEST_F(VulkanDecoderTest, BatchSplitAcrossSubmissionsGivesTheSameResult) {
  for (const std::string& path : all_fixture_paths()) {
    const DecoderFixture f = load_decoder_fixture(path);
    Latents thrice;
    for (int k = 0; k < 3; ++k) {
      thrice.z.insert(thrice.z.end(), f.latents.z.begin(), f.latents.z.end());
      thrice.lengths.insert(thrice.lengths.end(), f.latents.lengths.begin(), f.latents.lengths.end());
      thrice.labels.insert(thrice.labels.end(), f.latents.labels.begin(), f.latents.labels.end());
    }
    VulkanDecoder whole(context(), f.weights);
    const std::vector<float> expected = decode_with(whole, whole_batch(thrice));
    ASSERT_EQ(whole.last_times().submissions, 1) << path;
    for (int64_t max_frames : {1, 301}) {
      VulkanDecoder split(context(), f.weights, max_frames);
      EXPECT_EQ(split.max_frames_per_submission(), max_frames);
      EXPECT_EQ(decode_with(split, whole_batch(thrice)), expected) << path << " max frames " << max_frames;
      if (max_frames == 1) {
        EXPECT_EQ(split.last_times().submissions, thrice.count()) << path;
      }
    }
  }
}

// A slot's recording is submitted again while the shapes repeat, reading the
// new offsets and latents from its buffers: the same sequence count and frame
// total in other lengths and with other latents is not recorded again, and
// decodes as a fresh decoder does; a sequence longer than recorded (whose
// loop count the ops check when they record) records anew.
TEST_F(VulkanDecoderTest, RepeatedShapesResubmitTheRecordingWithNewContents) {
  const DecoderFixture f = load_decoder_fixture(std::string(KPE_DECODE_FIXTURES) + "/d32_h4_l8_gelu_pre.h5");
  const int64_t d = f.weights.config.d_model;
  const std::vector<float> z(f.latents.z.begin(), f.latents.z.begin() + 3 * d);
  std::vector<float> negated = z;
  for (float& v : negated) v = -v;
  const std::vector<int64_t> lengths{50, 90, 20}, permuted{90, 20, 50}, longer{100, 40, 20};
  const DecodeBatch a{z, lengths, {}}, b{negated, permuted, {}}, c{z, longer, {}};

  VulkanDecoder decoder(context(), f.weights);
  const std::vector<float> first = decode_with(decoder, a);
  EXPECT_EQ(decoder.last_times().recordings, 1);
  const std::vector<float> second = decode_with(decoder, b);
  EXPECT_EQ(decoder.last_times().recordings, 0);
  EXPECT_EQ(decode_with(decoder, a), first);
  EXPECT_EQ(decoder.last_times().recordings, 0);
  const std::vector<float> third = decode_with(decoder, c);
  EXPECT_EQ(decoder.last_times().recordings, 1);

  ThreadPool pool(2);
  CpuDecoder cpu(f.weights, pool);
  for (const auto& [batch, out] : {std::pair{&b, &second}, {&c, &third}}) {
    VulkanDecoder fresh(context(), f.weights);
    EXPECT_EQ(decode_with(fresh, *batch), *out);
    EXPECT_EQ(first_mismatch(*out, decode_with(cpu, *batch), kCpuTolerance), -1);
  }
}

// Without mapped device buffers (as on a discrete GPU) the weights, inputs
// and outputs go through staged transfers, with the same result.
TEST_F(VulkanDecoderTest, StagedTransfersGiveTheMappedResult) {
  vk::ContextOptions options;
  options.map_device_buffers = false;
  const std::unique_ptr<vk::Context> staged = vk::Context::create(options);
  ASSERT_FALSE(staged->maps_device_buffers());
  const DecoderFixture f = load_decoder_fixture(std::string(KPE_DECODE_FIXTURES) + "/d128_h4_l2_relu_pre_classes.h5");
  VulkanDecoder mapped(context(), f.weights), unmapped(*staged, f.weights, 100);
  const std::vector<float> expected = decode_with(mapped, whole_batch(f.latents));
  EXPECT_EQ(decode_with(unmapped, whole_batch(f.latents)), expected);
  EXPECT_GT(unmapped.last_times().submissions, 1);
}

// However many frames are asked for, a submission's widest activation (the
// qkv, feed-forward or output rows of its frames) fits one storage binding.
TEST_F(VulkanDecoderTest, SubmissionsFitTheDeviceBindingRange) {
  const DecoderFixture f = load_decoder_fixture(std::string(KPE_DECODE_FIXTURES) + "/d64_h8_l2_ff2048_gelu_pre.h5");
  ASSERT_EQ(f.weights.config.dim_feedforward, 2048);  // wider than 3 d_model and the output
  ASSERT_LE(f.weights.config.output_dim, 2048);
  const VulkanDecoder decoder(context(), f.weights, int64_t{1} << 40);
  const uint64_t row_bytes = 2048 * sizeof(float);
  EXPECT_GE(decoder.max_frames_per_submission(), 1);
  EXPECT_LE(decoder.max_frames_per_submission() * row_bytes, context().info().max_storage_buffer_range);
}

// --device vulkan and vulkan:N open the Vulkan decoder, for either
// architecture; auto only on a real GPU (lavapipe shares the CPU decoder's
// cores).
TEST_F(VulkanDecoderTest, FactoryOpensTheVulkanDecoder) {
  ThreadPool pool(1);
  const std::string index = std::to_string(context().info().index);
  for (const std::string& path : {std::string(KPE_DECODE_FIXTURES) + "/d32_h1_l1_relu_post.h5",
                                  test::mld_fixture_paths().front()}) {
    const DecoderFixture f = load_decoder_fixture(path);
    EXPECT_EQ(make_decoder("vulkan", f.weights, pool)->device_name().rfind("vulkan:", 0), 0u) << path;
    EXPECT_EQ(make_decoder("vulkan:" + index, f.weights, pool)->device_name().rfind("vulkan:" + index + " ", 0), 0u)
        << path;
    const std::string automatic = make_decoder("auto", f.weights, pool)->device_name();
    if (vk::has_gpu()) {
      EXPECT_EQ(automatic.rfind("vulkan:", 0), 0u) << path;
    } else {
      EXPECT_EQ(automatic, "cpu") << path;
    }
  }
}

// Runs `kpe decode ARGS`; the exit status and stderr.
std::pair<int, std::string> kpe_decode(const kpe_test::TempDir& dir, const std::string& args) {
  const std::string err = dir.file("stderr.txt");
  const std::string command = "'" KPE_BINARY "' decode " + args + " >/dev/null 2>'" + err + "'";
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, kpe_test::read_file_bytes(err)};
}

std::vector<float> read_out(const std::string& path) {
  Hdf5Lock lock;
  const H5Handle file = open_hdf5_file(path).file;
  return read_float_array(file.get(), "out", path).values;
}

TEST_F(VulkanDecoderTest, KpeDecodeOnVulkanEqualsTheCpuPath) {
  kpe_test::TempDir dir;
  const double threshold = 0.05;
  // A class-conditional float decoder, an mld decoder, and a KP decoder with its threshold.
  for (const auto& [name, options] : {std::pair<std::string, std::string>{"d128_h4_l2_relu_pre_classes.h5", ""},
                                      {"mld/mld_d64_h4_l5_ff128_gelu_pre.h5", ""},
                                      {"d32_h4_l8_gelu_pre.h5", " --threshold 0.05"}}) {
    const std::string fixture = std::string(KPE_DECODE_FIXTURES) + "/" + name;
    const std::string inputs =
        "--weights " + fixture + " --latents " + fixture + " --batch 3 --force --quiet" + options;
    const std::string cpu_path = dir.file("cpu.h5"), vulkan_path = dir.file("vulkan.h5");
    auto [status, err] = kpe_decode(dir, inputs + " -o " + cpu_path + " --device cpu");
    ASSERT_EQ(status, 0) << err;
    std::tie(status, err) = kpe_decode(dir, inputs + " -o " + vulkan_path + " --device vulkan");
    ASSERT_EQ(status, 0) << err;
    const std::vector<float> cpu = read_out(cpu_path), vulkan = read_out(vulkan_path);
    const int64_t bad = first_mismatch(vulkan, cpu, kCpuTolerance);
    EXPECT_EQ(bad, -1) << name << ": " << mismatch_text(vulkan, cpu, bad);
    EXPECT_EQ(first_mismatch(vulkan, load_decoder_fixture(fixture).expected), -1) << name;
    Hdf5Lock lock;
    const H5Handle file = open_hdf5_file(vulkan_path).file;
    EXPECT_EQ(read_string_attribute(file.get(), "device", vulkan_path, nullptr).rfind("vulkan:", 0), 0u) << name;
    if (options.empty()) continue;
    // The classes are the CPU path's classes of the same values, except where
    // a value lies within the tolerance of the threshold.
    const std::vector<float> kp = read_float_array(file.get(), "kp", vulkan_path).values;
    ASSERT_EQ(kp.size(), cpu.size());
    std::vector<int8_t> cpu_classes(cpu.size());
    classify_outputs(cpu, threshold, cpu_classes.data());
    int64_t decided = 0;
    for (size_t i = 0; i < kp.size(); ++i) {
      if (std::abs(std::abs(cpu[i]) - threshold) <= kCpuTolerance * (1 + threshold)) continue;
      EXPECT_EQ(kp[i], cpu_classes[i]) << name << " value " << i;
      decided += cpu_classes[i] != 0;
    }
    EXPECT_GT(decided, 0) << name;
  }
}

}  // namespace
}  // namespace kpe::decode
