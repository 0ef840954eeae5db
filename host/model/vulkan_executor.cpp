#include "host/model/vulkan_executor.h"

#include <algorithm>
#include <cstring>

#include "engine/base/error.h"
#include "engine/decode/positional_encoding.h"
#include "host/decode/ops/op_support.h"
#include "host/model/value_buffers.h"
#include "host/pipeline/batch_plan.h"
#include "host/vulkan/buffer_growth.h"
#include "host/vulkan/command_sequence.h"
#include "host/vulkan/dispatch_limits.h"
#include "host/vulkan/host_access.h"

namespace kpe::model {
namespace {

using vk::ElementType;

// Replaces `buffer` when it is too small; says whether it did (a recording
// that binds it is then stale). A replacement is always larger, whereas a
// handle value may be reused by the driver.
bool grow(vk::Context& context, vk::Buffer& buffer, VkDeviceSize bytes) {
  const VkDeviceSize before = buffer.size();
  vk::grow_to_fit(context, buffer, bytes);
  return buffer.size() != before;
}

size_t layout_index(Layout layout) { return static_cast<size_t>(layout); }

}  // namespace

struct VulkanExecutor::Slot {
  explicit Slot(vk::Context& context, int buffers) : values(buffers), sequence(context, 2) {}
  std::vector<vk::Buffer> values;  // by value_buffers.h's numbering
  // uint32 contents filled per submission: each layout's offsets, then each
  // op's index arrays, at these byte offsets.
  vk::Buffer words;
  std::array<VkDeviceSize, kLayouts> offsets_at{};
  std::vector<std::vector<VkDeviceSize>> indices_at;
  vk::CommandSequence sequence;
  Shape recorded;  // sequences 0: nothing recorded
  int64_t tables_version = -1;
  uint32_t start = 0, end = 0;  // timestamp indices
  bool pending = false;
  int64_t first = 0;                       // the submission's first sequence in the batch
  std::array<int64_t, kLayouts> rows{};  // its rows of each layout
};

VulkanExecutor::VulkanExecutor(vk::Context& context, Graph graph, const std::map<std::string, Tensor>& weights,
                               int64_t max_rows_per_submission)
    : context_(context),
      graph_((check_graph(graph, weights), std::move(graph))),
      linear_(context),
      layer_norm_(context),
      self_attention_(context),
      cross_attention_(context),
      add_rows_(context),
      indexed_rows_(context),
      weights_(context, graph_, weights) {
  row_tables_.resize(graph_.ops.size());
  learned_rows_.assign(graph_.ops.size(), 0);
  for (size_t i = 0; i < graph_.ops.size(); ++i) {
    const Op& op = graph_.ops[i];
    RowTables& tables = row_tables_[i];
    if (op.kind == OpKind::prefix_rows) {
      tables.starts = weights_.table_starts(i);
      const int64_t stacked = weights_.stacked_tables(i).shape[0];
      for (size_t p = 0; p < tables.starts.size(); ++p)
        tables.rows.push_back((p + 1 < tables.starts.size() ? tables.starts[p + 1] : stacked) - tables.starts[p]);
    } else if (op.kind == OpKind::add_label_rows) {
      tables = {{0}, {weights_.matrix(op.weight).shape[0]}};
    } else if (op.kind == OpKind::add_positions && !op.positions.sinusoidal) {
      learned_rows_[i] = weights_.matrix(op.positions.learned).shape[0];
    }
  }
  buffer_of_ = share_value_buffers(graph_);
  for (int b : buffer_of_) buffers_ = std::max(buffers_, b + 1);
  // The widest value bounds the rows of one submission, within
  // maxStorageBufferRange and 32-bit element indices; the ops' dispatches of
  // at most width invocations per row fit with it.
  int64_t widest = 1;
  for (const Value& v : graph_.values) widest = std::max(widest, v.width);
  const vk::BindingFootprint footprint{static_cast<uint64_t>(widest) * sizeof(float), sizeof(float), 0};
  const int64_t limit = vk::max_items_per_dispatch(context.info(), {&footprint, 1}, decode::kOpLocalSize);
  max_rows_ = std::min(limit, max_rows_per_submission > 0 ? max_rows_per_submission : kDefaultMaxRows);
  if (max_rows_ < 1) throw DeviceError("vulkan executor: device limits leave no room for one row");
  for (auto& slot : slots_) slot = std::make_unique<Slot>(context_, buffers_);
}

VulkanExecutor::~VulkanExecutor() {
  for (auto& slot : slots_) slot.reset();  // before the context they belong to
}

std::string VulkanExecutor::device_name() const {
  return "vulkan:" + std::to_string(context_.info().index) + " (" + context_.info().name + ")";
}

void VulkanExecutor::run(const ModelBatch& batch, std::span<float* const> outputs) {
  times_ = {};
  // A submission left over from a run() that threw is waited for and dropped.
  for (auto& slot : slots_) {
    if (slot->pending) slot->sequence.wait();
    slot->pending = false;
  }
  if (outputs.size() != graph_.outputs.size())
    throw Error("vulkan executor: " + std::to_string(outputs.size()) + " outputs for a graph of " +
                std::to_string(graph_.outputs.size()));
  if (!batch.labels.empty() && batch.labels.size() != batch.lengths.size())
    throw Error("vulkan executor: " + std::to_string(batch.labels.size()) + " labels for " +
                std::to_string(batch.count()) + " sequences");
  if ((graph_.frames_input != kNoValue && batch.frames == nullptr) ||
      (graph_.memory_input != kNoValue && batch.memory == nullptr))
    throw Error("vulkan executor: the batch lacks the graph's frames or memory");
  int64_t longest = 0;
  for (int64_t s = 0; s < batch.count(); ++s) {
    if (batch.lengths[s] < 1)
      throw Error("vulkan executor: sequence " + std::to_string(s) + " has " + std::to_string(batch.lengths[s]) +
                  " frames, not at least 1");
    longest = std::max(longest, batch.lengths[s]);
  }
  if (batch.count() == 0) return;
  const int64_t positions = graph_.prefix_tokens + longest;
  for (size_t i = 0; i < graph_.ops.size(); ++i)
    if (learned_rows_[i] > 0 && rows_per_sequence(graph_, graph_.values[graph_.ops[i].y].layout, longest) > learned_rows_[i])
      throw Error("graph op " + std::to_string(i) + ": a sequence of " + std::to_string(longest) +
                  " frames needs more positions than the table's " + std::to_string(learned_rows_[i]));
  grow_position_tables(positions);

  // Whole sequences per submission, each costing the rows of its widest layout.
  std::vector<int64_t> costs(batch.lengths.size());
  for (size_t s = 0; s < costs.size(); ++s)
    costs[s] = std::max({graph_.prefix_tokens + batch.lengths[s], graph_.memory_tokens, int64_t{1}});
  const std::vector<SequenceRange> groups = plan_batches(costs, max_rows_);
  batch_offsets_ = layout_offsets(graph_, batch.lengths);
  for (size_t k = 0; k < groups.size(); ++k) {
    Slot& slot = *slots_[k % 2];
    collect(slot, outputs);
    submit(slot, batch, groups[k].first, groups[k].count);
  }
  for (size_t k = groups.size(); k < groups.size() + 2; ++k) collect(*slots_[k % 2], outputs);
}

void VulkanExecutor::grow_position_tables(int64_t positions) {
  if (positions <= sinusoid_rows_) return;
  // Doubling, so that a stream of growing sequences replaces the tables (and
  // re-records) a few times only; a row does not depend on the table's length.
  const int64_t rows = std::max(positions, 2 * sinusoid_rows_);
  for (const Op& op : graph_.ops) {
    if (op.kind != OpKind::add_positions || !op.positions.sinusoidal) continue;
    const int64_t width = graph_.values[op.y].width;
    const std::vector<float> table = decode::sinusoidal_encoding(rows, static_cast<int>(width));
    vk::Buffer& buffer = sinusoids_[width];
    buffer = context_.create_buffer(table.size() * sizeof(float));
    context_.upload(buffer, table.data(), table.size() * sizeof(float));
  }
  sinusoid_rows_ = rows;
  ++tables_version_;
}

void VulkanExecutor::submit(Slot& slot, const ModelBatch& batch, int64_t first, int64_t count) {
  const std::span<const int64_t> lengths = batch.lengths.subspan(first, count);
  const std::span<const int64_t> labels = batch.labels.empty() ? batch.labels : batch.labels.subspan(first, count);
  const SubmissionRows rows = submission_rows(graph_, lengths, labels, row_tables_);
  const Shape shape{count, rows.rows(Layout::frames), rows.longest, rows.labelled};

  bool replaced = false;
  std::vector<VkDeviceSize> bytes(buffers_, 0);
  for (size_t v = 0; v < graph_.values.size(); ++v)
    if (buffer_of_[v] >= 0)
      bytes[buffer_of_[v]] = std::max<VkDeviceSize>(
          bytes[buffer_of_[v]], rows.rows(graph_.values[v].layout) * graph_.values[v].width * sizeof(float));
  for (int b = 0; b < buffers_; ++b) replaced = grow(context_, slot.values[b], bytes[b]) || replaced;

  // The words: offsets of every layout, then every op's indices, each where a binding may start.
  const VkDeviceSize align = std::max<VkDeviceSize>(context_.info().min_storage_buffer_offset_alignment, 4);
  VkDeviceSize words = 0;
  const auto place = [&](size_t count_of_words) {
    words = (words + align - 1) / align * align;
    const VkDeviceSize at = words;
    words += count_of_words * sizeof(uint32_t);
    return at;
  };
  for (size_t l = 0; l < kLayouts; ++l) slot.offsets_at[l] = place(rows.offsets[l].size());
  slot.indices_at.assign(graph_.ops.size(), {});
  for (size_t i = 0; i < graph_.ops.size(); ++i)
    for (const std::vector<uint32_t>& index : rows.indices[i]) slot.indices_at[i].push_back(place(index.size()));
  replaced = grow(context_, slot.words, words) || replaced;
  vk::fill_buffer(context_, slot.words, words, [&](std::byte* dst) {
    for (size_t l = 0; l < kLayouts; ++l)
      for (size_t s = 0; s < rows.offsets[l].size(); ++s) {
        const uint32_t word = static_cast<uint32_t>(rows.offsets[l][s]);
        std::memcpy(dst + slot.offsets_at[l] + s * sizeof(uint32_t), &word, sizeof(word));
      }
    for (size_t i = 0; i < graph_.ops.size(); ++i)
      for (size_t j = 0; j < rows.indices[i].size(); ++j)
        std::memcpy(dst + slot.indices_at[i][j], rows.indices[i][j].data(),
                    rows.indices[i][j].size() * sizeof(uint32_t));
  });

  // The inputs: this submission's frames and memory rows.
  const auto fill_input = [&](ValueId v, const float* all, Layout layout) {
    if (v == kNoValue) return;
    const int64_t width = graph_.values[v].width;
    const float* from = all + batch_offsets_[layout_index(layout)][first] * width;
    const size_t input_bytes = rows.rows(layout) * width * sizeof(float);
    vk::fill_buffer(context_, slot.values[buffer_of_[v]], input_bytes,
                    [&](std::byte* dst) { std::memcpy(dst, from, input_bytes); });
  };
  fill_input(graph_.frames_input, batch.frames, Layout::frames);
  fill_input(graph_.memory_input, batch.memory, Layout::memory);

  // The recorded commands bind the slot's buffers and bake in the shapes;
  // the offsets and the longest sequence were checked when they were recorded.
  const Shape& r = slot.recorded;
  if (replaced || slot.tables_version != tables_version_ || r.sequences != shape.sequences ||
      r.frames != shape.frames || r.labelled != shape.labelled || r.longest < shape.longest) {
    record(slot, shape, rows);
    ++times_.recordings;
  }
  slot.sequence.submit();
  slot.pending = true;
  slot.first = first;
  for (size_t l = 0; l < kLayouts; ++l) slot.rows[l] = rows.offsets[l].back();
  ++times_.submissions;
}

void VulkanExecutor::record(Slot& slot, const Shape& shape, const SubmissionRows& rows) {
  slot.recorded = {};
  vk::CommandSequence& seq = slot.sequence;
  seq.begin();
  const bool timed = context_.timestamps_supported();
  if (timed) slot.start = seq.write_timestamp();
  for (size_t i = 0; i < graph_.ops.size(); ++i) record_op(slot, i, rows);
  if (timed) slot.end = seq.write_timestamp();
  slot.recorded = shape;
  slot.tables_version = tables_version_;
}

void VulkanExecutor::record_op(Slot& slot, size_t i, const SubmissionRows& rows) {
  const Op& op = graph_.ops[i];
  vk::CommandSequence& seq = slot.sequence;
  const auto value = [&](ValueId v) {
    const Value& x = graph_.values[v];
    return vk::TensorView{&slot.values[buffer_of_[v]], 0, {rows.rows(x.layout), x.width}, ElementType::float32};
  };
  const auto offsets = [&](ValueId v) {
    const size_t l = layout_index(graph_.values[v].layout);
    return vk::TensorView{&slot.words, slot.offsets_at[l], {static_cast<int64_t>(rows.offsets[l].size())},
                          ElementType::uint32};
  };
  const auto index = [&](size_t j) {
    return vk::TensorView{&slot.words, slot.indices_at[i][j], {static_cast<int64_t>(rows.indices[i][j].size())},
                          ElementType::uint32};
  };
  const vk::TensorView y = value(op.y);
  switch (op.kind) {
    case OpKind::linear: {
      const vk::TensorView bias = op.bias.empty() ? vk::TensorView{} : weights_.vector(op.bias);
      const vk::TensorView residual = op.residual == kNoValue ? vk::TensorView{} : value(op.residual);
      linear_.record(seq, value(op.x), weights_.matrix(op.weight), op.bias.empty() ? nullptr : &bias, op.activation,
                     op.residual == kNoValue ? nullptr : &residual, y);
      break;
    }
    case OpKind::layer_norm:
      layer_norm_.record(seq, value(op.x), weights_.vector(op.weight), weights_.vector(op.bias), op.eps, y);
      break;
    case OpKind::self_attention:
      self_attention_.record(seq, value(op.x), offsets(op.x), rows.of(graph_.values[op.x].layout), op.heads, y);
      break;
    case OpKind::cross_attention:
      cross_attention_.record(seq, value(op.x), offsets(op.x), value(op.b), graph_.memory_tokens, op.heads, y);
      break;
    case OpKind::add_sequence_rows:
      add_rows_.record(seq, value(op.x), offsets(op.x), value(op.b), y);
      break;
    case OpKind::add_label_rows:
      if (rows.labelled) {
        const vk::TensorView x = value(op.x);
        indexed_rows_.gather(seq, weights_.matrix(op.weight), index(0), &x, y);
      } else if (op.y != op.x && y.bytes() > 0) {
        // Without labels y is x: a copy between compute ops.
        seq.barrier(vk::Barrier::ComputeToTransfer);
        seq.copy(*value(op.x).buffer, slot.values[buffer_of_[op.y]], y.bytes());
        seq.barrier(vk::Barrier::TransferToCompute);
      }
      break;
    case OpKind::prefix_rows:
      indexed_rows_.gather(seq, weights_.stacked_tables(i), index(0), nullptr, y);
      break;
    case OpKind::prepend:
      indexed_rows_.scatter(seq, value(op.x), index(0), y);
      indexed_rows_.scatter(seq, value(op.b), index(1), y);
      break;
    case OpKind::add_positions: {
      const vk::TensorView table =
          op.positions.sinusoidal
              ? vk::TensorView{&sinusoids_.at(y.shape[1]), 0, {sinusoid_rows_, y.shape[1]}, ElementType::float32}
              : weights_.matrix(op.positions.learned);
      const vk::TensorView x = op.x == kNoValue ? vk::TensorView{} : value(op.x);
      indexed_rows_.gather(seq, table, index(0), op.x == kNoValue ? nullptr : &x, y);
      break;
    }
    case OpKind::take_row:
      indexed_rows_.gather(seq, value(op.x), index(0), nullptr, y);
      break;
  }
}

void VulkanExecutor::collect(Slot& slot, std::span<float* const> outputs) {
  if (!slot.pending) return;
  slot.sequence.wait();
  slot.pending = false;
  if (context_.timestamps_supported()) times_.kernel_seconds += slot.sequence.elapsed_seconds(slot.start, slot.end);
  for (size_t o = 0; o < graph_.outputs.size(); ++o) {
    const Value& v = graph_.values[graph_.outputs[o]];
    const size_t l = layout_index(v.layout);
    const size_t bytes = slot.rows[l] * v.width * sizeof(float);
    if (bytes > 0)
      context_.download(slot.values[buffer_of_[graph_.outputs[o]]],
                        outputs[o] + batch_offsets_[l][slot.first] * v.width, bytes);
  }
}

}  // namespace kpe::model
