// GELU in its erf form, gelu(x) = x/2 (1 + erf(x / sqrt 2)), with erf from
// Abramowitz and Stegun 7.1.26 (|error| <= 1.5e-7): the formula PyTorch's
// vectorised CPU kernel uses, inlinable and free of libm's scalar erff, and
// the one shaders/decode/gelu.glsl evaluates (GLSL has no erf).
#pragma once

namespace kpe::decode {
// Internal linkage: each instruction set's kernels (cpu_kernels_impl.h) keep
// their own copy, which the linker never merges with another's.
namespace {

// Odd: erf(-x) = -erf(x), so the polynomial is evaluated at |x|.
inline float erf_as7126(float x) {
  constexpr float p = 0.3275911f, a1 = 0.254829592f, a2 = -0.284496736f, a3 = 1.421413741f,
                  a4 = -1.453152027f, a5 = 1.061405429f;
  const float ax = x < 0 ? -x : x;
  const float t = 1.0f / (1.0f + p * ax);
  const float poly = ((((a5 * t + a4) * t + a3) * t + a2) * t + a1) * t;
  const float e = 1.0f - poly * __builtin_expf(-ax * ax);
  return x < 0 ? -e : e;
}

inline float gelu_erf(float x) { return 0.5f * x * (1.0f + erf_as7126(x * 0.70710678118654752f)); }

}  // namespace
}  // namespace kpe::decode
