#include "engine/model/weight_block.h"

#include <cstring>
#include <tuple>

#include "engine/base/error.h"

namespace kpe::model {

std::pair<int64_t, int64_t> matrix_shape(const Tensor& tensor) {
  if (tensor.shape.size() <= 1) return {1, tensor.shape.empty() ? 1 : tensor.shape[0]};
  int64_t cols = 1;
  for (size_t i = 1; i < tensor.shape.size(); ++i) cols *= tensor.shape[i];
  return {tensor.shape[0], cols};
}

std::vector<float> WeightBlock::values() const {
  std::vector<float> out(rows * cols);
  for (int64_t r = 0; r < rows; ++r)
    std::memcpy(out.data() + r * cols, tensor->values.data() + (first_row + r) * tensor_cols + first_col,
                sizeof(float) * cols);
  return out;
}

namespace {

// [first, first + count) within [0, size), or the whole range when unset.
std::pair<int64_t, int64_t> span_within(const std::optional<std::pair<int64_t, int64_t>>& part, int64_t size,
                                        const char* axis, const std::string& what) {
  if (!part) return {0, size};
  const auto [first, count] = *part;
  if (first < 0 || count < 1 || first + count > size)
    throw Error(what + ": " + axis + " [" + std::to_string(first) + ", " + std::to_string(first + count) +
                ") are outside the tensor's " + std::to_string(size));
  return *part;
}

}  // namespace

WeightBlock resolve_weight(const Graph& graph, const std::map<std::string, Tensor>& weights, const WeightRef& ref,
                           const std::string& what) {
  auto it = graph.constants.find(ref.tensor);
  if (it == graph.constants.end()) it = weights.find(ref.tensor);
  if (it == weights.end()) throw Error(what + ": tensor " + ref.tensor + " is missing");
  WeightBlock b;
  b.tensor = &it->second;
  std::tie(b.tensor_rows, b.tensor_cols) = matrix_shape(it->second);
  if (static_cast<int64_t>(it->second.values.size()) < b.tensor_rows * b.tensor_cols)
    throw Error(what + ": tensor " + ref.tensor + " holds fewer values than its shape");
  std::tie(b.first_row, b.rows) = span_within(ref.rows, b.tensor_rows, "rows", what + ": tensor " + ref.tensor);
  std::tie(b.first_col, b.cols) = span_within(ref.cols, b.tensor_cols, "columns", what + ": tensor " + ref.tensor);
  return b;
}

}  // namespace kpe::model
