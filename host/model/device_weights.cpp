#include "host/model/device_weights.h"

#include <algorithm>
#include <cstring>

#include "engine/model/weight_block.h"
#include "host/vulkan/host_access.h"

namespace kpe::model {
namespace {

// Values to place, in upload order.
struct Pending {
  std::vector<float> values;
  int64_t rows = 0, cols = 0;
};

}  // namespace

DeviceWeights::Key DeviceWeights::key_of(const WeightRef& ref) {
  const auto first = [](const auto& part) { return part ? part->first : -1; };
  const auto count = [](const auto& part) { return part ? part->second : -1; };
  return {ref.tensor, first(ref.rows), count(ref.rows), first(ref.cols), count(ref.cols)};
}

DeviceWeights::DeviceWeights(vk::Context& context, const Graph& graph,
                             const std::map<std::string, Tensor>& weights) {
  std::vector<Pending> pending;
  std::vector<Placed*> targets;
  const auto place = [&](Placed& target, std::vector<float> values, int64_t rows, int64_t cols) {
    pending.push_back({std::move(values), rows, cols});
    targets.push_back(&target);
  };
  const auto add = [&](const WeightRef& ref, size_t op) {
    if (ref.empty() || blocks_.count(key_of(ref))) return;
    const WeightBlock block = resolve_weight(graph, weights, ref, "graph op " + std::to_string(op));
    place(blocks_[key_of(ref)], block.values(), block.rows, block.cols);
  };
  for (size_t i = 0; i < graph.ops.size(); ++i) {
    const Op& op = graph.ops[i];
    add(op.weight, i);
    add(op.bias, i);
    if (op.kind == OpKind::add_positions && !op.positions.sinusoidal) add(op.positions.learned, i);
    if (op.kind != OpKind::prefix_rows) continue;
    Stack& stack = stacks_[i];
    std::vector<float> stacked;
    int64_t rows = 0;
    const int64_t width = graph.values[op.y].width;
    for (const WeightRef& table : op.tables) {
      const WeightBlock block = resolve_weight(graph, weights, table, "graph op " + std::to_string(i));
      stack.starts.push_back(rows);
      const std::vector<float> values = block.values();
      stacked.insert(stacked.end(), values.begin(), values.end());
      rows += block.rows;
    }
    place(stack.placed, std::move(stacked), rows, width);
  }

  // Every block 16-byte aligned (the vec4 products) and at an offset a
  // storage or texel binding may start at.
  const vk::DeviceInfo& info = context.info();
  const VkDeviceSize align = std::max<VkDeviceSize>(
      {info.min_storage_buffer_offset_alignment, info.min_texel_buffer_offset_alignment, 16});
  VkDeviceSize bytes = 0;
  for (size_t i = 0; i < pending.size(); ++i) {
    bytes = (bytes + align - 1) / align * align;
    *targets[i] = {bytes, pending[i].rows, pending[i].cols};
    bytes += pending[i].values.size() * sizeof(float);
  }
  buffer_ = context.create_buffer(std::max<VkDeviceSize>(bytes, 4));
  vk::fill_buffer(context, buffer_, bytes, [&](std::byte* dst) {
    for (size_t i = 0; i < pending.size(); ++i)
      std::memcpy(dst + targets[i]->offset, pending[i].values.data(), pending[i].values.size() * sizeof(float));
  });
}

vk::TensorView DeviceWeights::matrix(const WeightRef& ref) const {
  const Placed& p = blocks_.at(key_of(ref));
  return {&buffer_, p.offset, {p.rows, p.cols}, vk::ElementType::float32};
}

vk::TensorView DeviceWeights::vector(const WeightRef& ref) const {
  const Placed& p = blocks_.at(key_of(ref));
  return {&buffer_, p.offset, {p.rows * p.cols}, vk::ElementType::float32};
}

vk::TensorView DeviceWeights::stacked_tables(size_t op) const {
  const Placed& p = stacks_.at(op).placed;
  return {&buffer_, p.offset, {p.rows, p.cols}, vk::ElementType::float32};
}

}  // namespace kpe::model
