// `add_sequence_rows` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/add_sequence_rows.comp), recorded into the caller's sequence.
#pragma once

#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class AddSequenceRowsOp {
 public:
  explicit AddSequenceRowsOp(vk::Context& context);

  // x float32 [frames, width], offsets uint32 [sequences + 1] (as
  // SelfAttentionOp's), rows float32 [sequences, width], y float32 [frames,
  // width] (may be x's own view). Records the dispatch and a
  // compute-to-compute barrier.
  void record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& offsets,
              const vk::TensorView& rows, const vk::TensorView& y);

 private:
  vk::Context& context_;
  vk::Kernel kernel_;
};

}  // namespace kpe::decode
