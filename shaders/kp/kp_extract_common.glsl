// Hand-written part of the extraction kernel: bindings, frame loading, the
// egocentric axes and the per-type indicator formulas. The per-profile
// kernels kp_extract_<profile>.comp are generated from the engine catalog by
// shaders/kp/kp_shader_gen.cpp and include this file; each is compiled once
// per class store (with and without KP_STORE_INT64, see CMakeLists.txt).
// They unroll the 392 columns with constant joint indices (a compile-time
// table ran ~9x faster on lavapipe than one read from a buffer).
//
// One invocation computes one output frame. Its frame info word (layout in
// kp_extract_layout.h, written by host/extract/dispatch_plan.cpp) says where
// its joints sit in the joints buffer and whether it starts or ends its
// sequence; frames of a sequence cut between dispatches find their
// neighbours in halo frames.

#include "kp_extract_layout.h"

layout(local_size_x_id = 0, local_size_x = KP_LOCAL_SIZE) in;
layout(constant_id = 1) const bool WRITE_INDICATORS = false;

const uint kJoints = 17u;
const uint kColumns = 392u;
const uint kWordsPerRow = kColumns / 4u;
const uint kStartsSequence = KP_FRAME_STARTS_SEQUENCE;
const uint kEndsSequence = KP_FRAME_ENDS_SEQUENCE;
const uint kFrameIndexMask = KP_FRAME_INDEX_MASK;

layout(std430, binding = 0) readonly buffer Joints { float joints[]; };
layout(std430, binding = 1) readonly buffer FrameInfo { uint frame_info[]; };
// Per 4 columns, 0xFF in each byte of an available column.
layout(std430, binding = 2) readonly buffer Available { uint available[]; };
#ifdef KP_STORE_INT64
// Two class words per store: lavapipe moves buffer data one lane and one
// component at a time, so half the stores is ~20% more frames/s there.
layout(std430, binding = 3) writeonly buffer Kp { uint64_t kp[]; };
#else
layout(std430, binding = 3) writeonly buffer Kp { uint kp[]; };
#endif
layout(std430, binding = 4) writeonly buffer Indicators { float indicators[]; };

layout(push_constant) uniform Params {
  uint frame_count;
  float threshold;
} params;

vec3 joint_at(uint frame, uint j) {
  const uint b = (frame * kJoints + j) * 3u;
  return vec3(joints[b], joints[b + 1u], joints[b + 2u]);
}

// A zero vector stays zero, as on the CPU path (degenerate hips give class 0).
vec3 normalized_or_zero(vec3 v) {
  const float n = length(v);
  return n > 0.0 ? v / n : vec3(0.0);
}

// Pairwise distance change |b| - |a| as (b - a).(b + a) / (|b| + |a|): no
// cancellation between two nearly equal lengths in float32.
float distance_change(vec3 a, vec3 b) {
  const float sum = length(a) + length(b);
  return sum > 0.0 ? dot(b - a, b + a) / sum : 0.0;
}

// Limb angle change between frames as one atan2 of the rotation between them:
// with (sin, cos) of each angle from atan2's stable form, the difference is
// atan2(s1 c0 - c1 s0, c1 c0 + s1 s0), accurate where the difference is small.
vec2 angle_sin_cos(vec3 v1, vec3 v2) {
  const vec2 sc = vec2(length(cross(v1, v2)), dot(v1, v2));
  const float n = length(sc);
  return n > 0.0 ? sc / n : vec2(0.0, 1.0);
}

float angle_change(vec3 a1, vec3 a2, vec3 b1, vec3 b2) {
  const vec2 a = angle_sin_cos(a1, a2), b = angle_sin_cos(b1, b2);
  return atan(b.x * a.y - b.y * a.x, b.y * a.y + b.x * a.x);
}

// The official profile's pair projection and limb angle in the released
// code's float32 arithmetic, operation for operation as
// engine/kp/release_float32.h spells it for the CPU path. Drivers need not
// fuse fma() (lavapipe does not) nor divide with one rounding, and near a
// straight limb arccos turns the cosine's last bit into ~3e-4 of angle, so
// the fused multiply-add and the quotient are built from exact products
// (Dekker's split; `precise` keeps the compiler from contracting them).

