// The official profile's pairwise distance and limb angle as the released
// PyTorch code computes them: float32, operation for operation as torch's CPU
// kernels do (a 2-norm accumulates the squares with fused multiply-adds, a sum over the three coordinates adds in order, products and
// quotients round one at a time), so that classes near the threshold fall
// as the release's do. The release's limb angle is not the angle between
// two limb vectors v and a but arccos(<v, a / |a|> / (|v| + 1e-8)) with
// a / |a| rounded to float32, and near a straight or folded limb float32
// arccos moves it by up to ~1e-4: on the 174 Bandai-Namco clips the exact
// angle flipped 7 lap cells and float64 projections 10 pdp cells against
// the release. The shaders spell the same operations in
// shaders/kp/kp_extract_common.glsl. extract_cpu.cpp is built with
// -ffp-contract=off: a contracted a * b + c would round differently.
#pragma once

#include <algorithm>
#include <cmath>

namespace kpe::release {

// fma(a, a, c) for floats without an FMA instruction (std::fma is a slow
// library call on baseline x86-64): a * a is exact in double, and rounding
// the double sum to float differs from one rounding only when the double
// lands on a float midpoint (about 1 in 2^29).
inline float square_add(float a, float c) {
  return static_cast<float>(static_cast<double>(a) * a + c);
}

// torch.norm(x, p=2) of one 3-vector.
inline float norm(float x, float y, float z) { return std::sqrt(square_add(z, square_add(y, x * x))); }

// normalize(1, 1, 1) in float32: 1 / sqrt(3), rounded twice.
inline const float kUnitDiagonal = 1.0f / norm(1.0f, 1.0f, 1.0f);

// <d, normalize(1, 1, 1)>, the release's pair projection: the unit diagonal
// is (1, 1, 1) / norm(1, 1, 1) in float32.
inline float diagonal_projection(float dx, float dy, float dz) {
  const float n = kUnitDiagonal;
  return (dx * n + dy * n) + dz * n;
}

// arccos(<v, a / |a|> / (|v| + 1e-8)). A zero `a` (the release's NaN) gives
// a cosine of 0; a cosine past +-1 (rounding, where the release's arccos
// gives NaN) is clamped. arccos in float64, rounded once: the release's
// (SLEEF's float32, within 1 ulp) can differ from it in the last bit.
inline float limb_angle(const float v[3], const float a[3]) {
  const float an = norm(a[0], a[1], a[2]);
  const float den = norm(v[0], v[1], v[2]) + 1e-8f;
  float cosine = 0.0f;
  if (an > 0.0f)
    for (int c = 0; c < 3; ++c) cosine = cosine + v[c] * (a[c] / an) / den;
  return static_cast<float>(std::acos(static_cast<double>(std::clamp(cosine, -1.0f, 1.0f))));
}

}  // namespace kpe::release
