#include "engine/decode/decoder.h"

#include <numeric>

namespace kpe::decode {

int64_t DecodeBatch::frames() const { return std::accumulate(lengths.begin(), lengths.end(), int64_t{0}); }

void classify_outputs(std::span<const float> values, double threshold, int8_t* classes) {
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    classes[i] = static_cast<int8_t>((v >= threshold) - (v <= -threshold));
  }
}

}  // namespace kpe::decode
