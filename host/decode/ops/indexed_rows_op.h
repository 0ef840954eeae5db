// `gather_rows` and `scatter_rows` of engine/decode/decode_ops.h on Vulkan
// (shaders/decode/indexed_rows.comp), recorded into the caller's sequence.
// The index is buffer contents: the caller fills it per submission (and
// keeps its rows in range; the kernel does not check them).
#pragma once

#include "host/vulkan/context.h"
#include "host/vulkan/kernel.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::decode {

class IndexedRowsOp {
 public:
  explicit IndexedRowsOp(vk::Context& context);

  // y[r, :] = src[index[r], :] (+ add[r, :] when `add` is not null) for src
  // float32 [src_rows, width], index uint32 [rows], add and y float32 [rows,
  // width] (y may be add's own view).
  void gather(vk::CommandSequence& seq, const vk::TensorView& src, const vk::TensorView& index,
              const vk::TensorView* add, const vk::TensorView& y);
  // y[index[r], :] = src[r, :] for src float32 [rows, width], index uint32
  // [rows], y float32 [y_rows, width]. Both record the dispatch and a
  // compute-to-compute barrier.
  void scatter(vk::CommandSequence& seq, const vk::TensorView& src, const vk::TensorView& index,
               const vk::TensorView& y);

 private:
  vk::Context& context_;
  vk::Kernel gather_, scatter_;
};

}  // namespace kpe::decode
