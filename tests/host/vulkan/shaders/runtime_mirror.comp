#version 450
#extension GL_GOOGLE_include_directive : require
// result[i] = scale * (v[i] + v[n-1-i]): each invocation reads an element
// another workgroup wrote in the previous dispatch, so it needs the barrier.
#include "runtime_common.glsl"

layout(local_size_x_id = 0) in;
layout(constant_id = 1) const float kScale = 1.0;

layout(set = 0, binding = 0) readonly buffer V { float v[]; };
layout(set = 0, binding = 1) writeonly buffer Result { float result[]; };

layout(push_constant) uniform Params {
  uint n;
} params;

void main() {
  uint i = global_index();
  if (i < params.n) result[i] = kScale * (v[i] + v[params.n - 1 - i]);
}
