#include "engine/model/graph.h"

#include <utility>

#include "engine/base/error.h"
#include "engine/model/weight_block.h"

namespace kpe::model {

ValueId Graph::add_value(std::string name, Layout layout, int64_t width) {
  values.push_back({std::move(name), layout, width});
  return static_cast<ValueId>(values.size()) - 1;
}

Op& Graph::add(OpKind kind, ValueId y) {
  Op& op = ops.emplace_back();
  op.kind = kind;
  op.y = y;
  return op;
}

int64_t rows_per_sequence(const Graph& graph, Layout layout, int64_t length) {
  switch (layout) {
    case Layout::frames: return length;
    case Layout::tokens: return graph.prefix_tokens + length;
    case Layout::prefix: return graph.prefix_tokens;
    case Layout::sequences: return 1;
    case Layout::memory: return graph.memory_tokens;
  }
  return 0;
}

const char* op_name(OpKind kind) {
  switch (kind) {
    case OpKind::linear: return "linear";
    case OpKind::layer_norm: return "layer_norm";
    case OpKind::self_attention: return "self_attention";
    case OpKind::cross_attention: return "cross_attention";
    case OpKind::add_sequence_rows: return "add_sequence_rows";
    case OpKind::add_label_rows: return "add_label_rows";
    case OpKind::prefix_rows: return "prefix_rows";
    case OpKind::prepend: return "prepend";
    case OpKind::add_positions: return "add_positions";
    case OpKind::take_row: return "take_row";
  }
  return "?";
}

const char* layout_name(Layout layout) {
  switch (layout) {
    case Layout::frames: return "frames";
    case Layout::tokens: return "tokens";
    case Layout::prefix: return "prefix";
    case Layout::sequences: return "sequences";
    case Layout::memory: return "memory";
  }
  return "?";
}

namespace {

// The checks of one op, whose messages all start "graph op I (KIND -> Y)".
class OpCheck {
 public:
  OpCheck(const Graph& graph, const std::map<std::string, Tensor>& weights, const std::vector<bool>& written,
          size_t index)
      : graph_(graph), weights_(weights), written_(written), op_(graph.ops[index]) {
    what_ = "graph op " + std::to_string(index) + " (" + op_name(op_.kind) + " -> " +
            (valid(op_.y) ? graph.values[op_.y].name : std::string("?")) + ")";
  }

  [[noreturn]] void fail(const std::string& problem) const { throw Error(what_ + ": " + problem); }
  void require(bool ok, const std::string& problem) const {
    if (!ok) fail(problem);
  }

  bool valid(ValueId v) const { return v >= 0 && v < static_cast<ValueId>(graph_.values.size()); }
  const Value& value(ValueId v) const { return graph_.values[v]; }
  std::string described(ValueId v) const {
    const Value& x = value(v);
    return x.name + " [" + layout_name(x.layout) + ", " + std::to_string(x.width) + "]";
  }

  // An input the op reads: a value of the graph, written before it.
  const Value& input(ValueId v, const char* role) const {
    require(valid(v), std::string("its ") + role + " is not a value of the graph");
    require(written_[v], "reads " + value(v).name + " (its " + role + ") before anything writes it");
    return value(v);
  }
  void require_layout(ValueId v, Layout layout) const {
    require(value(v).layout == layout,
            described(v) + " is not in the " + layout_name(layout) + " layout that " + op_name(op_.kind) + " needs");
  }
  void require_width(ValueId v, int64_t width) const {
    require(value(v).width == width,
            described(v) + " is not " + std::to_string(width) + " wide as " + op_name(op_.kind) + " needs");
  }
  // Same rows and width as the output.
  void require_like_y(ValueId v, const char* role) const {
    input(v, role);
    require_layout(v, value(op_.y).layout);
    require_width(v, value(op_.y).width);
  }
  void require_distinct(ValueId v, const char* role) const {
    require(v != op_.y, std::string("writes its ") + role + " " + value(v).name + ", which it may not alias");
  }
  // A weight matrix of exactly [rows, cols] (rows < 0: any number of rows >= 1).
  void require_weight(const WeightRef& ref, int64_t rows, int64_t cols, const char* role) const {
    require(!ref.empty(), std::string("has no ") + role);
    const WeightBlock b = resolve_weight(graph_, weights_, ref, what_ + ": " + role);
    if ((rows >= 0 && b.rows != rows) || b.cols != cols)
      fail(std::string(role) + " " + ref.tensor + " is [" + std::to_string(b.rows) + ", " + std::to_string(b.cols) +
           "], expected [" + (rows >= 0 ? std::to_string(rows) : std::string("rows")) + ", " + std::to_string(cols) +
           "]");
  }
  const Op& op() const { return op_; }

