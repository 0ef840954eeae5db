// `linear` of engine/decode/decode_ops.h on Vulkan (shaders/decode/linear.comp):
// y = act(x w^T + bias) (+ residual) on device tensors, recorded into the
// caller's command sequence. Weights stay where the caller uploaded them.
#pragma once

#include "engine/decode/decode_ops.h"
#include "host/decode/ops/op_support.h"
#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class LinearOp {
 public:
  explicit LinearOp(vk::Context& context, Loads loads = Loads::best);

  // x [rows, in], w [out, in], bias [out] or null, residual [rows, out] or
  // null (it may be y's own view: an in-place residual add), y [rows, out],
  // all float32. Records the dispatch and then a compute-to-compute barrier,
  // so the next op recorded sees y. Throws kpe::Error on a shape mismatch.
  void record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& w,
              const vk::TensorView* bias, Activation act, const vk::TensorView* residual,
              const vk::TensorView& y);

  // The kernel record() runs for these views. Where k is a multiple of 4
  // and x and w start 16-byte aligned: texel, when `loads` allow it, the
  // device is a CPU driver (vk::device_kind: on GPUs the vec4 storage loads)
  // and x and w fit the device's texel-buffer limits (fits_quad_texels),
  // else vec4. Else scalar.
  const vk::Kernel& kernel_for(const vk::TensorView& x, const vk::TensorView& w) const;

 private:
  vk::Context& context_;
  Loads loads_;
  vk::Kernel texel_, vec4_, scalar_;
};

}  // namespace kpe::decode
