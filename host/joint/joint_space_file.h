// Joint-space model files (docs/file-layouts.md "Joint-space model", written
// by tools/joint_space_export.py): the groups /motion_encoder, /kp_encoder
// (the /encoder layout), /motion_decoder, /kp_decoder (the /decoder layout),
// /mean and /std float32 [51], and the root attributes skeleton (of the
// training corpus) and kp_profile. Every problem is an InputError naming the
// file and the item.
#pragma once

#include <string>

#include "engine/joint/joint_space_model.h"

namespace kpe {

joint::JointSpaceModel read_joint_space(const std::string& path);

}  // namespace kpe
