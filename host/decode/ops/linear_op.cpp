#include "host/decode/ops/linear_op.h"

#include "engine/base/error.h"
#include <string>

#include "host/decode/ops/op_support.h"
#include "host/vulkan/device_info.h"
#include "host/vulkan/device_kind.h"
#include "kpe_decode_linear_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t rows, in_dim, out_dim, flags;
};
// The tile of y one invocation computes (TILE_M x TILE_N in linear.comp).
constexpr int64_t kTileRows = 16, kTileCols = 16;

}  // namespace

LinearOp::LinearOp(vk::Context& context, Loads loads)
    : context_(context),
      loads_(loads),
      texel_("decode_linear_texel", {{"decode_linear_texel", shaders::decode::linear_texel(), {}}}, context.info(),
             sizeof(Params)),
      vec4_("decode_linear_vec4", {{"decode_linear_vec4", shaders::decode::linear_vec4(), {}}}, context.info(),
            sizeof(Params)),
      scalar_("decode_linear_scalar", {{"decode_linear_scalar", shaders::decode::linear_scalar(), {}}},
              context.info(), sizeof(Params)) {}

const vk::Kernel& LinearOp::kernel_for(const vk::TensorView& x, const vk::TensorView& w) const {
  const bool vec4 = x.shape.size() == 2 && x.shape[1] % 4 == 0 && x.offset % 16 == 0 && w.offset % 16 == 0;
  if (!vec4) return scalar_;
  const vk::DeviceInfo& device = context_.info();
  // Texel loads pay on the CPU driver only (host/vulkan/device_kind.h).
  const bool texel_loads = loads_ == Loads::texel_buffers ||
                           (loads_ == Loads::best && vk::device_kind(device) == vk::DeviceKind::cpu_driver);
  return texel_loads && fits_quad_texels(x, device) && fits_quad_texels(w, device) ? texel_ : vec4_;
}

void LinearOp::record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& w,
                      const vk::TensorView* bias, Activation act, const vk::TensorView* residual,
                      const vk::TensorView& y) {
  if (x.shape.size() != 2 || w.shape.size() != 2)
    throw Error("decode linear: x " + x.describe() + " and w " + w.describe() + " must be matrices");
  const int64_t rows = x.shape[0], in = x.shape[1], out = w.shape[0];
  check_view("linear", "x", x, {rows, in});
  check_view("linear", "w", w, {out, in});
  if (bias) check_view("linear", "bias", *bias, {out});
  if (residual) check_view("linear", "residual", *residual, {rows, out});
  check_view("linear", "y", y, {rows, out});
  const vk::Kernel& kernel = kernel_for(x, w);
  check_loop_iterations("linear", "in " + std::to_string(in), &kernel == &scalar_ ? in : in / 4);
  if (rows == 0) return;
  seq.bind_pipeline(context_.pipeline(kernel.pipeline_desc({{0, kOpLocalSize}})));
  // An absent bias or residual binds a view the kernel does not read.
  seq.bind_buffers({x.binding(), w.binding(), (bias ? *bias : w).binding(), (residual ? *residual : y).binding(),
                    y.binding()});
  const uint32_t flags = static_cast<uint32_t>(act) | (bias ? 4u : 0u) | (residual ? 8u : 0u);
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(in), static_cast<uint32_t>(out), flags});
  const int64_t row_groups = (rows + kTileRows * kOpLocalSize - 1) / (kTileRows * kOpLocalSize),
                col_groups = (out + kTileCols - 1) / kTileCols;
  const auto& limit = context_.info().max_workgroup_count;
  if (row_groups > limit[0] || col_groups > limit[1])
    throw Error("decode linear: " + std::to_string(rows) + " rows x " + std::to_string(out) +
                " outputs exceed one dispatch; split the batch");
  seq.dispatch(static_cast<uint32_t>(row_groups), static_cast<uint32_t>(col_groups));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
