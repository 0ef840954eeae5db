#include "host/decode/ops/layer_norm_op.h"

#include <string>

#include "engine/base/error.h"
#include "host/decode/ops/op_support.h"
#include "kpe_decode_layer_norm_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t rows, width;
  float eps;
};

}  // namespace

LayerNormOp::LayerNormOp(vk::Context& context, Loads loads)
    : context_(context),
      loads_(loads),
      quads_("decode_layer_norm_quads", {{"decode_layer_norm_quads", shaders::decode::layer_norm_quads(), {}}},
             context.info(), sizeof(Params)),
      plain_("decode_layer_norm_plain", {{"decode_layer_norm_plain", shaders::decode::layer_norm_plain(), {}}},
             context.info(), sizeof(Params)) {}

const vk::Kernel& LayerNormOp::kernel_for(const vk::TensorView& x, const vk::TensorView& gamma,
                                          const vk::TensorView& beta) const {
  const vk::DeviceInfo& device = context_.info();
  const bool quads = loads_ != Loads::storage_buffers && x.shape.size() == 2 && x.shape[1] % 4 == 0 &&
                     fits_quad_texels(x, device) && fits_quad_texels(gamma, device) && fits_quad_texels(beta, device);
  return quads ? quads_ : plain_;
}

void LayerNormOp::record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& gamma,
                         const vk::TensorView& beta, float eps, const vk::TensorView& y) {
  if (x.shape.size() != 2) throw Error("decode layer_norm: x " + x.describe() + " must be a matrix");
  const int64_t rows = x.shape[0], width = x.shape[1];
  check_view("layer_norm", "x", x, {rows, width});
  check_view("layer_norm", "gamma", gamma, {width});
  check_view("layer_norm", "beta", beta, {width});
  check_view("layer_norm", "y", y, {rows, width});
  check_loop_iterations("layer_norm", "width " + std::to_string(width), 3 * width);  // three passes over a row
  if (rows == 0) return;
  seq.bind_pipeline(context_.pipeline(kernel_for(x, gamma, beta).pipeline_desc({{0, kOpLocalSize}})));
  seq.bind_buffers({x.binding(), gamma.binding(), beta.binding(), y.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(width), eps});
  dispatch_items(seq, context_.info(), "layer_norm", static_cast<uint64_t>(rows));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
