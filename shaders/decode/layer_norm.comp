#version 450
// y = (x - mean) / sqrt(var + eps) * gamma + beta per row, as
// engine/decode/decode_ops.h `layer_norm`: one invocation per row. Sums are
// float (GPUs need not have float64), taken around the row's first element
// so that a large mean loses no digits before the second pass centres the
// row on the mean itself. lavapipe ends a loop silently after 65535
// iterations of an invocation: the host bounds the width.
#extension GL_GOOGLE_include_directive : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer Gamma { float gamma[]; };
layout(std430, binding = 2) readonly buffer Beta { float beta[]; };
layout(std430, binding = 3) writeonly buffer Y { float y[]; };

layout(push_constant) uniform Params {
  uint rows;
  uint width;
  float eps;
} p;

void main() {
  const uint m = flat_index();
  if (m >= p.rows) return;
  const uint base = m * p.width;
  const float shift = x[base];
  float shifted = 0;
  for (uint c = 0; c < p.width; ++c) shifted += x[base + c] - shift;
  const float mean = shift + shifted / float(p.width);
  float squares = 0;
  for (uint c = 0; c < p.width; ++c) {
    const float d = x[base + c] - mean;
    squares = fma(d, d, squares);
  }
  const float inv = inversesqrt(squares / float(p.width) + p.eps);
  for (uint c = 0; c < p.width; ++c) y[base + c] = (x[base + c] - mean) * inv * gamma[c] + beta[c];
}
