#version 450
// Rows moved by an index the host fills per submission, as
// engine/decode/decode_ops.h `gather_rows` and `scatter_rows`: the token
// layouts of a model graph (a prefix before the frames, positional rows, a
// class's row, one row of each sequence) are all such moves, and the index
// is buffer contents, so a recording stays valid while only the lengths of
// the sequences change. One invocation per element.
//
// gather (default): y[r, :] = src[index[r], :], plus x[r, :] when flags bit
// 0 is set (y may be x's own memory: each element is read before it is
// written, by the same invocation).
// scatter (INDEXED_ROWS_SCATTER): y[index[r], :] = src[r, :].
#extension GL_GOOGLE_include_directive : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Src { float src[]; };
layout(std430, binding = 1) readonly buffer Index { uint index[]; };
#ifdef INDEXED_ROWS_SCATTER
layout(std430, binding = 2) writeonly buffer Y { float y[]; };
#else
layout(std430, binding = 2) readonly buffer X { float x[]; };
layout(std430, binding = 3) writeonly buffer Y { float y[]; };
#endif

layout(push_constant) uniform Params {
  uint rows;  // of the index
  uint width;
  uint flags;
} p;

void main() {
  const uint at = flat_index();
  if (at >= p.rows * p.width) return;
  const uint r = at / p.width, c = at - r * p.width;
#ifdef INDEXED_ROWS_SCATTER
  y[index[r] * p.width + c] = src[at];
#else
  const float v = src[index[r] * p.width + c];
  y[at] = (p.flags & 1u) != 0 ? x[at] + v : v;
#endif
}
