// One description of a transformer model that every device executes (the
// ggml shape: one graph, one executor per backend). A model is a short list
// of ops over named values, built once per architecture by a builder from
// its weights' config (engine/model/builders/); the CPU executor
// (cpu_executor.h) runs it on the decode_ops.h kernels and the thread pool,
// the Vulkan executor (host/model/vulkan_executor.h) on their device twins,
// recorded once per batch shape. A new architecture is a builder and its
// weight names, with no new executor code.
//
// A batch is a list of sequences, each with its own number of frames. Every
// value is a row-major matrix [rows, width] whose rows follow one of the
// packed layouts of the batch (no padding: sequence s owns a contiguous run
// of rows, in sequence order):
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/decode/decode_ops.h"
#include "engine/decode/decoder_weights.h"

namespace kpe::model {

using decode::Activation;
using decode::Tensor;

enum class Layout {
  frames,     // lengths[s] rows: the model's input rows (an encoder's frames)
  tokens,     // prefix_tokens + lengths[s] rows: the prefix, then the frames
  prefix,     // prefix_tokens rows (distribution tokens)
  sequences,  // 1 row
  memory,     // memory_tokens rows (a decoder's latents: z, or [z_m, z_p])
};

// Index of a value in Graph::values.
using ValueId = int;
constexpr ValueId kNoValue = -1;

struct Value {
  std::string name;  // what it is, for messages and tests: "x", "qkv", "mu"
  Layout layout = Layout::tokens;
  int64_t width = 0;
};

// A weight matrix or vector: a tensor of the weights (or of Graph::constants)
// by name, or a block of its rows and columns when `rows` / `cols` are set
// (W_v is rows [2d, 3d) of a packed in-projection; mld's skip projection is
// columns [0, d) and [d, 2d) of linear_blocks.j.weight). A tensor is read as
// a matrix [shape[0], product of the rest] (a vector as [1, n]); executors
// copy blocks that are not contiguous once, when they load the weights.
struct WeightRef {
  std::string tensor;
  std::optional<std::pair<int64_t, int64_t>> rows;  // [first, first + count)
  std::optional<std::pair<int64_t, int64_t>> cols;
  bool empty() const { return tensor.empty(); }
};

// Positions of a token within its sequence (0 at its first row) index a
// table: sinusoidal (ACTOR, TEMOS, TMR: computed by the executor for as many
// positions as the longest sequence needs) or learned (a weights tensor
// [max_length, 1, width] or [max_length, width], as MLD's pe).
struct PositionTable {
  bool sinusoidal = true;
  WeightRef learned;
};

enum class OpKind {
  // y = act(x W^T + bias) (+ residual): decode::linear. y != x; y may be the residual.
  linear,
  // y = LayerNorm(x) (gamma, beta, eps): decode::layer_norm. y may be x.
  layer_norm,
  // y = per-head softmax(q k^T / sqrt(head_dim)) v within each sequence, x
  // holding q | k | v [rows, 3 * width]: decode::self_attention.
  self_attention,
  // y = per-head softmax(q k^T / sqrt(head_dim)) v of each row of x (q,
  // [tokens, width]) over the memory_tokens rows of its sequence in kv
  // (memory layout, k | v [.., 2 * width]).
  cross_attention,
  // y = x + rows[s] for every row of sequence s (rows: sequences layout, or
  // a memory of one token, whose rows are one per sequence too: today's
  // decoders add out_proj(W_v m + b_v) this way): decode::add_sequence_rows.
  // y may be x.
  add_sequence_rows,
  // y = x + table[label of s] for every row of sequence s, when the batch has
  // labels; y = x (the same value) otherwise. ACTOR's actionBiases.
  add_label_rows,
  // y (prefix layout): row p of sequence s is row (labelled[p] ? label of s
  // : 0) of tables[p], a [rows, width] tensor.
  prefix_rows,
  // y (tokens) = the prefix rows of s (x, prefix layout) then its frames (b,
  // frames layout).
  prepend,
  // y = x + table[position] (tokens or frames layout); without x, y =
  // table[position] (queries that are zeros plus positions). y may be x.
  add_positions,
  // y (sequences) = the row `index` of each sequence of x (tokens layout).
  take_row,
};

struct Op {
  OpKind kind;
  ValueId y = kNoValue;
  ValueId x = kNoValue;         // the input (linear, layer_norm, ...; prepend's prefix)
  ValueId b = kNoValue;         // second input: cross_attention's kv, add_sequence_rows's rows, prepend's frames
  ValueId residual = kNoValue;  // linear
  WeightRef weight, bias;       // linear W [out, in] and bias; layer_norm gamma, beta; add_label_rows' table
  std::vector<WeightRef> tables;  // prefix_rows, one per prefix token
  std::vector<bool> labelled;     // prefix_rows
  Activation activation = Activation::none;
  float eps = 1e-5f;            // layer_norm
  int heads = 0;                // self_attention, cross_attention
  int64_t index = 0;            // take_row
  PositionTable positions;      // add_positions
};

struct Graph {
  std::vector<Value> values;
  std::vector<Op> ops;
  int64_t prefix_tokens = 0;  // rows of the prefix layout per sequence
  int64_t memory_tokens = 0;  // rows of the memory layout per sequence
  ValueId frames_input = kNoValue;  // frames layout, filled by the caller (encoders)
  ValueId memory_input = kNoValue;  // memory layout, filled by the caller (decoders)
  std::vector<ValueId> outputs;     // read back by the caller, in this order
  // Tensors a builder derives from the weights (none so far need to be
  // computed; kept for blocks a builder reshapes).
  std::map<std::string, Tensor> constants;

  ValueId add_value(std::string name, Layout layout, int64_t width);
  Op& add(OpKind kind, ValueId y);
};

// Rows of `layout` for a sequence of `length` frames.
int64_t rows_per_sequence(const Graph& graph, Layout layout, int64_t length);

// "linear", "tokens": for messages.
const char* op_name(OpKind kind);
const char* layout_name(Layout layout);

// Checks a graph against itself and its weights: every value an op reads is
// an input or written before, layouts and widths agree with each op's rule,
// aliasing is only where an op allows it, and every WeightRef names a tensor
// of `weights` or graph.constants with the shape the op needs. Throws
// kpe::Error naming the op: a builder's bug, never the user's input (a
// weights file is checked against its architecture before a graph is built).
void check_graph(const Graph& graph, const std::map<std::string, Tensor>& weights);

}  // namespace kpe::model