// a * b = hi + lo exactly.
vec2 exact_product(float a, float b) {
  precise float ca = 4097.0 * a, cb = 4097.0 * b;
  precise float ah = ca - (ca - a), bh = cb - (cb - b);
  precise float al = a - ah, bl = b - bh;
  precise float hi = a * b;
  precise float lo = ((ah * bh - hi) + ah * bl + al * bh) + al * bl;
  return vec2(hi, lo);
}

// a * b + c rounded (nearly always) once, as a fused multiply-add.
float fused_multiply_add(float a, float b, float c) {
  const vec2 p = exact_product(a, b);
  precise float s = p.x + c;
  precise float bb = s - p.x;
  precise float e = (p.x - (s - bb)) + (c - bb);
  precise float r = s + (e + p.y);
  return r;
}

// a / b rounded (nearly always) once: the driver's quotient corrected by
// its exact residual.
float release_quotient(float a, float b) {
  precise float q = a / b;
  const vec2 p = exact_product(q, b);
  precise float residual = (a - p.x) - p.y;
  precise float r = q + residual / b;
  return r;
}

float release_norm(vec3 v) {
  return sqrt(fused_multiply_add(v.z, v.z, fused_multiply_add(v.y, v.y, v.x * v.x)));
}

// <d, normalize(1, 1, 1)>, the unit diagonal as float32 rounds it.
float release_diagonal_projection(vec3 d) {
  const float n = 0.577350259;
  precise float p = d.x * n + d.y * n + d.z * n;
  return p;
}

// arccos(<v, a / |a|> / (|v| + 1e-8)); a zero `a` gives a cosine of 0. The
// arccos is atan(sqrt((1 - c)(1 + c)), c): the factor that vanishes at a
// straight or folded limb is exact there, so the angle keeps a few ulp where
// acos's allowed error would not.
float release_limb_angle(vec3 v, vec3 a) {
  const float an = release_norm(a);
  precise float den = release_norm(v) + 1e-8;
  precise float c = 0.0;
  if (an > 0.0)
    c = release_quotient(v.x * release_quotient(a.x, an), den) + release_quotient(v.y * release_quotient(a.y, an), den) +
        release_quotient(v.z * release_quotient(a.z, an), den);
  c = clamp(c, -1.0, 1.0);
  return atan(sqrt((1.0 - c) * (1.0 + c)), c);
}

int classify(float v) { return int(v >= params.threshold) - int(v <= -params.threshold); }

uint pack_classes(float v0, float v1, float v2, float v3) {
  return (uint(classify(v0)) & 0xFFu) | ((uint(classify(v1)) & 0xFFu) << 8) |
         ((uint(classify(v2)) & 0xFFu) << 16) | ((uint(classify(v3)) & 0xFFu) << 24);
}

// Classes of columns 4*word .. 4*word+3, masked by availability; stores the
// indicators too when asked.
uint row_word(uint f, uint word, float v0, float v1, float v2, float v3) {
  const uint mask = available[word];
  if (WRITE_INDICATORS) {
    const uint c = f * kColumns + word * 4u;
    indicators[c] = (mask & 0xFFu) != 0u ? v0 : 0.0;
    indicators[c + 1u] = (mask & 0xFF00u) != 0u ? v1 : 0.0;
    indicators[c + 2u] = (mask & 0xFF0000u) != 0u ? v2 : 0.0;
    indicators[c + 3u] = (mask & 0xFF000000u) != 0u ? v3 : 0.0;
  }
  return pack_classes(v0, v1, v2, v3) & mask;
}

// Stores class words 2*pair and 2*pair+1 of frame f.
void store_words(uint f, uint pair, uint w0, uint w1) {
#ifdef KP_STORE_INT64
  kp[f * (kWordsPerRow / 2u) + pair] = packUint2x32(uvec2(w0, w1));
#else
  kp[f * kWordsPerRow + 2u * pair] = w0;
  kp[f * kWordsPerRow + 2u * pair + 1u] = w1;
#endif
}
