// The paper's interpolation on the representation's rows themselves (15 fps,
// kpe.JointSpace.interpolate and .modify): each sequence's unknown rows
// filled (gaps.h fill_gaps), JointSpace::interpolate, then the decoded rows
// joined to the known ones (gaps.h join_seams): known rows come out exactly
// as given.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/joint/joint_space.h"

namespace kpe::joint {

// features [F, kFeatureDim] (not normalised), kp [F, kKpDim] and kept
// [F, kKpDim] as mask_kp (and apply_kp_edit) leave them, known [F];
// returns the features [F, kFeatureDim]; `estimated_kp` as interpolate's.
std::vector<float> interpolate_features(JointSpace& space, std::span<const float> features,
                                        std::span<const float> kp, std::span<const uint8_t> kept,
                                        std::span<const uint8_t> known, std::span<const int64_t> offsets,
                                        std::vector<float>* estimated_kp = nullptr);

}  // namespace kpe::joint
