#include <algorithm>
#include <string>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/cpu_kernels.h"

namespace kpe::decode {

void layer_norm(const float* x, int64_t rows, int64_t width, const float* gamma, const float* beta,
                float eps, float* y, ThreadPool& pool) {
  if (rows < 0 || width < 1)
    throw Error("decode layer_norm: bad shape rows " + std::to_string(rows) + ", width " + std::to_string(width));
  // Enough rows per range that the pool's hand-off costs little against them.
  const int64_t grain = std::max<int64_t>(1, 16384 / width);
  const CpuKernels& k = cpu_kernels();
  pool.parallel_for(rows, grain, [&](int64_t r0, int64_t r1) {
    k.layer_norm_rows(x + r0 * width, r1 - r0, width, gamma, beta, eps, y + r0 * width);
  });
}

}  // namespace kpe::decode
