#version 450
// Self-attention within each packed sequence, as engine/decode/decode_ops.h
// `self_attention`: one workgroup per (sequence, head, chunk of CHUNK output
// dimensions), which walks the sequence's queries QUERIES workgroup-widths
// at a time, QUERIES queries per invocation, with an online softmax over
// the keys (running maximum, rescaled sum and accumulator), so nothing is
// held per key.
//
// Why a workgroup owns one sequence and head: the key and value rows are
// then the same in every invocation (they depend only on the workgroup and
// the loop counter), each invocation reads its query rows once and keeps
// them in registers, and each key and value element serves all its queries.
//
// The `quads` variant (ATTENTION_QUADS; head width and model width
// multiples of 4) reads qkv as an rgba32f storage texel buffer, four
// elements a load: lavapipe loads a storage buffer at an address that is
// not "always uniform" (any address in the loop over keys) one lane at a
// time, with a branch and a bounds check per element, but gathers texels
// without branches. The `plain` variant reads qkv as a storage buffer. On
// lavapipe (2 cores, 256 sequences of 120 frames, d 256, 4 heads, under
// load): one invocation per query finding its own sequence 0.12-0.14 of the
// linear kernel's GFLOP/s, a workgroup per sequence with elements handed
// round a subgroup by subgroupBroadcast 0.18-0.19, with two queries per
// invocation 3.1-5.0 GFLOP/s, and quads 13.0-16.3 GFLOP/s in the same runs.
//
// HEAD_DIM is a specialization constant and the loops over it are unrolled:
// lavapipe ends a loop silently after 65535 iterations of an invocation, so
// the only long loop left is the one over the keys (the host refuses
// sequences longer than that).
#extension GL_EXT_control_flow_attributes : require
layout(local_size_x_id = 0, local_size_x = 64) in;
layout(constant_id = 1) const uint HEAD_DIM = 64;

#define CHUNK 64
const uint CHUNKS = (HEAD_DIM + CHUNK - 1) / CHUNK;
const uint CHUNK_DIM = HEAD_DIM < CHUNK ? HEAD_DIM : CHUNK;
// Queries per invocation; two workgroup-widths cover a 120-frame sequence.
#define QUERIES 2

#ifdef ATTENTION_QUADS
layout(rgba32f, binding = 0) uniform readonly imageBuffer qkv_quads;
#else
layout(std430, binding = 0) readonly buffer Qkv { float qkv[]; };
#endif
layout(std430, binding = 1) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 2) writeonly buffer Out { float outp[]; };

layout(push_constant) uniform Params {
  uint rows;
  uint width;
  uint heads;
  uint sequences;
  float scale;  // 1 / sqrt(HEAD_DIM)
} p;

// Runs BODY for d = 0 .. COUNT-1 with ELEMENT = qkv[ROW + min(d, LAST)].
// Elements past LAST (the last chunk of a head whose width is not a
// multiple of CHUNK) read a valid address and the callers ignore them.
#ifdef ATTENTION_QUADS
// ROW, COUNT and LAST + 1 are multiples of 4 here (the host's condition).
#define FOR_ROW_ELEMENTS(ROW, COUNT, LAST, d, ELEMENT, BODY)                       \
  [[unroll]] for (uint d4 = 0; d4 < COUNT; d4 += 4) {                              \
    const vec4 quad = imageLoad(qkv_quads, int(((ROW) + min(d4, (LAST) - 3)) / 4)); \
    [[unroll]] for (uint part = 0; part < 4; ++part) {                             \
      const uint d = d4 + part;                                                    \
      const float ELEMENT = quad[part];                                            \
      BODY;                                                                        \
    }                                                                              \
  }
#else
#define FOR_ROW_ELEMENTS(ROW, COUNT, LAST, d, ELEMENT, BODY) \
  [[unroll]] for (uint d = 0; d < COUNT; ++d) {              \
    const float ELEMENT = qkv[(ROW) + min(d, (LAST))];       \
    BODY;                                                    \
  }
#endif

