#version 450
// y = (x - mean) / sqrt(var + eps) * gamma + beta per row, as
// engine/decode/decode_ops.h `layer_norm`: one invocation per row. Sums are
// float (GPUs need not have float64), taken around the row's first element
// so that a large mean loses no digits before the second pass centres the
// row on the mean itself. lavapipe ends a loop silently after 65535
// iterations of an invocation: the host bounds the width.
//
// LAYER_NORM_QUADS (width a multiple of 4) reads x, gamma and beta as
// rgba32f storage texel buffers, four elements a load, for the reason
// linear.comp gives; y stays a storage buffer (it may be x's own memory:
// each element is read before it is written, by the same invocation).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flat_index.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

// LOAD(values, i): the STEP elements from element i (a multiple of STEP).
#ifdef LAYER_NORM_QUADS
layout(rgba32f, binding = 0) uniform readonly imageBuffer x;
layout(rgba32f, binding = 1) uniform readonly imageBuffer gamma;
layout(rgba32f, binding = 2) uniform readonly imageBuffer beta;
#define STEP 4
#define ELEMENTS vec4
#define LOAD(values, i) imageLoad(values, int((i) / 4))
#define PART(v, e) v[e]
#else
layout(std430, binding = 0) readonly buffer X { float x[]; };
layout(std430, binding = 1) readonly buffer Gamma { float gamma[]; };
layout(std430, binding = 2) readonly buffer Beta { float beta[]; };
#define STEP 1
#define ELEMENTS float
#define LOAD(values, i) values[i]
#define PART(v, e) v
#endif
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
  const float shift = PART(LOAD(x, base), 0);
  float shifted = 0;
  for (uint c = 0; c < p.width; c += STEP) shifted += dot(LOAD(x, base + c) - shift, ELEMENTS(1));
  const float mean = shift + shifted / float(p.width);
  float squares = 0;
  for (uint c = 0; c < p.width; c += STEP) {
    const ELEMENTS d = LOAD(x, base + c) - mean;
    squares += dot(d, d);
  }
  const float inv = inversesqrt(squares / float(p.width) + p.eps);
  for (uint c = 0; c < p.width; c += STEP) {
    const ELEMENTS v = (LOAD(x, base + c) - mean) * inv * LOAD(gamma, c) + LOAD(beta, c);
    [[unroll]] for (uint e = 0; e < STEP; ++e) y[base + c + e] = PART(v, e);
  }
}
