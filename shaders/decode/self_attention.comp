#version 450
// Self-attention within each packed sequence, as engine/decode/decode_ops.h
// `self_attention`: one invocation per (query frame, head, chunk of CHUNK
// output dimensions), an online softmax over the sequence's keys (running
// maximum, rescaled sum and accumulator), so nothing is held per key.
// Adjacent invocations take adjacent query frames of one head, which read
// the same keys at the same time.
//
// HEAD_DIM is a specialization constant and the loops over it are unrolled:
// lavapipe ends a loop silently after 65535 iterations of an invocation, so
// the only loop left per key is the one over the keys (the host refuses
// sequences longer than that).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;
layout(constant_id = 1) const uint HEAD_DIM = 64;

#define CHUNK 64
const uint CHUNKS = (HEAD_DIM + CHUNK - 1) / CHUNK;

layout(std430, binding = 0) readonly buffer Qkv { float qkv[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) writeonly buffer Out { float outp[]; };

layout(push_constant) uniform Params {
  uint rows;
  uint width;
  uint heads;
  uint sequences;
  float scale;  // 1 / sqrt(HEAD_DIM)
} p;

#include "packed_offsets.glsl"

float logit(uint qrow, uint krow) {
  float s = 0;
  [[unroll]] for (uint d = 0; d < HEAD_DIM; ++d) s = fma(qkv[qrow + d], qkv[krow + d], s);
  return s * p.scale;
}

void main() {
  const uint item = flat_index();
  if (item >= p.rows * p.heads * CHUNKS) return;
  const uint m = item % p.rows, hc = item / p.rows, h = hc / CHUNKS, d0 = (hc % CHUNKS) * CHUNK;
  const uint s = sequence_of(m, p.sequences), first = offsets[s], end = offsets[s + 1];
  const uint stride = 3 * p.width, qrow = m * stride + h * HEAD_DIM;
  const uint kcol = p.width + h * HEAD_DIM, vcol = 2 * p.width + h * HEAD_DIM + d0;

  // The first key starts the running maximum: no infinity is ever needed.
  float top = logit(qrow, first * stride + kcol), sum = 1;
  float acc[CHUNK];
  [[unroll]] for (uint d = 0; d < CHUNK; ++d) acc[d] = d0 + d < HEAD_DIM ? qkv[first * stride + vcol + d] : 0.0;
  for (uint j = first + 1; j < end; ++j) {
    const float l = logit(qrow, j * stride + kcol);
    const float next = max(top, l), rescale = exp(top - next), weight = exp(l - next);
    sum = fma(sum, rescale, weight);
    [[unroll]] for (uint d = 0; d < CHUNK; ++d)
      if (d0 + d < HEAD_DIM) acc[d] = fma(acc[d], rescale, weight * qkv[j * stride + vcol + d]);
    top = next;
  }
  const float inv = 1.0 / sum;
  const uint out_at = m * p.width + h * HEAD_DIM + d0;
  [[unroll]] for (uint d = 0; d < CHUNK; ++d)
    if (d0 + d < HEAD_DIM) outp[out_at + d] = acc[d] * inv;
}
