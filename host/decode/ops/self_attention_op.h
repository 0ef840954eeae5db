// `self_attention` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/self_attention.comp): packed sequences, per-sequence
// softmax, no length limit. Recorded into the caller's sequence.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class SelfAttentionOp {
 public:
  // How key and value elements reach a subgroup's invocations: `best` takes
  // subgroup broadcasts where the device has them (subgroups of 8 or more),
  // `per_invocation` loads them in every invocation (any device; tests
  // force it to check that variant on a device that has both).
  enum class ElementLoads { best, per_invocation };

  explicit SelfAttentionOp(vk::Context& context, ElementLoads loads = ElementLoads::best);

  // The chosen variant's name, e.g. "decode_self_attention_broadcast".
  const std::string& variant() const { return kernel_.variant().name; }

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
  vk::Kernel kernel_;
};

}  // namespace kpe::decode
