// Where a graph's WeightRef (graph.h) reads its values: a tensor of the
// weights or of Graph::constants, read as a matrix [shape[0], product of the
// rest] (a vector as [1, n]), or a block of its rows and columns. Both
// executors and check_graph resolve references with this one rule.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/model/graph.h"

namespace kpe::model {

struct WeightBlock {
  const Tensor* tensor = nullptr;
  int64_t tensor_rows = 0, tensor_cols = 0;  // the whole tensor as a matrix
  int64_t first_row = 0, rows = 0, first_col = 0, cols = 0;

  // Rows of a block that spans every column (or one row of any columns)
  // follow each other in the tensor: the block can be read in place.
  bool contiguous() const { return rows == 1 || cols == tensor_cols; }
  // The first value of a contiguous block, in the tensor.
  const float* data() const { return tensor->values.data() + first_row * tensor_cols + first_col; }
  // The block's values, row-major [rows, cols] (a copy).
  std::vector<float> values() const;
};

// The tensor read as a matrix: [shape[0], product of the rest], [1, n] for a
// vector, [1, 1] for a scalar.
std::pair<int64_t, int64_t> matrix_shape(const Tensor& tensor);

// Resolves `ref` against graph.constants, then `weights`; throws kpe::Error
// "WHAT: ..." when the tensor is absent, holds fewer values than its shape, or the block
// is empty or outside it.
WeightBlock resolve_weight(const Graph& graph, const std::map<std::string, Tensor>& weights, const WeightRef& ref,
                           const std::string& what);

}  // namespace kpe::model
