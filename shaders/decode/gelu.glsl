// GELU in its erf form with erf from Abramowitz and Stegun 7.1.26 (|error| <=
// 1.5e-7; GLSL has no erf): the same formula as engine/decode/ops/gelu.h.
float erf_as7126(float x) {
  const float p = 0.3275911, a1 = 0.254829592, a2 = -0.284496736, a3 = 1.421413741, a4 = -1.453152027,
              a5 = 1.061405429;
  float ax = abs(x);
  float t = 1.0 / (1.0 + p * ax);
  float poly = ((((a5 * t + a4) * t + a3) * t + a2) * t + a1) * t;
  return sign(x) * (1.0 - poly * exp(-ax * ax));
}

float gelu_erf(float x) { return 0.5 * x * (1.0 + erf_as7126(x * 0.70710678118654752)); }
