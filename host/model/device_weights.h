// The weights a model graph reads (graph.h WeightRefs), on a Vulkan device:
// every distinct tensor or block of rows and columns copied once into one
// buffer, each at an offset every binding kind may start at, so that the
// ops choose the same kernels as for a tensor of its own. prefix_rows'
// tables are stacked into one matrix per op, which one gather reads.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "engine/model/graph.h"
#include "host/vulkan/buffer.h"
#include "host/vulkan/context.h"
#include "host/vulkan/tensor_view.h"

namespace kpe::model {

class DeviceWeights {
 public:
  // Uploads what the ops of `graph` (checked) read from graph.constants
  // and `weights`; nothing of them is kept.
  DeviceWeights(vk::Context& context, const Graph& graph, const std::map<std::string, Tensor>& weights);

  // `ref` as a matrix [rows, cols] (matrix()) or as a vector [rows * cols]
  // (vector(): biases, layer-norm gains).
  vk::TensorView matrix(const WeightRef& ref) const;
  vk::TensorView vector(const WeightRef& ref) const;
  // prefix_rows op `op`'s tables stacked, [sum of their rows, width], and
  // the row where table p starts.
  vk::TensorView stacked_tables(size_t op) const;
  const std::vector<int64_t>& table_starts(size_t op) const { return stacks_.at(op).starts; }

 private:
  struct Placed {
    VkDeviceSize offset = 0;
    int64_t rows = 0, cols = 0;
  };
  struct Stack {
    Placed placed;
    std::vector<int64_t> starts;
  };
  using Key = std::tuple<std::string, int64_t, int64_t, int64_t, int64_t>;
  static Key key_of(const WeightRef& ref);

  vk::Buffer buffer_;
  std::map<Key, Placed> blocks_;
  std::map<size_t, Stack> stacks_;
};

}  // namespace kpe::model
