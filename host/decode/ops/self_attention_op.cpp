#include "host/decode/ops/self_attention_op.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/error.h"
#include "engine/decode/ops/packed_offsets.h"
#include "host/decode/ops/op_support.h"
#include "kpe_decode_attention_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t rows, width, heads, sequences;
  float scale;
};
// Output dimensions one invocation accumulates (CHUNK in self_attention.comp).
constexpr int64_t kChunk = 64;

}  // namespace

SelfAttentionOp::SelfAttentionOp(vk::Context& context, Loads loads)
    : context_(context),
      loads_(loads),
      quads_("decode_self_attention_quads",
             {{"decode_self_attention_quads", shaders::decode::self_attention_quads(), {}}}, context.info(),
             sizeof(Params)),
      plain_("decode_self_attention_plain",
             {{"decode_self_attention_plain", shaders::decode::self_attention_plain(), {}}}, context.info(),
             sizeof(Params)) {}

const vk::Kernel& SelfAttentionOp::kernel_for(const vk::TensorView& qkv, int heads) const {
  const int64_t width = qkv.shape.size() == 2 ? qkv.shape[1] / 3 : 0;
  const bool quads = loads_ != Loads::storage_buffers && heads > 0 && width % 4 == 0 && (width / heads) % 4 == 0 &&
                     fits_quad_texels(qkv, context_.info());
  return quads ? quads_ : plain_;
}

void SelfAttentionOp::record(vk::CommandSequence& seq, const vk::TensorView& qkv, const vk::TensorView& offsets,
                             std::span<const int64_t> host_offsets, int heads, const vk::TensorView& out) {
  if (qkv.shape.size() != 2 || qkv.shape[1] % 3 != 0)
    throw Error("decode self_attention: qkv " + qkv.describe() + " must be [rows, 3 * width]");
  if (offsets.shape.size() != 1 || offsets.shape[0] < 1)
    throw Error("decode self_attention: offsets " + offsets.describe() + " must be [sequences + 1]");
  const int64_t rows = qkv.shape[0], width = qkv.shape[1] / 3, sequences = offsets.shape[0] - 1;
  if (heads < 1 || width < 1 || width % heads != 0)
    throw Error("decode self_attention: width " + std::to_string(width) + " is not a multiple of " +
                std::to_string(heads) + " heads");
  check_view("self_attention", "offsets", offsets, {sequences + 1}, vk::ElementType::uint32);
  check_view("self_attention", "out", out, {rows, width});
  check_offsets("self_attention", host_offsets);
  if (static_cast<int64_t>(host_offsets.size()) != sequences + 1 || host_offsets.back() != rows)
    throw Error("decode self_attention: host offsets of " + std::to_string(host_offsets.size() - 1) +
                " sequences and " + std::to_string(host_offsets.back()) + " rows do not describe " +
                offsets.describe() + " over " + qkv.describe());
  for (int64_t s = 0; s < sequences; ++s)
    check_loop_iterations("self_attention",
                          "sequence " + std::to_string(s) + " of " +
                              std::to_string(host_offsets[s + 1] - host_offsets[s]) + " frames",
                          host_offsets[s + 1] - host_offsets[s]);
  if (rows == 0) return;
  const int64_t head_dim = width / heads, chunks = (head_dim + kChunk - 1) / kChunk;
  // One pipeline per head width: HEAD_DIM's loops are unrolled.
  seq.bind_pipeline(context_.pipeline(kernel_for(qkv, heads).pipeline_desc({{0, kOpLocalSize}, {1, static_cast<uint32_t>(head_dim)}})));
  seq.bind_buffers({qkv.binding(), offsets.binding(), out.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(width), static_cast<uint32_t>(heads),
                            static_cast<uint32_t>(sequences), 1.0f / std::sqrt(static_cast<float>(head_dim))});
  // One workgroup per (sequence, head, chunk), each walking the sequence's queries.
  dispatch_items(seq, context_.info(), "self_attention",
                 static_cast<uint64_t>(sequences * heads * chunks) * kOpLocalSize);
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
