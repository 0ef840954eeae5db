#version 450
#extension GL_GOOGLE_include_directive : require
// y = a * x + y over n floats: the runtime tests' kernel.
#include "runtime_common.glsl"

layout(local_size_x_id = 0) in;

layout(set = 0, binding = 0) readonly buffer X { float x[]; };
layout(set = 0, binding = 1) buffer Y { float y[]; };

layout(push_constant) uniform Params {
  float a;
  uint n;
} params;

void main() {
  uint i = global_index();
  if (i < params.n) y[i] = params.a * x[i] + y[i];
}
