// Every decoder op on Vulkan against its CPU form (engine/decode/decode_ops.h,
// itself tested against float64 in tests/engine/decode/) over a grid of odd
// shapes and the softmax's edge cases, and a chain of ops in one submission.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "host/decode/ops/add_sequence_rows_op.h"
#include "host/decode/ops/layer_norm_op.h"
#include "host/decode/ops/linear_op.h"
#include "host/decode/ops/self_attention_op.h"
#include "host/vulkan/command_sequence.h"
#include "tests/engine/decode/decode_ops_test_data.h"
#include "tests/host/decode/decode_ops_device.h"

namespace {

using kpe::decode::Activation;
using kpe_test::expect_close;
using kpe_test::uniform;
namespace vk = kpe::vk;

constexpr double kTol = 1e-5;

using kpe_test::DecodeOps;
using kpe_test::DeviceTensor;
using kpe_test::from_device;
using kpe_test::offsets_to_device;
using kpe_test::run;
using kpe_test::to_device;
using kpe_test::zeros;

TEST_F(DecodeOps, LinearMatchesCpuOverOddShapes) {
  vk::Context& ctx = context();
  using kpe::decode::Loads;
  // Rows not a multiple of the 16-row tile; widths not a multiple of 4 (the
  // scalar kernel) beside multiples (the texel kernel when forced, and by
  // default on a CPU driver such as lavapipe; vec4 storage loads when forced,
  // and by default on a GPU); 263 outputs.
  const bool cpu_driver = ctx.info().type == vk::DeviceType::Cpu;
  for (Loads loads : {Loads::best, Loads::storage_buffers, Loads::texel_buffers}) {
    kpe::decode::LinearOp op(ctx, loads);
    const bool texel = loads == Loads::texel_buffers || (loads == Loads::best && cpu_driver);
    const std::string wide = texel ? "decode_linear_texel" : "decode_linear_vec4";
    for (int64_t rows : {1, 7, 121, 1000})
      for (int64_t in : {32, 48, 256, 30, 7})
        for (int64_t out : {32, 48, 256, 263})
          for (Activation act : {Activation::none, Activation::relu, Activation::gelu}) {
            const uint32_t seed = static_cast<uint32_t>(rows * 7919 + in * 31 + out * 3 + static_cast<int>(act));
            const bool with_bias = seed % 3 != 0, with_residual = seed % 2 == 0;
            const auto x = uniform(rows * in, -2, 2, seed), w = kpe_test::weights(out, in, seed + 1);
            const auto bias = uniform(out, -0.5f, 0.5f, seed + 2), residual = uniform(rows * out, -1, 1, seed + 3);
            std::vector<float> expected(rows * out);
            kpe::decode::linear(x.data(), rows, in, w.data(), with_bias ? bias.data() : nullptr, out, act,
                                with_residual ? residual.data() : nullptr, expected.data(), pool_);
            const DeviceTensor dx = to_device(ctx, x, {rows, in}), dw = to_device(ctx, w, {out, in}),
                               db = to_device(ctx, bias, {out}), dr = to_device(ctx, residual, {rows, out}),
                               dy = zeros(ctx, {rows, out});
            EXPECT_EQ(op.kernel_for(dx.view, dw.view).name(),
                      in % 4 == 0 ? wide : "decode_linear_scalar");
            run(ctx, [&](vk::CommandSequence& seq) {
              op.record(seq, dx.view, dw.view, with_bias ? &db.view : nullptr, act, with_residual ? &dr.view : nullptr,
                        dy.view);
            });
            expect_close<float, float>(from_device(ctx, dy), expected, kTol,
                                       "linear " + std::to_string(rows) + "x" + std::to_string(in) + "->" +
                                           std::to_string(out) + " act " + std::to_string(static_cast<int>(act)) +
                                           " " + wide);
          }
  }
}

TEST_F(DecodeOps, LinearAddsTheResidualInPlace) {
  vk::Context& ctx = context();
  kpe::decode::LinearOp op(ctx);
  const int64_t rows = 37, in = 48, out = 32;
  const auto x = uniform(rows * in, -1, 1, 1), w = kpe_test::weights(out, in, 2);
  auto y = uniform(rows * out, -1, 1, 3);
  const DeviceTensor dx = to_device(ctx, x, {rows, in}), dw = to_device(ctx, w, {out, in}),
                     dy = to_device(ctx, y, {rows, out});
  run(ctx, [&](vk::CommandSequence& seq) { op.record(seq, dx.view, dw.view, nullptr, Activation::gelu, &dy.view, dy.view); });
  kpe::decode::linear(x.data(), rows, in, w.data(), nullptr, out, Activation::gelu, y.data(), y.data(), pool_);
  expect_close<float, float>(from_device(ctx, dy), y, kTol, "linear in place");
}

TEST_F(DecodeOps, LinearRejectsMismatchedShapes) {
  vk::Context& ctx = context();
  kpe::decode::LinearOp op(ctx);
  const DeviceTensor x = zeros(ctx, {4, 8}), w = zeros(ctx, {3, 9}), y = zeros(ctx, {4, 3});
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.record(seq, x.view, w.view, nullptr, Activation::none, nullptr, y.view), kpe::Error);
}

