// The ops a model graph adds to the decoder's (engine/model/graph.h) on
// Vulkan against their CPU form: cross-attention to a memory of one or
// several tokens, and rows gathered and scattered by an index.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/decode/decode_ops.h"
#include "host/decode/ops/cross_attention_op.h"
#include "host/decode/ops/indexed_rows_op.h"
#include "tests/engine/decode/decode_ops_test_data.h"
#include "tests/host/decode/decode_ops_device.h"

namespace {

using namespace kpe_test;

constexpr double kTol = 1e-5;

// Cross-attention of `lengths` over `memory_tokens` tokens on Vulkan
// against the CPU form. With one token the output is the value row
// itself, on both sides: compared exactly.
void expect_cross_attention_matches(vk::Context& ctx, kpe::ThreadPool& pool, const std::vector<int64_t>& lengths,
                                    int64_t memory_tokens, int64_t width, int heads, float magnitude,
                                    const std::string& what, bool integer_logits = false) {
  kpe::decode::CrossAttentionOp op(ctx);
  const auto offsets = packed_offsets(lengths);
  const int64_t rows = offsets.back(), sequences = static_cast<int64_t>(lengths.size());
  const uint32_t seed = static_cast<uint32_t>(width * 31 + heads * 7 + memory_tokens + rows);
  auto q = uniform(rows * width, -magnitude, magnitude, seed);
  auto kv = uniform(sequences * memory_tokens * 2 * width, -magnitude, magnitude, seed + 1);
  if (integer_logits) {
    // Integer q and k: logits of several hundred, exact in float, so both
    // sides round only in the softmax.
    for (float& v : q) v = std::round(v);
    for (int64_t r = 0; r < sequences * memory_tokens; ++r)
      for (int64_t c = 0; c < width; ++c) kv[r * 2 * width + c] = std::round(kv[r * 2 * width + c]);
  }
  std::vector<float> expected(rows * width);
  kpe::decode::cross_attention(q.data(), offsets, kv.data(), memory_tokens, width, heads, expected.data(), pool);
  const DeviceTensor dq = to_device(ctx, q, {rows, width}), doff = offsets_to_device(ctx, offsets),
                     dkv = to_device(ctx, kv, {sequences * memory_tokens, 2 * width}),
                     dout = zeros(ctx, {rows, width});
  run(ctx, [&](vk::CommandSequence& seq) {
    op.record(seq, dq.view, doff.view, dkv.view, memory_tokens, heads, dout.view);
  });
  const auto actual = from_device(ctx, dout);
  for (float v : actual) ASSERT_TRUE(std::isfinite(v)) << what;
  expect_close<float, float>(actual, expected, memory_tokens == 1 ? 0 : kTol, what);
}

TEST_F(DecodeOps, CrossAttentionMatchesCpuOverTokensWidthsAndHeads) {
  // Width 96 in one head: two chunks, the second half full; 256 in one
  // head: four chunks.
  for (int64_t memory_tokens : {1, 2, 3, 7})
    for (int64_t width : {32, 48, 96, 256})
      for (int heads : {1, 3, 4, 8})
        if (width % heads == 0)
          expect_cross_attention_matches(context(), pool_, mixed_lengths(), memory_tokens, width, heads, 1.5f,
                                         "cross attention over " + std::to_string(memory_tokens) +
                                             " tokens, width " + std::to_string(width) + " heads " +
                                             std::to_string(heads));
}

TEST_F(DecodeOps, CrossAttentionEdgeCases) {
  expect_cross_attention_matches(context(), pool_, {1}, 1, 48, 3, 1.5f, "one row, one token");
  expect_cross_attention_matches(context(), pool_, {1}, 2, 48, 3, 1.5f, "one row, two tokens");
  expect_cross_attention_matches(context(), pool_, std::vector<int64_t>(50, 1), 2, 32, 4, 1.5f,
                                 "all sequences of one frame");
  expect_cross_attention_matches(context(), pool_, {3, 0, 5, 0, 1}, 2, 32, 2, 1.5f, "empty sequences");
  expect_cross_attention_matches(context(), pool_, {5, 9}, 3, 36, 9, 1.5f, "head_dim 4");
  expect_cross_attention_matches(context(), pool_, {2, 1000, 1}, 40, 64, 2, 1.5f, "a memory of 40 tokens");
  expect_cross_attention_matches(context(), pool_, {1, 340, 7}, 5, 32, 2, 12.0f, "large logits", true);
}

TEST_F(DecodeOps, CrossAttentionRejectsBadShapes) {
  vk::Context& ctx = context();
  kpe::decode::CrossAttentionOp op(ctx);
  const DeviceTensor q = zeros(ctx, {4, 32}), out = zeros(ctx, {4, 32}), kv = zeros(ctx, {2, 64}),
                     offsets = offsets_to_device(ctx, {0, 4});
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.record(seq, q.view, offsets.view, kv.view, 2, 3, out.view), kpe::Error);  // 32 % 3
  EXPECT_THROW(op.record(seq, q.view, offsets.view, kv.view, 0, 4, out.view), kpe::Error);  // no token
  EXPECT_THROW(op.record(seq, q.view, offsets.view, kv.view, 1, 4, out.view), kpe::Error);  // kv of 2 tokens
}

