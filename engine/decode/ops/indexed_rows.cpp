#include <string>

#include "engine/base/error.h"
#include "engine/decode/decode_ops.h"

namespace kpe::decode {
namespace {

void check_index(const char* op, std::span<const uint32_t> index, int64_t rows) {
  for (size_t r = 0; r < index.size(); ++r)
    if (index[r] >= rows)
      throw Error(std::string("decode ") + op + ": index " + std::to_string(r) + " is row " +
                  std::to_string(index[r]) + " of " + std::to_string(rows));
}

}  // namespace

void gather_rows(const float* src, int64_t src_rows, std::span<const uint32_t> index, int64_t width,
                 const float* add, float* y) {
  check_index("gather_rows", index, src_rows);
  for (size_t r = 0; r < index.size(); ++r) {
    const float* from = src + index[r] * width;
    float* to = y + r * width;
    if (add == nullptr)
      for (int64_t c = 0; c < width; ++c) to[c] = from[c];
    else
      for (int64_t c = 0; c < width; ++c) to[c] = add[r * width + c] + from[c];
  }
}

void scatter_rows(const float* src, std::span<const uint32_t> index, int64_t width, float* y, int64_t y_rows) {
  check_index("scatter_rows", index, y_rows);
  for (size_t r = 0; r < index.size(); ++r)
    for (int64_t c = 0; c < width; ++c) y[index[r] * width + c] = src[r * width + c];
}

}  // namespace kpe::decode
