#include "engine/joint/feature_interpolation.h"

#include "engine/joint/gaps.h"
#include "engine/joint/motion_representation.h"

namespace kpe::joint {

std::vector<float> interpolate_features(JointSpace& space, std::span<const float> features,
                                        std::span<const float> kp, std::span<const uint8_t> kept,
                                        std::span<const uint8_t> known, std::span<const int64_t> offsets,
                                        std::vector<float>* estimated_kp) {
  std::vector<float> filled(features.begin(), features.end());
  auto rows = [&](std::span<const float> v, size_t s, int width) {
    return v.subspan(offsets[s] * width, (offsets[s + 1] - offsets[s]) * width);
  };
  auto known_of = [&](size_t s) { return known.subspan(offsets[s], offsets[s + 1] - offsets[s]); };
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    fill_gaps(std::span<float>(filled).subspan(offsets[s] * kFeatureDim, (offsets[s + 1] - offsets[s]) * kFeatureDim),
              known_of(s), kFeatureDim);
  std::vector<float> out = space.interpolate(filled, kp, kept, offsets, estimated_kp);
  for (size_t s = 0; s + 1 < offsets.size(); ++s)
    join_seams(std::span<float>(out).subspan(offsets[s] * kFeatureDim, (offsets[s + 1] - offsets[s]) * kFeatureDim),
               rows(features, s, kFeatureDim), known_of(s), kFeatureDim);
  return out;
}

}  // namespace kpe::joint
