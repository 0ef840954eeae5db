// The motion representation of the motion-KP joint space (issue 20): a clip's
// KP-form joints (kp17 order, metres, z up, 30 fps, as conformance gives
// them) -> its frames at the model's 15 fps, canonicalised, as feature rows
// that decode back to the same world joints.
//
// 15 fps frames are the even frames of the 30 fps clip (0, 2, 4, ...), so no
// interpolation enters the data. Canonicalisation, per clip, from its first
// frame: translate so the pelvis is at the origin in x and y (height kept),
// then rotate about z so that the facing (the horizontal left-right axis of
// the hips, left_hip - right_hip, turned a quarter turn clockwise seen from
// above: left (-x) -> forward (+y); the shoulders' when the hips coincide in
// the horizontal plane) points along +y.
//
// Row layout, kFeatureDim = 51 floats per 15 fps frame, in the canonical
// frame: [0, 3) the pelvis position; [3 + 3 (j - 1), 3 + 3 j) joint j - pelvis
// for the kp17 joints j = 1 .. 16 in order. Joints the source skeleton lacks
// (conformed to 0, e.g. the eyes of kp15) have rows of 0 and decode to 0.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/motion/joints.h"

namespace kpe::joint {

inline constexpr double kModelFps = 15.0;
inline constexpr int kFrameStep = 2;  // 30 fps frames per model frame
inline constexpr int kFeatureDim = 3 * kNumJoints;

// The 15 fps frames of a clip of `kp_frames` 30 fps frames: the even ones.
inline int64_t model_frames(int64_t kp_frames) { return (kp_frames + kFrameStep - 1) / kFrameStep; }

// What canonicalisation did to a clip: canonical = Rz(rotation) (world - translation),
// so world = Rz(-rotation) canonical + translation. translation[2] is 0 (height kept).
struct Canonicalisation {
  double rotation = 0.0;  // radians, counter-clockwise about +z seen from above
  std::array<double, 3> translation{};
};

// Which of the 17 KP joints the source skeleton has (Skeleton::kp_index >= 0).
using PresentJoints = std::array<bool, kNumJoints>;

// The canonicalisation of a clip whose first frame (30 fps) is `frame`
// ([17, 3]). Throws InputError "CONTEXT: frame 0: ..." when neither the hips
// nor the shoulders give a horizontal axis.
Canonicalisation canonicalisation_of(const float* frame, const PresentJoints& present, const std::string& context);

// One clip: `joints` [kp_frames, 17, 3] at 30 fps -> `features`
// [model_frames(kp_frames), kFeatureDim]; returns its canonicalisation.
Canonicalisation encode_clip(const float* joints, int64_t kp_frames, const PresentJoints& present, float* features,
                             const std::string& context);

// The inverse: `features` [frames, kFeatureDim] -> world joints [frames, 17, 3].
void decode_clip(const float* features, int64_t frames, const Canonicalisation& c, const PresentJoints& present,
                 float* joints);

// A ragged batch of clips, as a corpus holds them.
struct Representation {
  std::vector<float> features;                // [offsets.back(), kFeatureDim]
  std::vector<int64_t> offsets;               // [N + 1] at 15 fps
  std::vector<Canonicalisation> canonicalisations;  // [N]
};

// `joints` [kp_offsets.back(), 17, 3] at 30 fps, sequence n being frames
// kp_offsets[n] .. kp_offsets[n + 1] - 1. InputErrors "CONTEXT: ..." name the
// sequence: offsets that do not start at 0, leave a sequence without frames
// or do not end at the joints' frames. The values are the caller's to check
// (engine/motion/corpus_checks.h); absent joints are not read.
Representation motion_representation(std::span<const float> joints, std::span<const int64_t> kp_offsets,
                                     const PresentJoints& present, const std::string& context);

// World joints [offsets.back(), 17, 3] of a batch (offsets at 15 fps);
// InputErrors for offsets as above, a feature count other than
// offsets.back() * kFeatureDim, a count of canonicalisations other than N.
std::vector<float> joints_from_representation(std::span<const float> features, std::span<const int64_t> offsets,
                                              std::span<const Canonicalisation> canonicalisations,
                                              const PresentJoints& present, const std::string& context);

}  // namespace kpe::joint