 private:
  const Graph& graph_;
  const std::map<std::string, Tensor>& weights_;
  const std::vector<bool>& written_;
  const Op& op_;
  std::string what_;
};

bool one_row_per_sequence(const Graph& graph, Layout layout) {
  return layout == Layout::sequences || (layout == Layout::memory && graph.memory_tokens == 1);
}

void check_heads(const OpCheck& c, int64_t width) {
  c.require(c.op().heads >= 1 && width % c.op().heads == 0,
            std::to_string(c.op().heads) + " heads do not divide its width " + std::to_string(width));
}

void check_op(const Graph& graph, const OpCheck& c) {
  const Op& op = c.op();
  c.require(c.valid(op.y), "its output is not a value of the graph");
  const Value& y = c.value(op.y);
  switch (op.kind) {
    case OpKind::linear: {
      const Value& x = c.input(op.x, "input");
      c.require_distinct(op.x, "input");
      c.require_layout(op.x, y.layout);
      c.require_weight(op.weight, y.width, x.width, "weight");
      if (!op.bias.empty()) c.require_weight(op.bias, 1, y.width, "bias");
      if (op.residual != kNoValue) c.require_like_y(op.residual, "residual");
      break;
    }
    case OpKind::layer_norm:
      c.require_like_y(op.x, "input");
      c.require_weight(op.weight, 1, y.width, "gain");
      c.require_weight(op.bias, 1, y.width, "bias");
      c.require(op.eps > 0, "its eps is not positive");
      break;
    case OpKind::self_attention:
      c.input(op.x, "q | k | v");
      c.require_distinct(op.x, "q | k | v");
      c.require_layout(op.x, y.layout);
      c.require_width(op.x, 3 * y.width);
      check_heads(c, y.width);
      break;
    case OpKind::cross_attention:
      c.require_like_y(op.x, "query");
      c.require_distinct(op.x, "query");
      c.input(op.b, "k | v");
      c.require_distinct(op.b, "k | v");
      c.require_layout(op.b, Layout::memory);
      c.require_width(op.b, 2 * y.width);
      c.require(graph.memory_tokens >= 1, "the graph has no memory tokens");
      check_heads(c, y.width);
      break;
    case OpKind::add_sequence_rows:
      c.require_like_y(op.x, "input");
      c.input(op.b, "rows");
      c.require_distinct(op.b, "rows");
      c.require(one_row_per_sequence(graph, c.value(op.b).layout),
                c.described(op.b) + " does not hold one row per sequence");
      c.require_width(op.b, y.width);
      break;
    case OpKind::add_label_rows:
      c.require_like_y(op.x, "input");
      c.require_weight(op.weight, -1, y.width, "label table");
      break;
    case OpKind::prefix_rows:
      c.require_layout(op.y, Layout::prefix);
      c.require(static_cast<int64_t>(op.tables.size()) == graph.prefix_tokens &&
                    op.labelled.size() == op.tables.size(),
                "has " + std::to_string(op.tables.size()) + " tables and " + std::to_string(op.labelled.size()) +
                    " labelled flags for " + std::to_string(graph.prefix_tokens) + " prefix tokens");
      for (size_t p = 0; p < op.tables.size(); ++p)
        c.require_weight(op.tables[p], op.labelled[p] ? -1 : 1, y.width, "prefix table");
      break;
    case OpKind::prepend:
      c.require_layout(op.y, Layout::tokens);
      c.input(op.x, "prefix");
      c.require_layout(op.x, Layout::prefix);
      c.require_width(op.x, y.width);
      c.input(op.b, "frames");
      c.require_layout(op.b, Layout::frames);
      c.require_width(op.b, y.width);
      c.require_distinct(op.x, "prefix");
      c.require_distinct(op.b, "frames");
      break;
    case OpKind::add_positions:
      c.require(y.layout == Layout::tokens || y.layout == Layout::frames,
                c.described(op.y) + " is not in the tokens or frames layout that add_positions needs");
      if (op.x != kNoValue) c.require_like_y(op.x, "input");
      if (!op.positions.sinusoidal) c.require_weight(op.positions.learned, -1, y.width, "position table");
      break;
    case OpKind::take_row:
      c.require_layout(op.y, Layout::sequences);
      c.input(op.x, "input");
      c.require_distinct(op.x, "input");
      c.require_layout(op.x, Layout::tokens);
      c.require_width(op.x, y.width);
      // Every sequence has at least prefix_tokens + 1 token rows.
      c.require(op.index >= 0 && op.index <= graph.prefix_tokens,
                "row " + std::to_string(op.index) + " is not a row of every sequence");
      break;
  }
}

}  // namespace

void check_graph(const Graph& graph, const std::map<std::string, Tensor>& weights) {
  const auto n = static_cast<ValueId>(graph.values.size());
  std::vector<bool> written(n, false);
  auto check_input = [&](ValueId v, Layout layout, const char* role) {
    if (v == kNoValue) return;
    if (v < 0 || v >= n) throw Error(std::string("graph: its ") + role + " is not a value of the graph");
    if (graph.values[v].layout != layout)
      throw Error(std::string("graph: its ") + role + " " + graph.values[v].name + " is not in the " +
                  layout_name(layout) + " layout");
    written[v] = true;
  };
  if (graph.prefix_tokens < 0 || graph.memory_tokens < 0) throw Error("graph: negative prefix or memory tokens");
  check_input(graph.frames_input, Layout::frames, "frames input");
  check_input(graph.memory_input, Layout::memory, "memory input");
  if (graph.memory_input != kNoValue && graph.memory_tokens < 1) throw Error("graph: a memory input of no tokens");
  for (const Value& v : graph.values)
    if (v.width < 1) throw Error("graph: value " + v.name + " has width " + std::to_string(v.width));
  for (size_t i = 0; i < graph.ops.size(); ++i) {
    const OpCheck check(graph, weights, written, i);
    check_op(graph, check);
    written[graph.ops[i].y] = true;
  }
  if (graph.outputs.empty()) throw Error("graph: no outputs");
  for (ValueId v : graph.outputs) {
    if (v < 0 || v >= n) throw Error("graph: an output is not a value of the graph");
    if (!written[v]) throw Error("graph: output " + graph.values[v].name + " is never written");
  }
}

}  // namespace kpe::model
