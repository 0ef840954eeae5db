#include "engine/decode/positional_encoding.h"

#include <cmath>

namespace kpe::decode {

std::vector<float> sinusoidal_encoding(int64_t frames, int d_model) {
  std::vector<float> pe(static_cast<size_t>(frames) * d_model);
  const float scale = static_cast<float>(-std::log(10000.0) / d_model);
  for (int i = 0; 2 * i < d_model; ++i) {
    const float w = static_cast<float>(std::exp(static_cast<double>(static_cast<float>(2 * i) * scale)));
    for (int64_t t = 0; t < frames; ++t) {
      const double angle = static_cast<float>(static_cast<float>(t) * w);
      float* row = pe.data() + t * d_model;
      row[2 * i] = static_cast<float>(std::sin(angle));
      if (2 * i + 1 < d_model) row[2 * i + 1] = static_cast<float>(std::cos(angle));
    }
  }
  return pe;
}

}  // namespace kpe::decode
