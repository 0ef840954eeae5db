#version 450
#extension GL_GOOGLE_include_directive : require
// result[i] = dot(quads[i], (1, 2, 3, 4)) + singles[n-1-i], read through
// storage texel buffers of two formats (rgba32f and r32f).
#include "runtime_common.glsl"

layout(local_size_x_id = 0) in;

layout(rgba32f, set = 0, binding = 0) uniform readonly imageBuffer quads;
layout(r32f, set = 0, binding = 1) uniform readonly imageBuffer singles;
layout(set = 0, binding = 2) writeonly buffer Result { float result[]; };

layout(push_constant) uniform Params {
  uint n;
} params;

void main() {
  uint i = global_index();
  if (i < params.n) {
    result[i] = dot(imageLoad(quads, int(i)), vec4(1, 2, 3, 4)) + imageLoad(singles, int(params.n - 1 - i)).x;
  }
}
