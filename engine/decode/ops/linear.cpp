#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/cpu_kernels.h"
#include "engine/decode/ops/packed_offsets.h"

namespace kpe::decode {
namespace {

// Rows per block: a few hundred keep a block's x, y and product in L2 while
// Eigen's GEMM still runs at full speed; fewer when that leaves a thread idle.
constexpr int64_t kMaxBlockRows = 256;
constexpr int64_t kMinBlockRows = 16;

void check_shape(int64_t rows, int64_t in, int64_t out) {
  if (rows < 0 || in < 1 || out < 1)
    throw Error("decode linear: bad shape rows " + std::to_string(rows) + ", in " + std::to_string(in) +
                ", out " + std::to_string(out));
}

}  // namespace

void linear(const float* x, int64_t rows, int64_t in, const float* w, const float* bias, int64_t out,
            Activation act, const float* residual, float* y, ThreadPool& pool) {
  check_shape(rows, in, out);
  if (rows == 0) return;
  const int64_t per_thread = (rows + pool.threads() - 1) / pool.threads();
  const int64_t block = std::clamp(per_thread, kMinBlockRows, kMaxBlockRows);
  const CpuKernels& k = cpu_kernels();
  pool.parallel_for((rows + block - 1) / block, 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      const int64_t r0 = b * block, n = std::min(block, rows - r0);
      k.linear_rows(x + r0 * in, n, in, w, bias, out, static_cast<int>(act),
                    residual ? residual + r0 * out : nullptr, y + r0 * out);
    }
  });
}

void linear_sequences(const float* x, std::span<const int64_t> offsets, int64_t in, const float* w,
                      const float* bias, int64_t out, Activation act, const float* residual, float* y,
                      ThreadPool& pool) {
  check_offsets("linear_sequences", offsets);
  check_shape(offsets.back(), in, out);
  // Blocks of kMaxBlockRows from each sequence's first row: their shapes
  // follow from the sequence's length alone. One long sequence still fills
  // every thread.
  std::vector<std::pair<int64_t, int64_t>> blocks;
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    for (int64_t r = offsets[s]; r < offsets[s + 1]; r += kMaxBlockRows)
      blocks.push_back({r, std::min(kMaxBlockRows, offsets[s + 1] - r)});
  const CpuKernels& k = cpu_kernels();
  pool.parallel_for(static_cast<int64_t>(blocks.size()), 1, [&](int64_t b0, int64_t b1) {
    for (int64_t b = b0; b < b1; ++b) {
      const auto [r0, n] = blocks[b];
      k.linear_rows(x + r0 * in, n, in, w, bias, out, static_cast<int>(act),
                    residual ? residual + r0 * out : nullptr, y + r0 * out);
    }
  });
}

}  // namespace kpe::decode
