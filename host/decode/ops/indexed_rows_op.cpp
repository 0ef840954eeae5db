#include "host/decode/ops/indexed_rows_op.h"

#include "engine/base/error.h"
#include "host/decode/ops/op_support.h"
#include "kpe_decode_indexed_rows_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t rows, width, flags;
};

// src and y as matrices of one width, the index [rows of `rows_of`].
int64_t checked_width(const char* op, const vk::TensorView& src, const vk::TensorView& index,
                      const vk::TensorView& y, int64_t rows) {
  if (src.shape.size() != 2 || y.shape.size() != 2 || src.shape[1] != y.shape[1])
    throw Error(std::string("decode ") + op + ": src " + src.describe() + " and y " + y.describe() +
                " must be matrices of one width");
  check_view(op, "index", index, {rows}, vk::ElementType::uint32);
  return src.shape[1];
}

}  // namespace

IndexedRowsOp::IndexedRowsOp(vk::Context& context)
    : context_(context),
      gather_("decode_indexed_rows_gather",
              {{"decode_indexed_rows_gather", shaders::decode::indexed_rows_gather(), {}}}, context.info(),
              sizeof(Params)),
      scatter_("decode_indexed_rows_scatter",
               {{"decode_indexed_rows_scatter", shaders::decode::indexed_rows_scatter(), {}}}, context.info(),
               sizeof(Params)) {}

void IndexedRowsOp::gather(vk::CommandSequence& seq, const vk::TensorView& src, const vk::TensorView& index,
                           const vk::TensorView* add, const vk::TensorView& y) {
  const int64_t rows = y.shape.empty() ? 0 : y.shape[0];
  const int64_t width = checked_width("gather_rows", src, index, y, rows);
  if (add) check_view("gather_rows", "add", *add, {rows, width});
  if (rows == 0 || width == 0) return;
  seq.bind_pipeline(context_.pipeline(gather_.pipeline_desc({{0, kOpLocalSize}})));
  // Without `add` the kernel does not read its binding.
  seq.bind_buffers({src.binding(), index.binding(), (add ? *add : y).binding(), y.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(width), add ? 1u : 0u});
  dispatch_items(seq, context_.info(), "gather_rows", static_cast<uint64_t>(rows * width));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

void IndexedRowsOp::scatter(vk::CommandSequence& seq, const vk::TensorView& src, const vk::TensorView& index,
                            const vk::TensorView& y) {
  const int64_t rows = src.shape.empty() ? 0 : src.shape[0];
  const int64_t width = checked_width("scatter_rows", src, index, y, rows);
  if (rows == 0 || width == 0) return;
  seq.bind_pipeline(context_.pipeline(scatter_.pipeline_desc({{0, kOpLocalSize}})));
  seq.bind_buffers({src.binding(), index.binding(), y.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(rows), static_cast<uint32_t>(width), 0u});
  dispatch_items(seq, context_.info(), "scatter_rows", static_cast<uint64_t>(rows * width));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
