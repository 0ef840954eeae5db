#include "host/decode/ops/cross_attention_op.h"

#include <cmath>
#include <string>

#include "engine/base/error.h"
#include "host/decode/ops/op_support.h"
#include "kpe_decode_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t rows, width, heads, sequences, memory_tokens;
  float scale;
};
// Output dimensions one invocation accumulates (CHUNK in cross_attention.comp).
constexpr int64_t kChunk = 64;

}  // namespace

CrossAttentionOp::CrossAttentionOp(vk::Context& context)
    : context_(context),
      kernel_("decode_cross_attention", {{"decode_cross_attention", shaders::decode::cross_attention(), {}}},
              context.info(), sizeof(Params)) {}

void CrossAttentionOp::record(vk::CommandSequence& seq, const vk::TensorView& q, const vk::TensorView& offsets,
                              const vk::TensorView& kv, int64_t memory_tokens, int heads,
                              const vk::TensorView& out) {
  if (q.shape.size() != 2 || offsets.shape.size() != 1 || offsets.shape[0] < 1)
    throw Error("decode cross_attention: q " + q.describe() + " must be a matrix and offsets " +
                offsets.describe() + " [sequences + 1]");
  const int64_t rows = q.shape[0], width = q.shape[1], sequences = offsets.shape[0] - 1;
  if (heads < 1 || width < 1 || width % heads != 0)
    throw Error("decode cross_attention: width " + std::to_string(width) + " is not a multiple of " +
                std::to_string(heads) + " heads");
  if (memory_tokens < 1)
    throw Error("decode cross_attention: " + std::to_string(memory_tokens) + " memory tokens, not at least 1");
  check_loop_iterations("cross_attention", std::to_string(memory_tokens) + " memory tokens", memory_tokens);
  check_view("cross_attention", "offsets", offsets, {sequences + 1}, vk::ElementType::uint32);
  check_view("cross_attention", "kv", kv, {sequences * memory_tokens, 2 * width});
  check_view("cross_attention", "out", out, {rows, width});
  if (rows == 0) return;
  const int64_t head_dim = width / heads, chunks = (head_dim + kChunk - 1) / kChunk;
  // One pipeline per head width: HEAD_DIM's loops are unrolled.
  seq.bind_pipeline(context_.pipeline(
      kernel_.pipeline_desc({{0, kOpLocalSize}, {1, static_cast<uint32_t>(head_dim)}})));
  seq.bind_buffers({q.binding(), offsets.binding(), kv.binding(), out.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(width), static_cast<uint32_t>(heads),
                            static_cast<uint32_t>(sequences), static_cast<uint32_t>(memory_tokens),
                            1.0f / std::sqrt(static_cast<float>(head_dim))});
  dispatch_items(seq, context_.info(), "cross_attention", static_cast<uint64_t>(rows * heads * chunks));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
