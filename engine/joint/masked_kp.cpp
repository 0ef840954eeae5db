#include "engine/joint/masked_kp.h"

#include <algorithm>

#include "engine/joint/joint_space_model.h"

namespace kpe::joint {

std::vector<uint8_t> mask_kp(std::span<float> kp, std::span<const uint8_t> known) {
  std::vector<uint8_t> kept(kp.size(), 0);
  for (size_t i = 0; i < known.size(); ++i) {
    std::fill_n(kept.begin() + i * kKpDim, kKpDim, known[i]);
    if (!known[i]) std::fill_n(kp.begin() + i * kKpDim, kKpDim, 0.0f);
  }
  return kept;
}

void apply_kp_edit(std::span<float> kp, std::span<uint8_t> kept, int64_t first, int64_t end, int column, int value) {
  for (int64_t i = first; i < end; ++i) {
    kp[i * kKpDim + column] = static_cast<float>(value);
    kept[i * kKpDim + column] = 1;
  }
}

}  // namespace kpe::joint
