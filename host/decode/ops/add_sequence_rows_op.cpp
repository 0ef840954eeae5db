#include "host/decode/ops/add_sequence_rows_op.h"

#include "engine/base/error.h"
#include "host/decode/ops/op_support.h"
#include "kpe_decode_shaders.h"

namespace kpe::decode {
namespace {

struct Params {
  uint32_t frames, width, sequences;
};

}  // namespace

AddSequenceRowsOp::AddSequenceRowsOp(vk::Context& context)
    : context_(context),
      kernel_("decode_add_sequence_rows", {{"decode_add_sequence_rows", shaders::decode::add_sequence_rows(), {}}},
              context.info(), sizeof(Params)) {}

void AddSequenceRowsOp::record(vk::CommandSequence& seq, const vk::TensorView& x, const vk::TensorView& offsets,
                               const vk::TensorView& rows, const vk::TensorView& y) {
  if (x.shape.size() != 2 || offsets.shape.size() != 1 || offsets.shape[0] < 1)
    throw Error("decode add_sequence_rows: x " + x.describe() + " must be a matrix and offsets " +
                offsets.describe() + " [sequences + 1]");
  const int64_t frames = x.shape[0], width = x.shape[1], sequences = offsets.shape[0] - 1;
  check_view("add_sequence_rows", "offsets", offsets, {sequences + 1}, vk::ElementType::uint32);
  check_view("add_sequence_rows", "rows", rows, {sequences, width});
  check_view("add_sequence_rows", "y", y, {frames, width});
  if (frames == 0) return;
  seq.bind_pipeline(context_.pipeline(kernel_.pipeline_desc({{0, kOpLocalSize}})));
  seq.bind_buffers({x.binding(), offsets.binding(), rows.binding(), y.binding()});
  seq.push_constants(Params{static_cast<uint32_t>(frames), static_cast<uint32_t>(width),
                            static_cast<uint32_t>(sequences)});
  dispatch_items(seq, context_.info(), "add_sequence_rows", static_cast<uint64_t>(frames * width));
  seq.barrier(vk::Barrier::ComputeToCompute);
}

}  // namespace kpe::decode
