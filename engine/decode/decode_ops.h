// The operations a batched transformer decoder is built from, in their CPU
// form (float32, row-major, Eigen underneath). Each op has a GLSL twin in
// shaders/decode/ run by a class in host/decode/ops/, tested against this
// form over a grid of odd shapes. Frames of all sequences of a batch are
// packed into one token dimension (no padding): sequence s owns rows
// offsets[s] .. offsets[s+1]-1.
//
// Weights follow PyTorch's layout: a linear layer's weight is [out, in].
#pragma once

#include <cstdint>
#include <span>

namespace kpe {

class ThreadPool;

namespace decode {

enum class Activation { none, relu, gelu };  // gelu: the erf form, as torch.nn.functional.gelu

// y[m, n] = act(sum_k x[m, k] * w[n, k] + bias[n]) (+ residual[m, n] when not
// null). `bias` may be null. y must not alias x; it may alias residual.
void linear(const float* x, int64_t rows, int64_t in, const float* w, const float* bias, int64_t out,
            Activation act, const float* residual, float* y, ThreadPool& pool);

// linear over packed sequences (offsets as below), each sequence's rows in
// products of their own, blocked from its first row: a row's value depends on
// its sequence alone, bit for bit, whatever else the batch holds (linear's
// products block the batch's rows by their count, and a product's rounding
// depends on its shape). The encoders promise this; the twin is linear's.
void linear_sequences(const float* x, std::span<const int64_t> offsets, int64_t in, const float* w,
                      const float* bias, int64_t out, Activation act, const float* residual, float* y,
                      ThreadPool& pool);

// y[m, :] = (x[m, :] - mean) / sqrt(var + eps) * gamma + beta, the biased
// variance over the row of `width`, as torch.nn.LayerNorm. y may alias x.
void layer_norm(const float* x, int64_t rows, int64_t width, const float* gamma, const float* beta,
                float eps, float* y, ThreadPool& pool);

// Multi-head self-attention within each sequence, as
// torch.nn.MultiheadAttention after its in-projection and before its
// out-projection: qkv [rows, 3 * width] holds q | k | v of each frame
// (width = heads * head_dim); out[rows, width] is, per head,
// softmax(q k^T / sqrt(head_dim)) v over the frames of the same sequence
// only (frames past a sequence's length do not exist in the packed layout,
// which is PyTorch's key padding mask). The softmax subtracts the row
// maximum first.
void self_attention(const float* qkv, std::span<const int64_t> offsets, int64_t width, int heads, float* out,
                    ThreadPool& pool);

// Multi-head cross-attention of every row to its sequence's memory, as
// torch.nn.MultiheadAttention after its in-projection and before its
// out-projection: q [rows, width] holds the query of each row (packed by
// `offsets`), kv [sequences * memory_tokens, 2 * width] the key | value of
// each memory token (sequence s owns rows s * memory_tokens ..); out[rows,
// width] is, per head, softmax(q k^T / sqrt(head_dim)) v over the
// memory_tokens keys of the row's sequence, the maximum subtracted first.
void cross_attention(const float* q, std::span<const int64_t> offsets, const float* kv, int64_t memory_tokens,
                     int64_t width, int heads, float* out, ThreadPool& pool);

// y[m, :] = x[m, :] + row[s, :] for every frame m of sequence s: adds a
// per-sequence vector (the cross-attention result of a one-token memory) to
// every frame of its sequence. y may alias x.
void add_sequence_rows(const float* x, std::span<const int64_t> offsets, int64_t width, const float* rows,
                       float* y);

// Rows moved by an index (a model graph's token layouts: prefix tokens
// before the frames, positional rows, a class's row, one row of each
// sequence). gather_rows: y[r, :] = src[index[r], :] for every r of the
// index, plus add[r, :] when `add` is not null (y may alias add), for src
// [src_rows, width]. scatter_rows: y[index[r], :] = src[r, :] for y
// [y_rows, width]. An index out of range is a kpe::Error.
void gather_rows(const float* src, int64_t src_rows, std::span<const uint32_t> index, int64_t width,
                 const float* add, float* y);
void scatter_rows(const float* src, std::span<const uint32_t> index, int64_t width, float* y, int64_t y_rows);

}  // namespace decode
}  // namespace kpe
