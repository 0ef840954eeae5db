#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/base/error.h"
#include "engine/base/thread_pool.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/packed_offsets.h"

namespace kpe::decode {

void cross_attention(const float* q, std::span<const int64_t> offsets, const float* kv, int64_t memory_tokens,
                     int64_t width, int heads, float* out, ThreadPool& pool) {
  check_offsets("cross_attention", offsets);
  if (heads < 1 || width < 1 || width % heads != 0)
    throw Error("decode cross_attention: width " + std::to_string(width) + " is not a multiple of " +
                std::to_string(heads) + " heads");
  if (memory_tokens < 1)
    throw Error("decode cross_attention: " + std::to_string(memory_tokens) + " memory tokens, not at least 1");
  const int64_t sequences = static_cast<int64_t>(offsets.size()) - 1, head_dim = width / heads;
  const float scale = 1.0f / std::sqrt(static_cast<float>(head_dim));
  // The memory holds a few tokens (the joint space's two), so each row's
  // softmax is a short loop; rows are the parallel dimension.
  pool.parallel_for(offsets.back(), 64, [&](int64_t r0, int64_t r1) {
    std::vector<float> p(memory_tokens);
    int64_t s = std::upper_bound(offsets.begin(), offsets.end(), r0) - offsets.begin() - 1;
    for (int64_t r = r0; r < r1; ++r) {
      while (offsets[s + 1] <= r) ++s;
      const float* kv_s = kv + s * memory_tokens * 2 * width;
      for (int64_t h = 0; h < heads; ++h) {
        const float* qr = q + r * width + h * head_dim;
        float m = -INFINITY;
        for (int64_t j = 0; j < memory_tokens; ++j) {
          const float* k = kv_s + j * 2 * width + h * head_dim;
          float dot = 0;
          for (int64_t c = 0; c < head_dim; ++c) dot += qr[c] * scale * k[c];
          p[j] = dot;
          m = std::max(m, dot);
        }
        float sum = 0;
        for (int64_t j = 0; j < memory_tokens; ++j) sum += p[j] = std::exp(p[j] - m);
        float* o = out + r * width + h * head_dim;
        for (int64_t c = 0; c < head_dim; ++c) o[c] = 0;
        for (int64_t j = 0; j < memory_tokens; ++j) {
          const float w = p[j] / sum;
          const float* v = kv_s + j * 2 * width + width + h * head_dim;
          for (int64_t c = 0; c < head_dim; ++c) o[c] += w * v[c];
        }
      }
    }
  });
}

}  // namespace kpe::decode
