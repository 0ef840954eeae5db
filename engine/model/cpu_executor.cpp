#include "engine/model/cpu_executor.h"

#include <algorithm>
#include <cstring>

#include "engine/base/error.h"
#include "engine/decode/decode_ops.h"
#include "engine/decode/positional_encoding.h"
#include "engine/model/weight_block.h"

namespace kpe::model {
namespace {

constexpr int kLayouts = 5;
int index_of(Layout layout) { return static_cast<int>(layout); }

}  // namespace

CpuExecutor::CpuExecutor(const Graph& graph, const std::map<std::string, Tensor>& weights, ThreadPool& pool,
                         int64_t chunk_frames, RowBlocks blocks)
    : graph_(graph), weights_(weights), pool_(pool), chunk_frames_(std::max<int64_t>(chunk_frames, 1)),
      blocks_(blocks) {
  check_graph(graph_, weights_);
  for (const Op& op : graph_.ops) {
    OpWeights& w = op_weights_.emplace_back();
    if (!op.weight.empty()) w.weight = resolve(op.weight);
    if (!op.bias.empty()) w.bias = resolve(op.bias);
    for (const WeightRef& table : op.tables) w.tables.push_back(resolve(table));
    if (op.kind == OpKind::add_positions && !op.positions.sinusoidal) w.tables.push_back(resolve(op.positions.learned));
  }
  buffers_.resize(graph_.values.size());
  data_.resize(graph_.values.size());
}

CpuExecutor::Matrix CpuExecutor::resolve(const WeightRef& ref) {
  const WeightBlock b = resolve_weight(graph_, weights_, ref, "cpu executor");
  if (b.contiguous()) return {b.data(), b.rows};
  owned_.push_back(b.values());
  return {owned_.back().data(), b.rows};
}

const std::vector<int64_t>& CpuExecutor::offsets(ValueId v) const {
  return chunk_.offsets[index_of(graph_.values[v].layout)];
}

void CpuExecutor::run(const ModelBatch& batch, std::span<float* const> outputs) {
  if (outputs.size() != graph_.outputs.size())
    throw Error("cpu executor: " + std::to_string(outputs.size()) + " outputs for a graph of " +
                std::to_string(graph_.outputs.size()));
  const int64_t n = batch.count();
  std::array<int64_t, kLayouts> first{};
  int64_t begin = 0;
  while (begin < n) {
    int64_t end = begin, tokens = 0;
    auto tokens_of = [&](int64_t s) { return rows_per_sequence(graph_, Layout::tokens, batch.lengths[s]); };
    while (end < n && (end == begin || tokens + tokens_of(end) <= chunk_frames_)) tokens += tokens_of(end++);
    chunk_.begin = begin;
    chunk_.end = end;
    for (int l = 0; l < kLayouts; ++l) {
      std::vector<int64_t>& o = chunk_.offsets[l];
      o.assign(1, 0);
      for (int64_t s = begin; s < end; ++s)
        o.push_back(o.back() + rows_per_sequence(graph_, static_cast<Layout>(l), batch.lengths[s]));
      chunk_.first_row[l] = first[l];
    }
    run_chunk(batch, outputs);
    for (int l = 0; l < kLayouts; ++l) first[l] += chunk_.offsets[l].back();
    begin = end;
  }
}

void CpuExecutor::bind_values(const ModelBatch& batch, std::span<float* const> outputs) {
  for (size_t v = 0; v < graph_.values.size(); ++v) {
    const Value& value = graph_.values[v];
    const auto output = std::find(graph_.outputs.begin(), graph_.outputs.end(), static_cast<ValueId>(v));
    if (output != graph_.outputs.end()) {
      data_[v] = outputs[output - graph_.outputs.begin()] + chunk_.first_row[index_of(value.layout)] * value.width;
      continue;
    }
    const size_t size = rows(static_cast<ValueId>(v)) * value.width;
    if (buffers_[v].size() < size) buffers_[v].resize(size);
    data_[v] = buffers_[v].data();
  }
  auto fill = [&](ValueId v, const float* source, const char* what) {
    if (v == kNoValue) return;
    if (source == nullptr) throw Error(std::string("cpu executor: the batch has no ") + what);
    const Value& value = graph_.values[v];
    std::memcpy(data_[v], source + chunk_.first_row[index_of(value.layout)] * value.width,
                sizeof(float) * rows(v) * value.width);
  };
  fill(graph_.frames_input, batch.frames, "frames");
  fill(graph_.memory_input, batch.memory, "memory");
}

void CpuExecutor::run_chunk(const ModelBatch& batch, std::span<float* const> outputs) {
  bind_values(batch, outputs);
  for (size_t i = 0; i < graph_.ops.size(); ++i) run_op(graph_.ops[i], op_weights_[i], batch);
}

void CpuExecutor::run_op(const Op& op, const OpWeights& w, const ModelBatch& batch) {
  const int64_t width = graph_.values[op.y].width;
  switch (op.kind) {
    case OpKind::linear: return linear(op, w);
    case OpKind::layer_norm:
      return decode::layer_norm(data_[op.x], rows(op.x), width, w.weight.data, w.bias.data, op.eps, data_[op.y],
                                pool_);
    case OpKind::self_attention:
      return decode::self_attention(data_[op.x], offsets(op.x), width, op.heads, data_[op.y], pool_);
    case OpKind::cross_attention:
      return decode::cross_attention(data_[op.x], offsets(op.x), data_[op.b], graph_.memory_tokens, width, op.heads,
                                     data_[op.y], pool_);
    case OpKind::add_sequence_rows:
      return decode::add_sequence_rows(data_[op.x], offsets(op.x), width, data_[op.b], data_[op.y]);
    case OpKind::add_label_rows: return add_label_rows(op, w, batch);
    case OpKind::prefix_rows: return prefix_rows(op, w, batch);
    case OpKind::prepend: return prepend(op);
    case OpKind::add_positions: return add_positions(op, w);
    case OpKind::take_row: return take_row(op);
  }
}

void CpuExecutor::linear(const Op& op, const OpWeights& w) {
  const int64_t in = graph_.values[op.x].width, out = graph_.values[op.y].width;
  const float* residual = op.residual == kNoValue ? nullptr : data_[op.residual];
  if (blocks_ == RowBlocks::per_sequence)
    decode::linear_sequences(data_[op.x], offsets(op.x), in, w.weight.data, w.bias.data, out, op.activation, residual,
                             data_[op.y], pool_);
  else
    decode::linear(data_[op.x], rows(op.x), in, w.weight.data, w.bias.data, out, op.activation, residual, data_[op.y],
                   pool_);
}

int64_t CpuExecutor::label(const ModelBatch& batch, int64_t s, int64_t table_rows) const {
  if (batch.labels.empty()) throw Error("cpu executor: the graph reads labels, and the batch has none");
  const int64_t l = batch.labels[chunk_.begin + s];
  if (l < 0 || l >= table_rows)
    throw Error("cpu executor: label " + std::to_string(l) + " of sequence " + std::to_string(chunk_.begin + s) +
                " is outside the table's " + std::to_string(table_rows) + " rows");
  return l;
}

// x + table[label] on every row of each sequence; x itself without labels.
void CpuExecutor::add_label_rows(const Op& op, const OpWeights& w, const ModelBatch& batch) {
  const int64_t width = graph_.values[op.y].width;
  const std::vector<int64_t>& o = offsets(op.x);
  const float* x = data_[op.x];
  float* y = data_[op.y];
  if (batch.labels.empty()) {
    if (y != x) std::memcpy(y, x, sizeof(float) * o.back() * width);
    return;
  }
  for (size_t s = 0; s + 1 < o.size(); ++s) {
    const float* add = w.weight.data + label(batch, s, w.weight.rows) * width;
    for (int64_t r = o[s]; r < o[s + 1]; ++r)
      for (int64_t c = 0; c < width; ++c) y[r * width + c] = x[r * width + c] + add[c];
  }
}

void CpuExecutor::prefix_rows(const Op& op, const OpWeights& w, const ModelBatch& batch) {
  const int64_t width = graph_.values[op.y].width, sequences = chunk_.end - chunk_.begin;
  float* y = data_[op.y];
  for (int64_t s = 0; s < sequences; ++s)
    for (size_t p = 0; p < w.tables.size(); ++p) {
      const int64_t row = op.labelled[p] ? label(batch, s, w.tables[p].rows) : 0;
      std::memcpy(y + (s * w.tables.size() + p) * width, w.tables[p].data + row * width, sizeof(float) * width);
    }
}

void CpuExecutor::prepend(const Op& op) {
  const int64_t width = graph_.values[op.y].width;
  const std::vector<int64_t>&prefix = offsets(op.x), &frames = offsets(op.b), &tokens = offsets(op.y);
  for (size_t s = 0; s + 1 < tokens.size(); ++s) {
    const int64_t p = prefix[s + 1] - prefix[s], f = frames[s + 1] - frames[s];
    std::memcpy(data_[op.y] + tokens[s] * width, data_[op.x] + prefix[s] * width, sizeof(float) * p * width);
    std::memcpy(data_[op.y] + (tokens[s] + p) * width, data_[op.b] + frames[s] * width, sizeof(float) * f * width);
  }
}

const float* CpuExecutor::sinusoidal(int64_t width, int64_t positions) {
  std::vector<float>& table = sinusoidal_[width];
  if (static_cast<int64_t>(table.size()) < positions * width)
    table = decode::sinusoidal_encoding(positions, static_cast<int>(width));
  return table.data();
}

// Position t of a sequence's rows is row t of the table.
void CpuExecutor::add_positions(const Op& op, const OpWeights& w) {
  const int64_t width = graph_.values[op.y].width;
  const std::vector<int64_t>& o = offsets(op.y);
  int64_t longest = 0;
  for (size_t s = 0; s + 1 < o.size(); ++s) longest = std::max(longest, o[s + 1] - o[s]);
  const float* table = w.tables.empty() ? sinusoidal(width, longest) : w.tables[0].data;
  if (!w.tables.empty() && longest > w.tables[0].rows)
    throw Error("cpu executor: a sequence of " + std::to_string(longest) + " rows is longer than the " +
                std::to_string(w.tables[0].rows) + " positions of " + op.positions.learned.tensor);
  float* y = data_[op.y];
  for (size_t s = 0; s + 1 < o.size(); ++s) {
    const int64_t first = o[s] * width, count = (o[s + 1] - o[s]) * width;
    if (op.x == kNoValue) {
      // Zeros plus the table: the table's rows themselves.
      std::memcpy(y + first, table, sizeof(float) * count);
    } else {
      const float* x = data_[op.x] + first;
      for (int64_t i = 0; i < count; ++i) y[first + i] = x[i] + table[i];
    }
  }
}

void CpuExecutor::take_row(const Op& op) {
  const int64_t width = graph_.values[op.y].width;
  const std::vector<int64_t>& o = offsets(op.x);
  for (size_t s = 0; s + 1 < o.size(); ++s)
    std::memcpy(data_[op.y] + s * width, data_[op.x] + (o[s] + op.index) * width, sizeof(float) * width);
}

}  // namespace kpe::model
