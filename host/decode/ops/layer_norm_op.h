// `layer_norm` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/layer_norm.comp), recorded into the caller's sequence.
#pragma once

#include "host/decode/ops/op_support.h"
#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class LayerNormOp {
 public:
  explicit LayerNormOp(vk::Context& context, Loads loads = Loads::best);

  // x [rows, width], gamma and beta [width], y [rows, width] (may be x's own
  // view), float32. Records the dispatch and a compute-to-compute barrier.
  void record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& gamma,
              const vk::TensorView& beta, float eps, const vk::TensorView& y);

  // The kernel record() runs for these views: quads where `loads` allow it,
  // the width is a multiple of 4 and x, gamma and beta fit the device's
  // texel-buffer limits (fits_quad_texels); else plain.
  const vk::Kernel& kernel_for(const vk::TensorView& x, const vk::TensorView& gamma,
                               const vk::TensorView& beta) const;

 private:
  vk::Context& context_;
  Loads loads_;
  vk::Kernel quads_, plain_;
};

}  // namespace kpe::decode
