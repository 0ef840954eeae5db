// `layer_norm` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/layer_norm.comp), recorded into the caller's sequence.
#pragma once

#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class LayerNormOp {
 public:
  explicit LayerNormOp(vk::Context& context);

  // x [rows, width], gamma and beta [width], y [rows, width] (may be x's own
  // view), float32. Records the dispatch and a compute-to-compute barrier.
  void record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& gamma,
              const vk::TensorView& beta, float eps, const vk::TensorView& y);

 private:
  vk::Context& context_;
  vk::Kernel kernel_;
};

}  // namespace kpe::decode
