// A model graph (engine/model/graph.h) on a Vulkan device, on the ops of
// host/decode/ops/: the weights live on the device from construction
// (device_weights.h); a batch is split into submissions of whole sequences
// whose rows fit the device limits (every value's binding within
// maxStorageBufferRange: the widest value bounds the rows of one
// submission), each recording every op of the graph into one command
// sequence over one device buffer per value (values whose lives do not
// overlap share one, value_buffers.h). Two slots alternate so that the host
// packs submission k+1 and reads k-1 while the device computes k. A slot's
// recording is submitted again while the shapes it was recorded for repeat:
// the offsets, row indices (submission_rows.h) and inputs it reads are
// buffer contents, refilled per submission.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/model/executor.h"
#include "host/decode/ops/add_sequence_rows_op.h"
#include "host/decode/ops/cross_attention_op.h"
#include "host/decode/ops/indexed_rows_op.h"
#include "host/decode/ops/layer_norm_op.h"
#include "host/decode/ops/linear_op.h"
#include "host/decode/ops/self_attention_op.h"
#include "host/model/device_weights.h"
#include "host/model/submission_rows.h"
#include "host/vulkan/buffer.h"
#include "host/vulkan/context.h"

namespace kpe::model {

struct VulkanRunTimes {
  double kernel_seconds = 0;  // device time of the submissions (timestamps; 0 without them)
  int64_t submissions = 0;
  int64_t recordings = 0;     // submissions that had to record their commands
};

class VulkanExecutor final : public Executor {
 public:
  // Rows of the widest layout one submission packs by default: for the
  // paper's decoder (d_model 256, ff 1024) about 185 MB of activations per
  // slot, and a few submissions per large batch, so that packing and reading
  // overlap the device.
  static constexpr int64_t kDefaultMaxRows = 16384;

  // `graph` is checked against `weights` (check_graph) and copied; the
  // weights are uploaded and not kept. `max_rows_per_submission` <= 0: as
  // many as the device limits allow, at most kDefaultMaxRows. `context`
  // must outlive the executor.
  VulkanExecutor(vk::Context& context, Graph graph, const std::map<std::string, Tensor>& weights,
                 int64_t max_rows_per_submission = 0);
  ~VulkanExecutor() override;

  std::string device_name() const override;
  void run(const ModelBatch& batch, std::span<float* const> outputs) override;

  const Graph& graph() const { return graph_; }
  int64_t max_rows_per_submission() const { return max_rows_; }
  // Times of the last run().
  const VulkanRunTimes& last_times() const { return times_; }

 private:
  struct Slot;
  struct Shape {
    int64_t sequences = 0, frames = 0, longest = 0;
    bool labelled = false;
  };

  void submit(Slot& slot, const ModelBatch& batch, int64_t first, int64_t count);
  void record(Slot& slot, const Shape& shape, const SubmissionRows& rows);
  void record_op(Slot& slot, size_t i, const SubmissionRows& rows);
  // Each sinusoidal table [positions, width] the graph's add_positions read,
  // grown to `positions` rows (no submission may be in flight).
  void grow_position_tables(int64_t positions);
  void collect(Slot& slot, std::span<float* const> outputs);

  vk::Context& context_;
  Graph graph_;
  decode::LinearOp linear_;
  decode::LayerNormOp layer_norm_;
  decode::SelfAttentionOp self_attention_;
  decode::CrossAttentionOp cross_attention_;
  decode::AddSequenceRowsOp add_rows_;
  decode::IndexedRowsOp indexed_rows_;
  DeviceWeights weights_;
  std::vector<RowTables> row_tables_;  // per op
  std::vector<int64_t> learned_rows_;  // per op: a learned positional table's rows
  std::vector<int> buffer_of_;         // per value
  int buffers_ = 0;
  int64_t max_rows_ = 0;
  std::map<int64_t, vk::Buffer> sinusoids_;  // by width
  int64_t sinusoid_rows_ = 0;
  int64_t tables_version_ = 0;  // bumped when a sinusoidal table is replaced
  std::array<std::vector<int64_t>, kLayouts> batch_offsets_;  // of the batch run() runs
  std::array<std::unique_ptr<Slot>, 2> slots_;
  VulkanRunTimes times_;
};

}  // namespace kpe::model
