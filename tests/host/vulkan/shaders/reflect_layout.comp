#version 450
// Reflection fixture: three storage buffers, a fixed 8x4x2 workgroup and a
// push-constant block whose std430 offsets are known by hand: a at 0, b
// (vec3, 16-aligned) at 16, c[3] at 28, d (uvec2, 8-aligned) at 40: 48 bytes.
layout(local_size_x = 8, local_size_y = 4, local_size_z = 2) in;

layout(set = 0, binding = 0) readonly buffer A { float a[]; };
layout(set = 0, binding = 2) writeonly buffer C { uint c[]; };
layout(set = 0, binding = 1) buffer B { vec4 b[]; };

layout(push_constant) uniform Params {
  uint a;
  vec3 b;
  float c[3];
  uvec2 d;
} params;

void main() {
  const uint i = gl_GlobalInvocationID.x;
  b[i] += vec4(params.b, params.c[2]) * a[i];
  c[i] = params.a + params.d.y;
}