void main() {
  // Workgroups spread over x and y as host/decode/ops/op_support.cpp
  // dispatches them; all of this is uniform over the workgroup.
  const uint group = gl_WorkGroupID.x + gl_WorkGroupID.y * gl_NumWorkGroups.x;
  if (group >= p.sequences * p.heads * CHUNKS) return;
  const uint s = group / (p.heads * CHUNKS), hc = group % (p.heads * CHUNKS);
  const uint h = hc / CHUNKS, d0 = (hc % CHUNKS) * CHUNK;
  const uint first = offsets[s], end = offsets[s + 1];
  const uint stride = 3 * p.width, qcol = h * HEAD_DIM;
  const uint kcol = p.width + h * HEAD_DIM, vcol = 2 * p.width + h * HEAD_DIM + d0;
  const uint vlast = min(CHUNK_DIM, HEAD_DIM - d0) - 1;  // of this chunk's values

  for (uint q0 = first; q0 < end; q0 += QUERIES * gl_WorkGroupSize.x) {
    // Invocation i takes queries q0 + i + r * (workgroup size). Those past
    // the sequence's end repeat its last query and are not written, so that
    // every invocation runs the same loop.
    uint m[QUERIES];
    // The queries are scaled before the products, as PyTorch and the CPU form do.
    float q[QUERIES][HEAD_DIM];
    [[unroll]] for (uint r = 0; r < QUERIES; ++r) {
      m[r] = min(q0 + gl_LocalInvocationID.x + r * gl_WorkGroupSize.x, end - 1);
      FOR_ROW_ELEMENTS(m[r] * stride + qcol, HEAD_DIM, HEAD_DIM - 1, d, e, q[r][d] = e * p.scale)
    }

    // The first key starts the running maxima: no infinity is ever needed.
    float top[QUERIES], sum[QUERIES], l[QUERIES], acc[QUERIES][CHUNK_DIM];
    [[unroll]] for (uint r = 0; r < QUERIES; ++r) top[r] = 0, sum[r] = 1;
    FOR_ROW_ELEMENTS(first * stride + kcol, HEAD_DIM, HEAD_DIM - 1, d, k,
                     [[unroll]] for (uint r = 0; r < QUERIES; ++r) top[r] = fma(q[r][d], k, top[r]))
    FOR_ROW_ELEMENTS(first * stride + vcol, CHUNK_DIM, vlast, d, v,
                     [[unroll]] for (uint r = 0; r < QUERIES; ++r) acc[r][d] = d0 + d < HEAD_DIM ? v : 0.0)
    for (uint j = first + 1; j < end; ++j) {
      [[unroll]] for (uint r = 0; r < QUERIES; ++r) l[r] = 0;
      FOR_ROW_ELEMENTS(j * stride + kcol, HEAD_DIM, HEAD_DIM - 1, d, k,
                       [[unroll]] for (uint r = 0; r < QUERIES; ++r) l[r] = fma(q[r][d], k, l[r]))
      float rescale[QUERIES], weight[QUERIES];
      [[unroll]] for (uint r = 0; r < QUERIES; ++r) {
        const float next = max(top[r], l[r]);
        rescale[r] = exp(top[r] - next), weight[r] = exp(l[r] - next);
        sum[r] = fma(sum[r], rescale[r], weight[r]);
        top[r] = next;
      }
      FOR_ROW_ELEMENTS(j * stride + vcol, CHUNK_DIM, vlast, d, v,
                       [[unroll]] for (uint r = 0; r < QUERIES; ++r)
                           acc[r][d] = fma(acc[r][d], rescale[r], weight[r] * v))
    }
    [[unroll]] for (uint r = 0; r < QUERIES; ++r)
      if (q0 + gl_LocalInvocationID.x + r * gl_WorkGroupSize.x < end) {
        const float inv = 1.0 / sum[r];
        const uint out_at = m[r] * p.width + h * HEAD_DIM + d0;
        [[unroll]] for (uint d = 0; d < CHUNK_DIM; ++d)
          if (d0 + d < HEAD_DIM) outp[out_at + d] = acc[r][d] * inv;
      }
  }
}
