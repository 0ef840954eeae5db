// The CPU executor of a model graph (graph.h): each op on its decode_ops.h
// kernel over the packed rows of a chunk of whole sequences, chunk after
// chunk, on the engine's thread pool.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "engine/base/thread_pool.h"
#include "engine/model/executor.h"
#include "engine/model/graph.h"

namespace kpe::model {

// How the products block their rows. chunk: blocks over the whole chunk,
// sized for the threads (the fastest; a row's rounding may depend on the
// rows around it, as the decoders' always did). per_sequence: each sequence's
// rows in products of their own, so that a sequence's values are
// bit-identical alone or in any batch, with any chunk size or threads (the
// encoders promise it).
enum class RowBlocks { chunk, per_sequence };

class CpuExecutor final : public Executor {
 public:
  // Whole sequences are grouped into chunks of up to chunk_frames token rows
  // (a longer sequence makes a chunk of its own), which bounds the working
  // memory (one buffer per value of the graph, of a chunk's rows) and keeps
  // it in cache. The graph is checked against the weights (check_graph);
  // weight blocks that are not contiguous are copied once, here. `weights`
  // and `pool` must outlive the executor.
  CpuExecutor(const Graph& graph, const std::map<std::string, Tensor>& weights, ThreadPool& pool,
              int64_t chunk_frames = 1024, RowBlocks blocks = RowBlocks::chunk);

  std::string device_name() const override { return "cpu"; }
  void run(const ModelBatch& batch, std::span<float* const> outputs) override;

 private:
  // An op's weights, resolved: matrices in place or in owned_.
  struct Matrix {
    const float* data = nullptr;
    int64_t rows = 0;
  };
  struct OpWeights {
    Matrix weight, bias;
    std::vector<Matrix> tables;  // prefix_rows; add_positions' learned table
  };
  // Where a chunk is: its sequences [begin, end) of the batch and, per
  // layout, the offsets of its sequences' rows and its first row in the batch.
  struct Chunk {
    int64_t begin = 0, end = 0;
    std::array<std::vector<int64_t>, 5> offsets;
    std::array<int64_t, 5> first_row{};
  };

  Matrix resolve(const WeightRef& ref);
  const std::vector<int64_t>& offsets(ValueId v) const;
  int64_t rows(ValueId v) const { return offsets(v).back(); }
  // The chunk's rows of every value: caller memory for outputs, buffers_ otherwise.
  void bind_values(const ModelBatch& batch, std::span<float* const> outputs);
  void run_chunk(const ModelBatch& batch, std::span<float* const> outputs);
  void run_op(const Op& op, const OpWeights& w, const ModelBatch& batch);
  void linear(const Op& op, const OpWeights& w);
  void add_label_rows(const Op& op, const OpWeights& w, const ModelBatch& batch);
  void prefix_rows(const Op& op, const OpWeights& w, const ModelBatch& batch);
  void prepend(const Op& op);
  void add_positions(const Op& op, const OpWeights& w);
  void take_row(const Op& op);
  int64_t label(const ModelBatch& batch, int64_t s, int64_t table_rows) const;
  // The sinusoidal table of `width`, at least `positions` rows.
  const float* sinusoidal(int64_t width, int64_t positions);

  const Graph graph_;
  const std::map<std::string, Tensor>& weights_;
  ThreadPool& pool_;
  int64_t chunk_frames_;
  RowBlocks blocks_;
  std::vector<OpWeights> op_weights_;
  std::vector<std::vector<float>> owned_;  // copies of blocks that are not contiguous
  std::map<int64_t, std::vector<float>> sinusoidal_;  // by width, grown to the longest sequence seen
  Chunk chunk_;
  std::vector<std::vector<float>> buffers_;  // one per value, grown to the largest chunk
  std::vector<float*> data_;                 // each value's rows in this chunk
};

}  // namespace kpe::model