// A k the kernel's loop cannot run on lavapipe is refused, not truncated.
TEST_F(DecodeOps, LinearRefusesAnInputWidthBeyondAKernelLoop) {
  vk::Context& ctx = context();
  kpe::decode::LinearOp op(ctx);
  const DeviceTensor x = zeros(ctx, {1, 70001}), w = zeros(ctx, {1, 70001}), y = zeros(ctx, {1, 1});
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.record(seq, x.view, w.view, nullptr, Activation::none, nullptr, y.view), kpe::Error);
}

TEST_F(DecodeOps, LayerNormMatchesCpuOverOddShapes) {
  vk::Context& ctx = context();
  using kpe::decode::Loads;
  // Widths that are multiples of 4 take the quads kernel unless storage
  // buffers are forced; 263 takes plain.
  for (Loads loads : {Loads::best, Loads::storage_buffers, Loads::texel_buffers}) {
    kpe::decode::LayerNormOp op(ctx, loads);
    for (int64_t rows : {1, 7, 121, 1000})
      for (int64_t width : {32, 48, 256, 263})
        for (float center : {0.0f, 100.0f}) {
          const uint32_t seed = static_cast<uint32_t>(rows * 13 + width);
          const auto x = uniform(rows * width, center - 1, center + 1, seed);
          const auto gamma = uniform(width, 0.5f, 1.5f, seed + 1), beta = uniform(width, -0.5f, 0.5f, seed + 2);
          std::vector<float> expected(x.size());
          kpe::decode::layer_norm(x.data(), rows, width, gamma.data(), beta.data(), 1e-5f, expected.data(), pool_);
          const DeviceTensor dx = to_device(ctx, x, {rows, width}), dg = to_device(ctx, gamma, {width}),
                             db = to_device(ctx, beta, {width});
          const std::string kernel = op.kernel_for(dx.view, dg.view, db.view).name();
          EXPECT_EQ(kernel, loads != Loads::storage_buffers && width % 4 == 0 ? "decode_layer_norm_quads" : "decode_layer_norm_plain");
          // In place, as a post-norm layer normalises its residual stream.
          run(ctx, [&](vk::CommandSequence& seq) { op.record(seq, dx.view, dg.view, db.view, 1e-5f, dx.view); });
          // Around a mean of 100 float sums leave ~1e-5 of the centred values.
          expect_close<float, float>(from_device(ctx, dx), expected, center == 0 ? kTol : 4e-5,
                                     "layer_norm " + std::to_string(rows) + "x" + std::to_string(width) + " around " +
                                         std::to_string(center) + " " + kernel);
        }
  }
}

