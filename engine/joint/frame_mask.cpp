#include "engine/joint/frame_mask.h"

#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "engine/base/error.h"

namespace kpe::joint {

std::vector<uint8_t> random_frame_mask(std::span<const int64_t> offsets, double ratio, uint64_t seed) {
  if (!(ratio >= 0 && ratio < 1))
    throw Error("--mask-ratio " + std::to_string(ratio) + " is outside [0, 1) (a share of each sequence's frames)");
  std::vector<uint8_t> masked(offsets.back(), 0);
  std::mt19937_64 random(seed);
  std::vector<int64_t> order;
  for (size_t s = 0; s + 1 < offsets.size(); ++s) {
    const int64_t frames = offsets[s + 1] - offsets[s];
    const int64_t count = std::min<int64_t>(std::llround(ratio * frames), frames - 1);
    order.resize(frames);
    std::iota(order.begin(), order.end(), 0);
    for (int64_t i = 0; i < count; ++i) {
      // The modulo's bias is below 2^-40 for any real clip length.
      const int64_t j = i + static_cast<int64_t>(random() % static_cast<uint64_t>(frames - i));
      std::swap(order[i], order[j]);
      masked[offsets[s] + order[i]] = 1;
    }
  }
  return masked;
}

}  // namespace kpe::joint
