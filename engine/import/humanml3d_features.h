// HumanML3D's motion features (`new_joint_vecs`, [T, 263] per clip) and the
// joints they encode ([T, 22, 3], SMPL-22 order, metres, y up, 20 fps).
//
// Column layout of a feature row: 0 root yaw velocity (a half angle, radians
// per frame: HumanML3D's root quaternion is (cos a, 0, sin a, 0)), 1..2 root
// x, z velocity in the root frame, 3 root height, 4..66 joints 1..21 relative
// to the root's xz and rotated into the root frame ("ric"), then 126 joint
// rotations, 66 joint velocities and 4 foot contacts, which recovery ignores.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/motion/humanml3d_layout.h"

namespace kpe {

// Undoes HumanML3D's normalisation in place: d = d * std + mean per column.
// `mean` and `std` have `width` entries each; throws kpe::InputError otherwise.
void denormalize_features(std::span<float> features, int width, std::span<const float> mean,
                          std::span<const float> std);

// HumanML3D's recover_from_ric (joints_num 22) on [frames, width] feature
// rows (width >= kHumanml3dRootRicWidth; columns past it are not read):
// joints [frames, 22, 3]. The first frame's root is at x = z = 0, facing +z.
std::vector<float> recover_from_ric(const float* features, int64_t frames, int width);

// The root and ric columns (0..66) that HumanML3D's process_file computes
// from joints [frames, 22, 3]: [frames - 1, 67] (the velocities of the last
// frame are unknown, so HumanML3D drops it). The facing direction is taken
// per frame without HumanML3D's Gaussian smoothing of it, the yaw velocity
// is the rotation's own angle (without the sign flip HumanML3D's arcsin gives
// where the facing crosses -z, its issue #156), and the skeleton is
// neither retargeted to HumanML3D's reference bone lengths nor put on the
// floor: recovery then returns the joints turned and shifted so that frame
// 0's root is at x = z = 0 facing +z.
std::vector<float> root_ric_features(const float* joints, int64_t frames);

}  // namespace kpe