// Self-attention of `lengths` on Vulkan against the CPU form, through the
// quads kernel where the widths are multiples of 4 and `loads` allow it.
void expect_attention_matches(vk::Context& ctx, kpe::ThreadPool& pool, const std::vector<int64_t>& lengths,
                              int64_t width, int heads, float magnitude, const std::string& what,
                              kpe::decode::Loads loads = kpe::decode::Loads::best) {
  kpe::decode::SelfAttentionOp op(ctx, loads);
  const auto offsets = kpe_test::packed_offsets(lengths);
  const int64_t rows = offsets.back();
  const auto qkv = uniform(rows * 3 * width, -magnitude, magnitude, static_cast<uint32_t>(width * 10 + heads + rows));
  std::vector<float> expected(rows * width);
  kpe::decode::self_attention(qkv.data(), offsets, width, heads, expected.data(), pool);
  const DeviceTensor dqkv = to_device(ctx, qkv, {rows, 3 * width}), doff = offsets_to_device(ctx, offsets),
                     dout = zeros(ctx, {rows, width});
  const bool quads = loads != kpe::decode::Loads::storage_buffers && width % 4 == 0 && (width / heads) % 4 == 0;
  EXPECT_EQ(op.kernel_for(dqkv.view, heads).name(),
            quads ? "decode_self_attention_quads" : "decode_self_attention_plain")
      << what;
  run(ctx, [&](vk::CommandSequence& seq) { op.record(seq, dqkv.view, doff.view, offsets, heads, dout.view); });
  const auto actual = from_device(ctx, dout);
  for (float v : actual) ASSERT_TRUE(std::isfinite(v)) << what;
  expect_close<float, float>(actual, expected, kTol, what);
}

TEST_F(DecodeOps, SelfAttentionMatchesCpuOverMixedLengthsAndHeads) {
  for (int64_t width : {32, 48, 256})
    for (int heads : {1, 3, 4, 8})
      if (width % heads == 0)
        expect_attention_matches(context(), pool_, kpe_test::mixed_lengths(), width, heads, 1.5f,
                                 "attention width " + std::to_string(width) + " heads " + std::to_string(heads));
}

// The storage-buffer kernel, which odd head widths and views beyond the
// texel limits take, over widths and mixed and empty sequences.
TEST_F(DecodeOps, SelfAttentionFromStorageBuffersMatchesCpu) {
  // Width 96 in one head: two chunks, the second half full.
  for (int64_t width : {48, 96})
    for (int heads : {1, 4})
      if (width % heads == 0)
        expect_attention_matches(context(), pool_, kpe_test::mixed_lengths(), width, heads, 1.5f,
                                 "storage-buffer attention width " + std::to_string(width) + " heads " +
                                     std::to_string(heads),
                                 kpe::decode::Loads::storage_buffers);
  expect_attention_matches(context(), pool_, {3, 0, 5, 0, 1}, 32, 2, 1.5f, "storage-buffer empty sequences",
                           kpe::decode::Loads::storage_buffers);
}

TEST_F(DecodeOps, SelfAttentionEdgeCases) {
  expect_attention_matches(context(), pool_, {1}, 48, 3, 1.5f, "one sequence of one frame");
  expect_attention_matches(context(), pool_, std::vector<int64_t>(50, 1), 32, 4, 1.5f, "all sequences of one frame");
  expect_attention_matches(context(), pool_, {3, 0, 5, 0}, 32, 2, 1.5f, "empty sequences");
  expect_attention_matches(context(), pool_, {417}, 64, 4, 1.5f, "one sequence of 417 frames");
  expect_attention_matches(context(), pool_, {2, 333, 1}, 256, 1, 1.5f, "head_dim 256 over 4 chunks");
  expect_attention_matches(context(), pool_, {2, 33, 1}, 96, 1, 1.5f, "head_dim 96: a half-full second chunk");
  expect_attention_matches(context(), pool_, {5, 9}, 36, 9, 1.5f, "head_dim 4");
  // 1000 keys of head_dim 64: 128,000 inner iterations were the loops not unrolled.
  expect_attention_matches(context(), pool_, {1000}, 64, 1, 1.5f, "one sequence of 1000 frames");
}

