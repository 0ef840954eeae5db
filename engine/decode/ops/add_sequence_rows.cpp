#include "engine/decode/decode_ops.h"
#include "engine/decode/ops/packed_offsets.h"

namespace kpe::decode {

void add_sequence_rows(const float* x, std::span<const int64_t> offsets, int64_t width, const float* rows,
                       float* y) {
  check_offsets("add_sequence_rows", offsets);
  for (size_t s = 0; s + 1 < offsets.size(); ++s) {
    const float* add = rows + s * width;
    for (int64_t m = offsets[s]; m < offsets[s + 1]; ++m)
      for (int64_t c = 0; c < width; ++c) y[m * width + c] = x[m * width + c] + add[c];
  }
}

}  // namespace kpe::decode
