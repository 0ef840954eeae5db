#include <string>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/cpu_kernels.h"
#include "engine/decode/ops/packed_offsets.h"

namespace kpe::decode {

void self_attention(const float* qkv, std::span<const int64_t> offsets, int64_t width, int heads, float* out,
                    ThreadPool& pool) {
  check_offsets("self_attention", offsets);
  if (heads < 1 || width < 1 || width % heads != 0)
    throw Error("decode self_attention: width " + std::to_string(width) + " is not a multiple of " +
                std::to_string(heads) + " heads");
  const int64_t sequences = static_cast<int64_t>(offsets.size()) - 1, head_dim = width / heads;
  const CpuKernels& k = cpu_kernels();
  // One item per (sequence, head), so one long sequence still uses every thread.
  pool.parallel_for(sequences * heads, 1, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) {
      const int64_t s = i / heads, h = i % heads, first = offsets[s], length = offsets[s + 1] - first;
      if (length > 0) k.attention_head(qkv + first * 3 * width, length, width, head_dim, h, out + first * width);
    }
  });
}

}  // namespace kpe::decode