TEST_F(DecodeOps, SelfAttentionIsStableForLargeLogits) {
  vk::Context& ctx = context();
  kpe::decode::SelfAttentionOp op(ctx);
  const std::vector<int64_t> lengths{1, 340, 7};
  const auto offsets = kpe_test::packed_offsets(lengths);
  const int64_t width = 32, rows = offsets.back();
  // Integer q and k, scale 1/4: logits of several hundred, exact in float,
  // so both sides round only in the softmax.
  auto qkv = uniform(rows * 3 * width, -1, 1, 77);
  for (int64_t m = 0; m < rows; ++m)
    for (int64_t c = 0; c < 2 * width; ++c) qkv[m * 3 * width + c] = std::round(qkv[m * 3 * width + c] * 12);
  std::vector<float> expected(rows * width);
  kpe::decode::self_attention(qkv.data(), offsets, width, 2, expected.data(), pool_);
  const DeviceTensor dqkv = to_device(ctx, qkv, {rows, 3 * width}), doff = offsets_to_device(ctx, offsets),
                     dout = zeros(ctx, {rows, width});
  run(ctx, [&](vk::CommandSequence& seq) { op.record(seq, dqkv.view, doff.view, offsets, 2, dout.view); });
  const auto actual = from_device(ctx, dout);
  for (float v : actual) ASSERT_TRUE(std::isfinite(v));
  expect_close<float, float>(actual, expected, kTol, "attention large logits");
}

TEST_F(DecodeOps, SelfAttentionRejectsWidthNotAMultipleOfHeads) {
  vk::Context& ctx = context();
  kpe::decode::SelfAttentionOp op(ctx);
  const DeviceTensor qkv = zeros(ctx, {4, 96}), out = zeros(ctx, {4, 32});
  const std::vector<int64_t> host_offsets{0, 4};
  const DeviceTensor offsets = offsets_to_device(ctx, host_offsets);
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.record(seq, qkv.view, offsets.view, host_offsets, 3, out.view), kpe::Error);
}

// lavapipe would end the loop over keys early: a sequence longer than one
// invocation may loop is refused, not truncated.
TEST_F(DecodeOps, SelfAttentionRefusesSequencesLongerThanAKernelLoop) {
  vk::Context& ctx = context();
  kpe::decode::SelfAttentionOp op(ctx);
  const int64_t rows = 70000;
  const std::vector<int64_t> host_offsets{0, 1, rows};
  const DeviceTensor qkv = zeros(ctx, {rows, 3 * 4}), out = zeros(ctx, {rows, 4}),
                     offsets = offsets_to_device(ctx, host_offsets);
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.record(seq, qkv.view, offsets.view, host_offsets, 1, out.view), kpe::Error);
}

TEST_F(DecodeOps, AddSequenceRowsMatchesCpu) {
  vk::Context& ctx = context();
  kpe::decode::AddSequenceRowsOp op(ctx);
  const std::vector<int64_t> lengths{2, 0, 1, 300, 0, 17};
  const auto offsets = kpe_test::packed_offsets(lengths);
  const int64_t width = 48, frames = offsets.back(), sequences = static_cast<int64_t>(lengths.size());
  const auto x = uniform(frames * width, -1, 1, 4), rows = uniform(sequences * width, -1, 1, 5);
  std::vector<float> expected(x.size());
  kpe::decode::add_sequence_rows(x.data(), offsets, width, rows.data(), expected.data());
  const DeviceTensor dx = to_device(ctx, x, {frames, width}), doff = offsets_to_device(ctx, offsets),
                     drows = to_device(ctx, rows, {sequences, width});
  run(ctx, [&](vk::CommandSequence& seq) { op.record(seq, dx.view, doff.view, drows.view, dx.view); });
  expect_close<float, float>(from_device(ctx, dx), expected, 0, "add_sequence_rows in place");
}

