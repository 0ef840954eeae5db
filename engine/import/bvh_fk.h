// Forward kinematics of a BVH motion: world positions of every joint (End
// Sites included) per frame.
//
// Convention: a joint's local transform is a translation, then the rotations
// in the order its CHANNELS list them (Zrotation Xrotation Yrotation is
// Rz * Rx * Ry, applied to column vectors, angles in degrees); world = parent
// world * local. The translation is the OFFSET, or, for a joint with position
// channels, those channels: exporters that write position channels on every
// joint (MotionBuilder, the Bandai-Namco set) write the full local
// translation there, OFFSET included, and the root's OFFSET is zero in the
// files that only translate the root.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/import/bvh_parser.h"

namespace kpe {

// [motion.frames, wanted.size(), 3] float32 in file units: the joints
// `wanted` (indices into motion.joints), in that order. Only they and their
// ancestors are computed, in memory for the few at a time that a walk down
// the hierarchy holds, so what it costs follows the joints kept, not the
// joints the file declares.
std::vector<float> bvh_joint_positions(const BvhMotion& motion, std::span<const int> wanted);

// Frames first .. first + count - 1 of them into out ([count, wanted.size(), 3]).
void bvh_joint_positions(const BvhMotion& motion, std::span<const int> wanted, int64_t first, int64_t count,
                         float* out);

// Every joint: [motion.frames, motion.joints.size(), 3].
std::vector<float> bvh_world_positions(const BvhMotion& motion);

// Frames first .. first + count - 1 into out ([count, joints, 3]).
void bvh_world_positions(const BvhMotion& motion, int64_t first, int64_t count, float* out);

// The positions with every channel at zero rotation and the translations at
// the OFFSETs: the skeleton as the hierarchy defines it ([joints, 3]).
std::vector<float> bvh_rest_positions(const BvhMotion& motion);

}  // namespace kpe