// Indices with repeats, the first and last rows, over odd widths.
std::vector<uint32_t> random_index(int64_t rows, int64_t src_rows, uint32_t seed) {
  const auto u = uniform(rows, 0, static_cast<float>(src_rows), seed);
  std::vector<uint32_t> index(rows);
  for (int64_t r = 0; r < rows; ++r) index[r] = std::min<uint32_t>(static_cast<uint32_t>(u[r]), src_rows - 1);
  if (rows > 1) index[0] = 0, index[rows - 1] = static_cast<uint32_t>(src_rows - 1);
  return index;
}

TEST_F(DecodeOps, GatherRowsMatchesCpu) {
  vk::Context& ctx = context();
  kpe::decode::IndexedRowsOp op(ctx);
  for (int64_t rows : {1, 7, 1000})
    for (int64_t src_rows : {1, 5, 301})
      for (int64_t width : {1, 7, 32, 263})
        for (bool add : {false, true}) {
          const uint32_t seed = static_cast<uint32_t>(rows * 131 + src_rows * 7 + width);
          const auto src = uniform(src_rows * width, -3, 3, seed), x = uniform(rows * width, -1, 1, seed + 1);
          const auto index = random_index(rows, src_rows, seed + 2);
          std::vector<float> expected(rows * width);
          kpe::decode::gather_rows(src.data(), src_rows, index, width, add ? x.data() : nullptr, expected.data());
          const DeviceTensor dsrc = to_device(ctx, src, {src_rows, width}), dx = to_device(ctx, x, {rows, width}),
                             dindex = to_device(ctx, index, {rows}, vk::ElementType::uint32);
          // With `add`, in place (as add_positions and add_label_rows may be).
          const DeviceTensor dy = zeros(ctx, {rows, width});
          run(ctx, [&](vk::CommandSequence& seq) {
            op.gather(seq, dsrc.view, dindex.view, add ? &dx.view : nullptr, add ? dx.view : dy.view);
          });
          expect_close<float, float>(from_device(ctx, add ? dx : dy), expected, 0,
                                     "gather " + std::to_string(rows) + " of " + std::to_string(src_rows) +
                                         " rows of " + std::to_string(width) + (add ? " added" : ""));
        }
}

TEST_F(DecodeOps, ScatterRowsMatchesCpu) {
  vk::Context& ctx = context();
  kpe::decode::IndexedRowsOp op(ctx);
  // A prefix of 2 rows per sequence and its frames interleaved into tokens,
  // as prepend does: two scatters that together write every row once.
  const std::vector<int64_t> lengths{1, 7, 300, 1, 45};
  for (int64_t width : {1, 7, 263}) {
    std::vector<uint32_t> prefix_index, frame_index;
    int64_t row = 0;
    for (int64_t length : lengths) {
      for (int p = 0; p < 2; ++p) prefix_index.push_back(static_cast<uint32_t>(row++));
      for (int64_t f = 0; f < length; ++f) frame_index.push_back(static_cast<uint32_t>(row++));
    }
    const int64_t prefix_rows = static_cast<int64_t>(prefix_index.size()),
                  frames = static_cast<int64_t>(frame_index.size());
    const auto prefix = uniform(prefix_rows * width, -1, 1, 3), x = uniform(frames * width, -1, 1, 4);
    std::vector<float> expected(row * width, NAN);
    kpe::decode::scatter_rows(prefix.data(), prefix_index, width, expected.data(), row);
    kpe::decode::scatter_rows(x.data(), frame_index, width, expected.data(), row);
    const DeviceTensor dprefix = to_device(ctx, prefix, {prefix_rows, width}), dx = to_device(ctx, x, {frames, width}),
                       dpi = to_device(ctx, prefix_index, {prefix_rows}, vk::ElementType::uint32),
                       dfi = to_device(ctx, frame_index, {frames}, vk::ElementType::uint32),
                       dy = zeros(ctx, {row, width});
    run(ctx, [&](vk::CommandSequence& seq) {
      op.scatter(seq, dprefix.view, dpi.view, dy.view);
      op.scatter(seq, dx.view, dfi.view, dy.view);
    });
    for (float v : expected) ASSERT_FALSE(std::isnan(v));
    expect_close<float, float>(from_device(ctx, dy), expected, 0, "scatter width " + std::to_string(width));
  }
}

TEST_F(DecodeOps, IndexedRowsRejectMismatchedShapes) {
  vk::Context& ctx = context();
  kpe::decode::IndexedRowsOp op(ctx);
  const DeviceTensor src = zeros(ctx, {5, 8}), y = zeros(ctx, {4, 7}), y8 = zeros(ctx, {4, 8}),
                     index = to_device(ctx, std::vector<uint32_t>(3), {3}, vk::ElementType::uint32);
  vk::CommandSequence seq(ctx);
  seq.begin();
  EXPECT_THROW(op.gather(seq, src.view, index.view, nullptr, y.view), kpe::Error);   // widths
  EXPECT_THROW(op.gather(seq, src.view, index.view, nullptr, y8.view), kpe::Error);  // index of 3 rows for 4
  EXPECT_THROW(op.scatter(seq, src.view, index.view, y8.view), kpe::Error);          // index of 3 rows for 5
}

TEST(DecodeOpsCpu, IndexedRowsRefuseAnIndexOutOfRange) {
  std::vector<float> src(10), y(10);
  const std::vector<uint32_t> index{0, 5};
  EXPECT_THROW(kpe::decode::gather_rows(src.data(), 5, index, 2, nullptr, y.data()), kpe::Error);
  EXPECT_THROW(kpe::decode::scatter_rows(src.data(), index, 2, y.data(), 5), kpe::Error);
}

}  // namespace
