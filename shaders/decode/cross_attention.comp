#version 450
// Cross-attention of every packed row to its sequence's memory tokens, as
// engine/decode/decode_ops.h `cross_attention`: one invocation per (row,
// head, chunk of CHUNK output dimensions), with an online softmax over the
// memory_tokens keys (running maximum, rescaled sum and accumulator), so
// nothing is held per key and any number of tokens fits.
//
// The memory is a few tokens (one for today's decoders, two for the joint
// space), so each invocation's work is short and rows are the parallel
// dimension; the key and value rows an invocation reads are those of its
// sequence, found from the offsets. With one token the softmax weight is
// exactly 1 and the output is exactly the value row.
//
// HEAD_DIM is a specialization constant and the loops over it are unrolled:
// lavapipe ends a loop silently after 65535 iterations of an invocation, so
// the only loop left is the one over the memory tokens (the host bounds it).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;
layout(constant_id = 1) const uint HEAD_DIM = 64;

#define CHUNK 64
const uint CHUNKS = (HEAD_DIM + CHUNK - 1) / CHUNK;
const uint CHUNK_DIM = HEAD_DIM < CHUNK ? HEAD_DIM : CHUNK;

layout(std430, binding = 0) readonly buffer Q { float q[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) readonly buffer Kv { float kv[]; };
layout(std430, binding = 3) writeonly buffer Out { float outp[]; };

layout(push_constant) uniform Params {
  uint rows;
  uint width;
  uint heads;
  uint sequences;
  uint memory_tokens;
  float scale;  // 1 / sqrt(HEAD_DIM)
} p;

#include "packed_offsets.glsl"

void main() {
  const uint item = flat_index();
  if (item >= p.rows * p.heads * CHUNKS) return;
  const uint m = item / (p.heads * CHUNKS), hc = item % (p.heads * CHUNKS);
  const uint h = hc / CHUNKS, d0 = (hc % CHUNKS) * CHUNK;
  const uint s = sequence_of(m, p.sequences);
  const uint stride = 2 * p.width, first = s * p.memory_tokens * stride;
  const uint kcol = h * HEAD_DIM, vcol = p.width + h * HEAD_DIM + d0;
  const uint vlast = min(CHUNK_DIM, HEAD_DIM - d0) - 1;  // of this chunk's values

  // The query is scaled before the products, as PyTorch and the CPU form do.
  float query[HEAD_DIM];
  [[unroll]] for (uint d = 0; d < HEAD_DIM; ++d) query[d] = q[m * p.width + h * HEAD_DIM + d] * p.scale;

  // The first key starts the running maximum: no infinity is ever needed.
  float top = 0, sum = 1, acc[CHUNK_DIM];
  [[unroll]] for (uint d = 0; d < HEAD_DIM; ++d) top = fma(query[d], kv[first + kcol + d], top);
  [[unroll]] for (uint d = 0; d < CHUNK_DIM; ++d) acc[d] = kv[first + vcol + min(d, vlast)];
  for (uint j = 1; j < p.memory_tokens; ++j) {
    const uint row = first + j * stride;
    float l = 0;
    [[unroll]] for (uint d = 0; d < HEAD_DIM; ++d) l = fma(query[d], kv[row + kcol + d], l);
    const float next = max(top, l);
    const float rescale = exp(top - next), weight = exp(l - next);
    sum = fma(sum, rescale, weight);
    top = next;
    [[unroll]] for (uint d = 0; d < CHUNK_DIM; ++d)
      acc[d] = fma(acc[d], rescale, weight * kv[row + vcol + min(d, vlast)]);
  }
  const float inv = 1.0 / sum;
  const uint out_at = m * p.width + h * HEAD_DIM + d0;
  [[unroll]] for (uint d = 0; d < CHUNK_DIM; ++d)
    if (d0 + d < HEAD_DIM) outp[out_at + d] = acc[d] * inv;
}
