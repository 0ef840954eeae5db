#version 450
// y = act(x w^T + bias) (+ residual), as engine/decode/decode_ops.h `linear`.
// Register tiling without shared memory (what lavapipe, a CPU driver, runs
// best): each invocation computes a TILE_M x TILE_N tile of y, reading its x
// rows and w rows along k. LINEAR_VEC4 reads k four at a time and needs k a
// multiple of 4 (and 16-byte aligned views); the scalar form takes any k.
// LINEAR_TEXEL (with LINEAR_VEC4) reads x and w as rgba32f storage texel
// buffers: lavapipe loads a storage buffer at an address that is not
// "always uniform" (any address in the k loop) one lane at a time, with a
// branch and a bounds check per element, but gathers texels without
// branches. 1920 x 256 -> 768, quiet machine, same run: 35.4 GFLOP/s as
// texels, 17.4 as storage buffers.

// Tiles at the bottom or right edge load clamped rows (in bounds, never
// stored), so the inner loop has no bounds checks. The tile loops are
// unrolled: lavapipe ends a loop silently after 65535 iterations of an
// invocation, so only the loop over k counts (the host bounds k).
// 16 x 16 measured best on lavapipe (2 cores, LLVM 15), with storage
// buffers: its loads of x rows are per-lane gathers, the costly part, so
// the tile amortizes each over as many columns as it can (with texels,
// 8x32, 16x32 and 32x16 were no faster, under load). 1920 x 256 -> 256: 8x4 11.9, 8x8 16.7,
// 4x16 14.7, 8x16 20.4, 8x32 21.5, 12x16 22.4, 16x16 23.3 GFLOP/s; 16x32
// reached 27.0 (7% more end to end) but its pipelines compile ~16 s longer
// without a shader cache. Earlier, 240 x 256 -> 768 under load: 1x8 2.3,
// 2x8 4.1, 4x4 5.4, 8x4 5.7, 8x2 3.7; 4x4 along columns with
// per-invocation w rows, the first form: 1.9.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "gelu.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

#define TILE_M 16
#define TILE_N 16
#ifdef LINEAR_VEC4
#define KVEC vec4
#define KWIDTH 4
#else
#define KVEC float
#define KWIDTH 1
#endif

#ifdef LINEAR_TEXEL
layout(rgba32f, binding = 0) uniform readonly imageBuffer x_texels;
layout(rgba32f, binding = 1) uniform readonly imageBuffer w_texels;
#define LOAD_X(i) imageLoad(x_texels, int(i))
#define LOAD_W(i) imageLoad(w_texels, int(i))
#else
layout(std430, binding = 0) readonly buffer X { KVEC x[]; };
layout(std430, binding = 1) readonly buffer W { KVEC w[]; };
#define LOAD_X(i) x[i]
#define LOAD_W(i) w[i]
#endif
layout(std430, binding = 2) readonly buffer Bias { float bias[]; };
layout(std430, binding = 3) readonly buffer Residual { float residual[]; };
layout(std430, binding = 4) writeonly buffer Y { float y[]; };

// flags: bits 0-1 the activation (0 none, 1 relu, 2 gelu), bit 2 bias, bit 3 residual.
layout(push_constant) uniform Params {
  uint rows;
  uint in_dim;
  uint out_dim;
  uint flags;
} p;

// Invocations run along rows (x), workgroups along column tiles (y): the w
// rows a workgroup reads are the same for all its invocations (uniform
// loads, which lavapipe issues once per SIMD batch), the x rows differ.
void main() {
  const uint m0 = gl_GlobalInvocationID.x * TILE_M, n0 = gl_WorkGroupID.y * TILE_N;
  if (m0 >= p.rows) return;
  const uint kv = p.in_dim / KWIDTH;
  uint xrow[TILE_M], wrow[TILE_N];
  [[unroll]] for (uint i = 0; i < TILE_M; ++i) xrow[i] = min(m0 + i, p.rows - 1) * kv;
  [[unroll]] for (uint j = 0; j < TILE_N; ++j) wrow[j] = min(n0 + j, p.out_dim - 1) * kv;
  float acc[TILE_M][TILE_N];
  [[unroll]] for (uint i = 0; i < TILE_M; ++i)
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) acc[i][j] = 0.0;
  for (uint k = 0; k < kv; ++k) {
    KVEC a[TILE_M];
    [[unroll]] for (uint i = 0; i < TILE_M; ++i) a[i] = LOAD_X(xrow[i] + k);
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) {
      const KVEC b = LOAD_W(wrow[j] + k);
      [[unroll]] for (uint i = 0; i < TILE_M; ++i) acc[i][j] += dot(a[i], b);
    }
  }
  const uint act = p.flags & 3u;
  [[unroll]] for (uint i = 0; i < TILE_M; ++i) {
    const uint m = m0 + i;
    if (m >= p.rows) break;
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) {
      const uint n = n0 + j;
      if (n >= p.out_dim) break;
      float v = acc[i][j];
      if ((p.flags & 4u) != 0) v += bias[n];
      if (act == 1u) v = max(v, 0.0);
      else if (act == 2u) v = gelu_erf(v);
      const uint at = m * p.out_dim + n;
      if ((p.flags & 8u) != 0) v += residual[at];
      y[at] = v;
    }
  }
}