// A post-norm self-attention block and feed-forward, every op recorded into
// one sequence (the barriers each op records order them), against the same
// chain of CPU ops.
TEST_F(DecodeOps, ChainOfOpsInOneSubmissionMatchesCpu) {
  vk::Context& ctx = context();
  kpe::decode::LinearOp linear(ctx);
  kpe::decode::SelfAttentionOp attention(ctx);
  kpe::decode::LayerNormOp norm(ctx);
  kpe::decode::AddSequenceRowsOp add_rows(ctx);
  const std::vector<int64_t> lengths{120, 1, 57, 300};
  const auto offsets = kpe_test::packed_offsets(lengths);
  const int64_t d = 64, ff = 256, rows = offsets.back(), sequences = static_cast<int64_t>(lengths.size());
  const int heads = 4;
  const auto x0 = uniform(rows * d, -1, 1, 10), w_in = kpe_test::weights(3 * d, d, 11),
             b_in = uniform(3 * d, -0.1f, 0.1f, 12), w_out = kpe_test::weights(d, d, 13),
             cross = uniform(sequences * d, -1, 1, 14), gamma = uniform(d, 0.5f, 1.5f, 15),
             beta = uniform(d, -0.5f, 0.5f, 16), w1 = kpe_test::weights(ff, d, 17), b1 = uniform(ff, -0.1f, 0.1f, 18),
             w2 = kpe_test::weights(d, ff, 19);

  std::vector<float> x = x0, qkv(rows * 3 * d), att(rows * d), hidden(rows * ff);
  kpe::decode::linear(x.data(), rows, d, w_in.data(), b_in.data(), 3 * d, Activation::none, nullptr, qkv.data(), pool_);
  kpe::decode::self_attention(qkv.data(), offsets, d, heads, att.data(), pool_);
  kpe::decode::linear(att.data(), rows, d, w_out.data(), nullptr, d, Activation::none, x.data(), x.data(), pool_);
  kpe::decode::layer_norm(x.data(), rows, d, gamma.data(), beta.data(), 1e-5f, x.data(), pool_);
  kpe::decode::add_sequence_rows(x.data(), offsets, d, cross.data(), x.data());
  kpe::decode::linear(x.data(), rows, d, w1.data(), b1.data(), ff, Activation::gelu, nullptr, hidden.data(), pool_);
  kpe::decode::linear(hidden.data(), rows, ff, w2.data(), nullptr, d, Activation::none, x.data(), x.data(), pool_);
  kpe::decode::layer_norm(x.data(), rows, d, gamma.data(), beta.data(), 1e-5f, x.data(), pool_);

  const DeviceTensor dx = to_device(ctx, x0, {rows, d}), dqkv = zeros(ctx, {rows, 3 * d}), datt = zeros(ctx, {rows, d}),
                     dhidden = zeros(ctx, {rows, ff}), doff = offsets_to_device(ctx, offsets),
                     dw_in = to_device(ctx, w_in, {3 * d, d}), db_in = to_device(ctx, b_in, {3 * d}),
                     dw_out = to_device(ctx, w_out, {d, d}), dcross = to_device(ctx, cross, {sequences, d}),
                     dgamma = to_device(ctx, gamma, {d}), dbeta = to_device(ctx, beta, {d}),
                     dw1 = to_device(ctx, w1, {ff, d}), db1 = to_device(ctx, b1, {ff}),
                     dw2 = to_device(ctx, w2, {d, ff});
  run(ctx, [&](vk::CommandSequence& seq) {
    linear.record(seq, dx.view, dw_in.view, &db_in.view, Activation::none, nullptr, dqkv.view);
    attention.record(seq, dqkv.view, doff.view, offsets, heads, datt.view);
    linear.record(seq, datt.view, dw_out.view, nullptr, Activation::none, &dx.view, dx.view);
    norm.record(seq, dx.view, dgamma.view, dbeta.view, 1e-5f, dx.view);
    add_rows.record(seq, dx.view, doff.view, dcross.view, dx.view);
    linear.record(seq, dx.view, dw1.view, &db1.view, Activation::gelu, nullptr, dhidden.view);
    linear.record(seq, dhidden.view, dw2.view, nullptr, Activation::none, &dx.view, dx.view);
    norm.record(seq, dx.view, dgamma.view, dbeta.view, 1e-5f, dx.view);
  });
  expect_close<float, float>(from_device(ctx, dx), x, kTol, "decoder block");
}

}  // namespace
