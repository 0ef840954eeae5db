// `self_attention` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/self_attention.comp): packed sequences, per-sequence
// softmax, no length limit. Recorded into the caller's sequence.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "host/decode/ops/op_support.h"
#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class SelfAttentionOp {
 public:
  explicit SelfAttentionOp(vk::Context& context, Loads loads = Loads::best);

  // The kernel record() runs for qkv [rows, 3 * width] in `heads` heads:
  // quads where `loads` allow it, the head width and the model width are
  // multiples of 4 and qkv fits the device's texel-buffer limits
  // (fits_quad_texels); else plain.
  const vk::Kernel& kernel_for(const vk::TensorView& qkv, int heads) const;

  // qkv float32 [rows, 3 * width], offsets uint32 [sequences + 1] on the
  // device holding `host_offsets` (the packed offsets, checked here: 0,
  // non-decreasing, last = rows), out float32 [rows, width]. Records the
  // dispatch and a compute-to-compute barrier. Throws kpe::Error when width
  // is not a multiple of `heads`, the offsets are wrong, or a sequence is
  // longer than a kernel's loop may run (kMaxLoopIterations frames).
  void record(vk::CommandSequence& seq, const vk::TensorView& qkv, const vk::TensorView& offsets,
              std::span<const int64_t> host_offsets, int heads, const vk::TensorView& out);

 private:
  vk::Context& context_;
  Loads loads_;
  vk::Kernel quads_, plain_;
};

}  // namespace kpe::decode
