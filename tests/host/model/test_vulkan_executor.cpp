// The Vulkan executor (host/model/vulkan_executor.h) against the CPU
// executor (engine/model/cpu_executor.h) on what the decoders do not reach
// through VulkanDecoder: a memory of several tokens (cross_attention with a
// real softmax), a class table without labels, submissions split by the
// memory's rows; and the batches it refuses.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/model/builders/decoder_graph.h"
#include "engine/model/cpu_executor.h"
#include "host/model/vulkan_executor.h"
#include "tests/engine/decode/decoder_fixtures.h"
#include "tests/support/vulkan_test_support.h"

namespace {

using kpe::model::Graph;
using kpe::model::ModelBatch;
namespace vk = kpe::vk;

using VulkanExecutorTest = vk::testing::VulkanTest;

std::vector<float> random_values(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-1.5f, 1.5f);
  std::vector<float> v(n);
  for (float& x : v) x = value(rng);
  return v;
}

std::vector<float> run_with(kpe::model::Executor& executor, const ModelBatch& batch, int64_t rows, int64_t width) {
  std::vector<float> out(rows * width);
  float* const outputs[] = {out.data()};
  executor.run(batch, outputs);
  return out;
}

// Decoder graphs over a memory of 1, 2 and 3 tokens (the joint space's
// [z_m, z_p] is 2), on weights of both architectures and both norm orders,
// lengths 1..300, with and without labels, in one submission and in
// submissions of at most 50 rows: the device's values within float rounding
// of the CPU's.
TEST_F(VulkanExecutorTest, DecoderGraphsOverSeveralMemoryTokensMatchTheCpuExecutor) {
  kpe::ThreadPool pool(2);
  const std::vector<int64_t> lengths{1, 300, 7, 2, 121, 1, 45};
  for (const std::string name : {"d128_h4_l2_relu_pre_classes.h5", "d32_h1_l1_relu_post.h5",
                                 "mld/mld_d64_h4_l5_ff128_gelu_pre.h5", "mld/mld_d32_h2_l3_ff64_relu_post.h5"}) {
    const auto f = kpe::test::load_decoder_fixture(std::string(KPE_DECODE_FIXTURES) + "/" + name);
    const kpe::decode::DecoderConfig& c = f.weights.config;
    const int64_t frames = 477;
    for (int64_t tokens : {1, 2, 3}) {
      const Graph graph = kpe::model::build_decoder_graph(c, tokens);
      const auto memory = random_values(lengths.size() * tokens * c.d_model, static_cast<uint32_t>(tokens));
      std::vector<int64_t> labels;
      if (c.num_classes > 0)
        for (size_t s = 0; s < lengths.size(); ++s) labels.push_back(static_cast<int64_t>(s % c.num_classes));
      for (const auto& batch_labels : {std::vector<int64_t>{}, labels}) {
        if (c.num_classes == 0 && !batch_labels.empty()) continue;
        const ModelBatch batch{lengths, batch_labels, nullptr, memory.data()};
        kpe::model::CpuExecutor cpu(graph, f.weights.tensors, pool);
        const std::vector<float> expected = run_with(cpu, batch, frames, c.output_dim);
        for (int64_t max_rows : {0, 50}) {
          kpe::model::VulkanExecutor device(context(), graph, f.weights.tensors, max_rows);
          const std::vector<float> actual = run_with(device, batch, frames, c.output_dim);
          const std::string what = name + " over " + std::to_string(tokens) + " tokens" +
                                   (batch_labels.empty() ? "" : ", labelled") +
                                   (max_rows > 0 ? ", split" : "");
          EXPECT_EQ(kpe::test::first_mismatch(actual, expected, 1e-5), -1) << what;
          if (max_rows > 0) {
            EXPECT_EQ(device.last_times().submissions, 5) << what;  // [1] [300] [7, 2] [121] [1, 45]
          }
        }
      }
    }
  }
}

TEST_F(VulkanExecutorTest, RefusesBatchesItCannotRun) {
  const std::string folder = KPE_DECODE_FIXTURES;
  const auto f = kpe::test::load_decoder_fixture(folder + "/d128_h4_l2_relu_pre_classes.h5");
  const auto mld = kpe::test::load_decoder_fixture(folder + "/mld/mld_d32_h2_l3_ff64_relu_post.h5");
  kpe::model::VulkanExecutor actor(context(), kpe::model::build_decoder_graph(f.weights.config), f.weights.tensors);
  kpe::model::VulkanExecutor skips(context(), kpe::model::build_decoder_graph(mld.weights.config), mld.weights.tensors);
  const std::vector<float> memory(2 * 128);
  std::vector<float> out(10 * 20 * 2);
  float* const outputs[] = {out.data()};
  const std::vector<int64_t> two{3, 2}, empty_sequence{3, 0}, bad_label{1, 99};
  // A label outside actionBiases, a sequence without frames, no memory.
  EXPECT_THROW(actor.run({two, bad_label, nullptr, memory.data()}, outputs), kpe::Error);
  EXPECT_THROW(actor.run({empty_sequence, {}, nullptr, memory.data()}, outputs), kpe::Error);
  EXPECT_THROW(actor.run({two, {}, nullptr, nullptr}, outputs), kpe::Error);
  // More frames than MLD's learned query table has rows.
  const std::vector<int64_t> too_long{mld.weights.config.max_length + 1};
  std::vector<float> long_out((mld.weights.config.max_length + 1) * mld.weights.config.output_dim);
  float* const long_outputs[] = {long_out.data()};
  EXPECT_THROW(skips.run({too_long, {}, nullptr, memory.data()}, long_outputs), kpe::Error);
}

}  // namespace
