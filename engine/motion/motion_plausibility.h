// Whether imported joints can be one person's motion, as kpe stores it
// (metres, z up): the checks that catch a source read with the wrong up
// axis, unit or rate, which would otherwise import without an error and give
// phrases of a body lying flat or 157 m tall. The rules, with what they were
// chosen from (the 179 real clips of ../shared/motion-samples: Bandai-Namco
// and CMU BVH, HumanML3D joints):
//   upright   more than half the frames have the pelvis->head vector pointing
//             most along +z (its z component above |x| and |y|). Real clips:
//             66% (a bow) to 100%; the same clips read with the other up axis:
//             34% at most. A frame points most along one axis only, so with
//             "more than half" at most one reading of the axes passes.
//   height    the standing height, the median over frames of the bone chain
//             head-neck-pelvis-hip-knee-foot (the mean of both legs; a bone
//             length is the same lying or standing), is 0.5 to 2.5 m. Real
//             clips: 1.34 to 1.61 m; a unit off gives 150 m (cm read as m) or
//             0.015 m (m read as cm).
//   speed     no KP joint moves faster than 20 m/s for more than 0.1 s in all
//             (3 frames at 30 fps; speeds over steps of at least 1/30 s).
//             Real clips: at most 10.3 m/s held (kicks, dashes, a tennis
//             serve), 19.4 m/s for one step (CMU 01_01's calibration T-pose
//             frame).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/motion/conform.h"
#include "engine/motion/skeleton.h"

namespace kpe {

inline constexpr double kMinStandingHeight = 0.5;  // metres
inline constexpr double kMaxStandingHeight = 2.5;
inline constexpr double kMaxJointSpeed = 20.0;     // metres per second
inline constexpr double kMaxFastSeconds = 0.1;     // time above kMaxJointSpeed allowed

// What the checks read of one sequence.
struct BodyMeasures {
  int64_t frames = 0;
  // The share of frames whose pelvis->head vector points most along each
  // stored direction: +x, -x, +y, -y, +z (upright), -z (upside down). A
  // degenerate frame (head on the pelvis) counts for none.
  std::array<double, 6> trunk_along{};
  double standing_height = 0;  // metres
  double fast_seconds = 0;     // time some KP joint moves faster than kMaxJointSpeed
  double top_speed = 0;        // the fastest KP joint speed, metres per second

  double upright_share() const { return trunk_along[4]; }
};

// The standing height of `frames` frames of `num_joints` joints ([T, J, 3],
// metres): the median over frames of the bone chain
// head-neck-pelvis-hip-knee-foot (the mean of both legs), reading KP joint j
// at source index kp_index[j] (every one but the eyes present). 0 for no frames.
double median_chain_height(const float* joints, int64_t frames, int num_joints,
                           const std::array<int, kNumJoints>& kp_index);

// The measures of `frames` frames of `num_joints` joints ([T, J, 3], metres,
// z up, at `fps`) of `skeleton`, read through its KP joints. Holds one
// number per frame at most.
BodyMeasures measure_body(const Skeleton& skeleton, const float* joints, int64_t frames, int num_joints,
                          double fps);

// Why a sequence with these measures is not one person's motion, the first
// failing check in the order height, upright, speed, with the import option
// that would likely fix it given the rate, axes and units the source was
// read as (`read_as`): "standing height 157 m (a body is 0.5 to 2.5 m):
// centimetres? try --units cm". Nothing when every check passes.
std::optional<std::string> implausibility(const BodyMeasures& measures, const SourceFormat& read_as);

}  // namespace kpe
