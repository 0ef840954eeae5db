// Array skeletons known by name, and where each of the 17 KP joints sits in
// them. A KP joint a skeleton lacks (eyes in smpl, smplh and humanml3d) is
// absent: phrases that read it are unavailable, never invented
// (engine/kp/phrase_availability.h).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/motion/joints.h"

namespace kpe {

struct Skeleton {
  std::string name;
  std::vector<int> joint_counts;         // accepted array widths J
  std::array<int, kNumJoints> kp_index;  // source index of each KP joint, -1 if absent

  bool has(Joint j) const { return kp_index[index(j)] >= 0; }
  bool accepts(int num_joints) const;
};

// kp17, smplx (25, 55 or 127 joints), smpl (24), smplh (52), humanml3d (22).
// Throws kpe::Error for an unknown name.
const Skeleton& skeleton_by_name(std::string_view name);
std::vector<std::string> skeleton_names();

// The skeleton arrays of `num_joints` joints are taken as when none is named
// (`kpe import` of generic arrays, kpe.extract): the one that accepts that
// count (no two skeletons share one), or nullptr.
const Skeleton* skeleton_of_joint_count(int64_t num_joints);

}  // namespace kpe
