#version 450
// y = act(x w^T + bias) (+ residual), as engine/decode/decode_ops.h `linear`.
// Register tiling without shared memory (what lavapipe, a CPU driver, runs
// best): each invocation computes a TILE_M x TILE_N tile of y, reading its x
// rows and w rows along k. LINEAR_VEC4 reads k four at a time and needs k a
// multiple of 4 (and 16-byte aligned views); the scalar form takes any k.
// Tiles at the bottom or right edge load clamped rows (in bounds, never
// stored), so the inner loop has no bounds checks. The tile loops are
// unrolled: lavapipe ends a loop silently after 65535 iterations of an
// invocation, so only the loop over k counts (the host bounds k).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require
#include "flat_index.glsl"
#include "gelu.glsl"

layout(local_size_x_id = 0, local_size_x = 64) in;

#define TILE_M 4
#define TILE_N 4
#ifdef LINEAR_VEC4
#define KVEC vec4
#define KWIDTH 4
#define HSUM(v) ((v).x + (v).y + (v).z + (v).w)
#else
#define KVEC float
#define KWIDTH 1
#define HSUM(v) (v)
#endif

layout(std430, binding = 0) readonly buffer X { KVEC x[]; };
layout(std430, binding = 1) readonly buffer W { KVEC w[]; };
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

void main() {
  const uint tiles_n = (p.out_dim + TILE_N - 1) / TILE_N;
  const uint tile = flat_index();
  const uint tm = tile / tiles_n, m0 = tm * TILE_M, n0 = (tile - tm * tiles_n) * TILE_N;
  if (m0 >= p.rows) return;
  const uint kv = p.in_dim / KWIDTH;
  uint xrow[TILE_M], wrow[TILE_N];
  [[unroll]] for (uint i = 0; i < TILE_M; ++i) xrow[i] = min(m0 + i, p.rows - 1) * kv;
  [[unroll]] for (uint j = 0; j < TILE_N; ++j) wrow[j] = min(n0 + j, p.out_dim - 1) * kv;
  KVEC acc[TILE_M][TILE_N];
  [[unroll]] for (uint i = 0; i < TILE_M; ++i)
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) acc[i][j] = KVEC(0);
  for (uint k = 0; k < kv; ++k) {
    KVEC a[TILE_M], b[TILE_N];
    [[unroll]] for (uint i = 0; i < TILE_M; ++i) a[i] = x[xrow[i] + k];
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) b[j] = w[wrow[j] + k];
    [[unroll]] for (uint i = 0; i < TILE_M; ++i)
      [[unroll]] for (uint j = 0; j < TILE_N; ++j) acc[i][j] = fma(a[i], b[j], acc[i][j]);
  }
  const uint act = p.flags & 3u;
  [[unroll]] for (uint i = 0; i < TILE_M; ++i) {
    const uint m = m0 + i;
    if (m >= p.rows) break;
    [[unroll]] for (uint j = 0; j < TILE_N; ++j) {
      const uint n = n0 + j;
      if (n >= p.out_dim) break;
      float v = HSUM(acc[i][j]);
      if ((p.flags & 4u) != 0) v += bias[n];
      if (act == 1u) v = max(v, 0.0);
      else if (act == 2u) v = gelu_erf(v);
      const uint at = m * p.out_dim + n;
      if ((p.flags & 8u) != 0) v += residual[at];
      y[at] = v;
    }
  }
}
