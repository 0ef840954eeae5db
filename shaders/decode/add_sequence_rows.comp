#version 450
// y[m, :] = x[m, :] + rows[s, :] for each frame m of sequence s, as
// engine/decode/decode_ops.h `add_sequence_rows`: one invocation per element.
#extension GL_GOOGLE_include_directive : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) readonly buffer Rows { float rows[]; };
layout(std430, binding = 3) writeonly buffer Y { float y[]; };

layout(push_constant) uniform Params {
  uint frames;
  uint width;
  uint sequences;
} p;

#include "packed_offsets.glsl"

void main() {
  const uint at = flat_index();
  if (at >= p.frames * p.width) return;
  const uint m = at / p.width, c = at - m * p.width;
  y[at] = x[at] + rows[sequence_of(m, p.sequences) * p.width + c];
}
