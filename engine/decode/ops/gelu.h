// GELU in its erf form, gelu(x) = x/2 (1 + erf(x / sqrt 2)), with erf from
// Abramowitz and Stegun 7.1.26 (|error| <= 1.5e-7): the formula PyTorch's
// vectorised CPU kernel uses, and the one shaders/decode/gelu.glsl evaluates
// (GLSL has no erf). exp is a polynomial here rather than libm's scalar
// expf, so that a loop of gelu_erf vectorises.
#pragma once

namespace kpe::decode {
// Internal linkage: each instruction set's kernels (cpu_kernels_impl.h) keep
// their own copy, which the linker never merges with another's.
namespace {

// e^x for x <= 0 (Cephes' expf: x = n ln 2 + r, |r| <= ln 2 / 2, a degree-6
// polynomial in r, 2^n by the exponent bits), within 2 ulp; below -87 it
// returns e^-87 (~1.6e-38), which callers multiply away.
inline float exp_nonpositive(float x) {
  x = x < -87.0f ? -87.0f : x;
  const float n = __builtin_floorf(x * 1.44269504088896341f + 0.5f);
  const float r = x - n * 0.693359375f + n * 2.12194440e-4f;
  float p = 1.9875691500e-4f;
  p = p * r + 1.3981999507e-3f;
  p = p * r + 8.3334519073e-3f;
  p = p * r + 4.1665795894e-2f;
  p = p * r + 1.6666665459e-1f;
  p = p * r + 5.0000001201e-1f;
  const float e = p * r * r + r + 1.0f;
  return e * __builtin_bit_cast(float, (static_cast<int>(n) + 127) << 23);
}

// Odd: erf(-x) = -erf(x), so the polynomial is evaluated at |x|.
inline float erf_as7126(float x) {
  constexpr float p = 0.3275911f, a1 = 0.254829592f, a2 = -0.284496736f, a3 = 1.421413741f,
                  a4 = -1.453152027f, a5 = 1.061405429f;
  const float ax = __builtin_fabsf(x);
  const float t = 1.0f / (1.0f + p * ax);
  const float poly = ((((a5 * t + a4) * t + a3) * t + a2) * t + a1) * t;
  return __builtin_copysignf(1.0f - poly * exp_nonpositive(-ax * ax), x);
}

inline float gelu_erf(float x) { return 0.5f * x * (1.0f + erf_as7126(x * 0.70710678118654752f)); }

}  // namespace
}  // namespace kpe::decode
