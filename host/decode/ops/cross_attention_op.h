// `cross_attention` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/cross_attention.comp): every packed row attends over the
// memory tokens of its sequence. Recorded into the caller's sequence.
#pragma once

#include <cstdint>

#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class CrossAttentionOp {
 public:
  explicit CrossAttentionOp(vk::Context& context);

  // q float32 [rows, width], offsets uint32 [sequences + 1] (the packed rows
  // of each sequence, as SelfAttentionOp's), kv float32 [sequences *
  // memory_tokens, 2 * width] (k | v of each memory token, sequence s owns
  // rows s * memory_tokens ..), out float32 [rows, width]. Records the
  // dispatch and a compute-to-compute barrier. Throws kpe::Error when width
  // is not a multiple of `heads`, there is no memory token or more than a
  // kernel's loop may run, or a shape disagrees.
  void record(vk::CommandSequence& seq, const vk::TensorView& q, const vk::TensorView& offsets,
              const vk::TensorView& kv, int64_t memory_tokens, int heads, const vk::TensorView& out);

 private:
  vk::Context& context_;
  vk::Kernel kernel_;
};

}  // namespace kpe::decode
